# Tests of the Python scripts (scripts/*.py), run with Debian's /usr/bin/python3.
find_program(TWMOCK_SYSTEM_PYTHON /usr/bin/python3)
if(TWMOCK_SYSTEM_PYTHON)
  add_test(NAME test_reproduce_scripts
           COMMAND ${TWMOCK_SYSTEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/test_reproduce_scripts.py)
  set_tests_properties(test_reproduce_scripts PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/scripts;MPLBACKEND=Agg")
endif()
if(TWMOCK_SYSTEM_PYTHON)
  # docs/OUTPUTS.md names every column twmock run writes (one small campaign, ~3 s).
  add_test(NAME test_outputs_doc
           COMMAND ${TWMOCK_SYSTEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/test_outputs_doc.py)
  set_tests_properties(test_outputs_doc PROPERTIES ENVIRONMENT "TWMOCK=$<TARGET_FILE:twmock>")
endif()
if(TWMOCK_SYSTEM_PYTHON)
  # twmock report: run --report = report, resume = uninterrupted, bad input (~40 s).
  add_test(NAME test_report COMMAND ${TWMOCK_SYSTEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/test_report.py)
  set_tests_properties(test_report PROPERTIES ENVIRONMENT "TWMOCK=$<TARGET_FILE:twmock>" TIMEOUT 300)
  # The report page in headless Chromium (label browser, not in the default
  # suite: .ci/run runs it; skipped without Debian's chromium).
  add_test(NAME test_report_browser COMMAND ${TWMOCK_SYSTEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/test_report_browser.py)
  set_tests_properties(test_report_browser PROPERTIES ENVIRONMENT "TWMOCK=$<TARGET_FILE:twmock>"
                       LABELS browser SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
if(TWMOCK_SYSTEM_PYTHON)
  # output.table_format: ecsv: astropy reads the units; threads, resume, merge, report, measure (~30 s).
  add_test(NAME test_ecsv_tables COMMAND ${TWMOCK_SYSTEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/test_ecsv_tables.py)
  set_tests_properties(test_ecsv_tables PROPERTIES ENVIRONMENT "TWMOCK=$<TARGET_FILE:twmock>" TIMEOUT 300)
  if("address" IN_LIST TWMOCK_SANITIZE)
    # It runs twmock under mpirun: OpenMPI's one-off allocations are not
    # leaks of ours, as for the C++ tests (tests/CMakeLists.txt).
    set_property(TEST test_ecsv_tables APPEND PROPERTY ENVIRONMENT
      "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_LIST_DIR}/../support/lsan.supp:print_suppressions=0:fast_unwind_on_malloc=0")
  endif()
endif()
