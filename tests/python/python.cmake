# pytest tests of the Python package (python/, docs/PYTHON.md), run with
# Debian's /usr/bin/python3 against the package in the build tree and the
# twmock executable they compare it with.
if(TARGET _twmock)
  add_test(NAME test_python
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_LIST_DIR})
  set_tests_properties(test_python PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;TWMOCK_BIN=$<TARGET_FILE:twmock>;MPLBACKEND=Agg;OMP_NUM_THREADS=2"
    TIMEOUT 600)
  # Generated hostile arrays and keywords (Hypothesis, derandomized: the same
  # examples every run; TWMOCK_HYPOTHESIS_EXAMPLES=N for more). Under ASan:
  # scripts/asan-python-bindings.sh (docs/RELIABILITY.md).
  add_test(NAME test_python_property
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_LIST_DIR}/property_arrays.py)
  set_tests_properties(test_python_property PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;OMP_NUM_THREADS=2"
    TIMEOUT 300)
endif()

# pip install --no-build-isolation from a fresh clone into a venv, the
# installed module against the CLI, pip uninstall (tests/python/pip_install_check.py).
# Label "pip": with ccache the clone's build reuses this build's objects
# (about a minute); without it the clone compiles everything.
find_package(Git QUIET)
if(TARGET _twmock AND GIT_FOUND)
  add_test(NAME test_pip_install
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/pip_install_check.py ${CMAKE_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR} $<TARGET_FILE:twmock> ${CMAKE_BINARY_DIR}/pip_install "${CMAKE_CXX_COMPILER_LAUNCHER}")
  set_tests_properties(test_pip_install PROPERTIES LABELS pip SKIP_RETURN_CODE 77 TIMEOUT 1800
                       ENVIRONMENT "OMP_NUM_THREADS=2;CMAKE_BUILD_PARALLEL_LEVEL=2")
endif()
