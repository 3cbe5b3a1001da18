twmock_test(test_pipelines_run
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_run_cli.cpp
  LIBS pipelines_campaign)
add_dependencies(test_pipelines_run twmock)
twmock_test(test_pipelines_info
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_info_cli.cpp
  LIBS mock_model mock_snapshot)
add_dependencies(test_pipelines_info twmock)
twmock_test(test_pipelines_intrinsic
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_intrinsic_cli.cpp
  LIBS mock_model mock_snapshot hdf5::hdf5)
add_dependencies(test_pipelines_intrinsic twmock)
twmock_test(test_pipelines_make_galaxy_series
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_make_galaxy_series.cpp)
add_dependencies(test_pipelines_make_galaxy_series twmock)
twmock_test(test_pipelines_shard
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_shard_cli.cpp)
add_dependencies(test_pipelines_shard twmock)
twmock_test(test_pipelines_plan
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_plan_cli.cpp)
add_dependencies(test_pipelines_plan twmock)
