twmock_test(test_twcore_tw
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_csv_table.cpp ${CMAKE_CURRENT_LIST_DIR}/test_convex_polygon.cpp
          ${CMAKE_CURRENT_LIST_DIR}/test_tw_slits.cpp ${CMAKE_CURRENT_LIST_DIR}/test_tw_line_fit.cpp
          ${CMAKE_CURRENT_LIST_DIR}/test_tw_analytic.cpp ${CMAKE_CURRENT_LIST_DIR}/test_tw_degenerate.cpp
          ${CMAKE_CURRENT_LIST_DIR}/test_tw_diagnostics.cpp ${CMAKE_CURRENT_LIST_DIR}/test_tw_resampled_checks.cpp ${CMAKE_CURRENT_LIST_DIR}/test_tw_linear.cpp
          ${CMAKE_CURRENT_LIST_DIR}/test_block_rng.cpp ${CMAKE_CURRENT_LIST_DIR}/test_radial_tw.cpp
          ${CMAKE_CURRENT_LIST_DIR}/test_local_tw.cpp
  LIBS twcore_tw)
