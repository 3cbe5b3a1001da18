# bench_vs_numpy.py (scripts/bench.sh --vs-numpy) times twmock next to a
# numpy/scipy pipeline; this smoke run (2e4 particles, 2 views, ~3 s CPU)
# only checks that both pipelines run and measure, never their speed.
if(EXISTS /usr/bin/python3)
  add_test(NAME bench_vs_numpy_smoke
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/bench_vs_numpy.py --smoke
                   --twmock $<TARGET_FILE:twmock>)
endif()
