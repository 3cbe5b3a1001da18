twmock_test(test_mock_snapshot
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/test_snapshot_writers.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_snapshot_hdf5.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_snapshot_gadget2.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_snapshot_ascii.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_snapshot_errors.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_snapshot_type_rule.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_snapshot_tools.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_snapshot_select.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_snapshot_model_frame.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_snapshot_isolated_check.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_snapshot_columns.cpp
  LIBS mock_snapshot mock_model)
# The child-process check is internal to mock_snapshot (src/snapshot).
target_include_directories(test_mock_snapshot PRIVATE ${PROJECT_SOURCE_DIR}/mock/src)
