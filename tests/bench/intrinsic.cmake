twmock_bench(bench_intrinsic SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_intrinsic.cpp LIBS pipelines_campaign)
add_dependencies(bench_intrinsic twmock)
