# The issue-8 flags (bound, negative Omega_p, masked slit) in the output tables.
twmock_test(test_pipelines_tw_flags
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_tw_flags.cpp
  LIBS twcore mock_model)
# The test runs the twmock executable.
add_dependencies(test_pipelines_tw_flags twmock)
