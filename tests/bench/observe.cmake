twmock_bench(bench_observe SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_observe.cpp LIBS mock_observe pipelines_campaign)
