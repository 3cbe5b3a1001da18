twmock_test(test_pipelines_campaign
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_campaign.cpp ${CMAKE_CURRENT_LIST_DIR}/test_pa_scan.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_progress.cpp ${CMAKE_CURRENT_LIST_DIR}/test_campaign_noise.cpp
  LIBS pipelines_campaign)
# White-box tests of the journal and the progress line, pipelines internals.
target_include_directories(test_pipelines_campaign PRIVATE ${CMAKE_SOURCE_DIR}/pipelines/src/campaign)
