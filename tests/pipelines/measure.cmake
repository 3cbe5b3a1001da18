twmock_test(test_pipelines_measure
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_measure.cpp
  LIBS twcore mock_model PkgConfig::CFITSIO)
# The test runs the twmock executable.
add_dependencies(test_pipelines_measure twmock)

# twmock measure on survey products (MaNGA DAP, GIST/nGIST, PHANGS-MUSE)
# written from their data models and filled with the built-in model.
twmock_test(test_pipelines_measure_survey
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_measure_survey.cpp
  LIBS twcore mock_model PkgConfig::CFITSIO)
add_dependencies(test_pipelines_measure_survey twmock)
