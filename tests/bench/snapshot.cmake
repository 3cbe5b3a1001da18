twmock_bench(bench_snapshot_io
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_snapshot_io.cpp ${CMAKE_CURRENT_LIST_DIR}/../mock/test_snapshot_writers.cpp
  LIBS mock_snapshot mock_model)
