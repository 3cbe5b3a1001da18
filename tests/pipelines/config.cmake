twmock_test(test_pipelines_config
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_config.cpp ${CMAKE_CURRENT_LIST_DIR}/test_shipped_configs.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_intrinsic_config.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_config_keys.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_config_bounds.cpp
  LIBS pipelines_config pipelines_campaign)
