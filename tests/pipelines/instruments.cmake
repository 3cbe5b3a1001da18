twmock_test(test_pipelines_instruments
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_instruments.cpp
  LIBS pipelines_config pipelines_campaign)
