# mock: particles -> mock IFS maps. Depends on twcore for its map types.
twmock_component(mock snapshot DEPS twcore_base hdf5::hdf5 OpenMP::OpenMP_CXX)
twmock_component(mock model DEPS twcore_base OpenMP::OpenMP_CXX)
twmock_component(mock observe DEPS twcore_base PkgConfig::FFTW3 ${FFTW3_OMP_LIBRARY} OpenMP::OpenMP_CXX)
twmock_component(mock maps DEPS twcore_base OpenMP::OpenMP_CXX)
twmock_component(mock intrinsic DEPS twcore_base mock_snapshot OpenMP::OpenMP_CXX)
twmock_component(mock response DEPS mock_model twcore_base OpenMP::OpenMP_CXX)

add_library(mock INTERFACE)
target_link_libraries(mock INTERFACE mock_snapshot mock_model mock_observe mock_maps mock_intrinsic mock_response)
