twmock_bench(bench_make_galaxy
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_make_galaxy.cpp
  LIBS mock_model mock_response)
