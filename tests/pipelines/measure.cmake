twmock_test(test_pipelines_measure
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_measure.cpp
  LIBS twcore mock_model PkgConfig::CFITSIO)
# The test runs the twmock executable.
add_dependencies(test_pipelines_measure twmock)

# twmock measure on survey products (MaNGA DAP, GIST/nGIST, PHANGS-MUSE)
# written from their data models and filled with the built-in model.
twmock_test(test_pipelines_measure_survey
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_measure_survey.cpp
  LIBS twcore mock_model PkgConfig::CFITSIO)
add_dependencies(test_pipelines_measure_survey twmock)

# twmock measure on survey products written by astropy from their published
# data models (survey_py/survey_writers.py) and filled with the built-in
# continuity-exact galaxy (survey_py/analytic_seed.cpp): one test per variant
# of survey_py/test_survey_py.py; skipped (exit 77) without astropy.
add_executable(survey_py_seed ${CMAKE_CURRENT_LIST_DIR}/survey_py/analytic_seed.cpp)
target_link_libraries(survey_py_seed PRIVATE twcore_fits mock_model)
find_program(TWMOCK_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(survey_py_driver ${CMAKE_CURRENT_LIST_DIR}/survey_py/test_survey_py.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${survey_py_driver})
if(TWMOCK_SYSTEM_PYTHON)
  execute_process(COMMAND ${TWMOCK_SYSTEM_PYTHON} ${survey_py_driver} --list
                  OUTPUT_VARIABLE survey_py_variants OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE survey_py_rc)
  if(survey_py_rc EQUAL 0)
    string(REPLACE "\n" ";" survey_py_variants "${survey_py_variants}")
    foreach(variant IN LISTS survey_py_variants)
      add_test(NAME survey_py_${variant}
        COMMAND ${TWMOCK_SYSTEM_PYTHON} ${survey_py_driver} ${variant} --twmock $<TARGET_FILE:twmock>
                --seed $<TARGET_FILE:survey_py_seed> --work ${CMAKE_BINARY_DIR}/test-scratch/survey_py/${variant})
      set_tests_properties(survey_py_${variant} PROPERTIES SKIP_RETURN_CODE 77)
    endforeach()
  endif()
  add_dependencies(survey_py_seed twmock)
endif()

# A mock written as MaNGA DAP MAPS and as an nGIST run (observation.output_layout),
# read back by the data models' rules with astropy and measured by twmock measure.
if(TWMOCK_SYSTEM_PYTHON)
  add_test(NAME survey_py_mock_layouts
    COMMAND ${TWMOCK_SYSTEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/survey_py/test_mock_layouts.py
            --twmock $<TARGET_FILE:twmock> --work ${CMAKE_BINARY_DIR}/test-scratch/survey_py/mock_layouts)
  set_tests_properties(survey_py_mock_layouts PROPERTIES SKIP_RETURN_CODE 77)
endif()
