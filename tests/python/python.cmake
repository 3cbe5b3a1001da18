# pytest tests of the Python package (python/, docs/PYTHON.md), run with
# Debian's /usr/bin/python3 against the package in the build tree and the
# twmock executable they compare it with.
if(TARGET _twmock)
  add_test(NAME test_python
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_LIST_DIR})
  set_tests_properties(test_python PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;TWMOCK_BIN=$<TARGET_FILE:twmock>;MPLBACKEND=Agg;OMP_NUM_THREADS=2"
    TIMEOUT 600)
endif()
