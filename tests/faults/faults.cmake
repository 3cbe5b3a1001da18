# Fault tests (label "fault", docs/RELIABILITY.md): kills, a full disk, a
# read-only directory, concurrent runs, planted links, a replaced snapshot,
# against the twmock executable. Not in the default suite (scripts/test.sh
# excludes the label); .ci/run runs it. Skipped (77) without root.
add_test(NAME faults COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/faults.sh $<TARGET_FILE:twmock>
                             ${CMAKE_BINARY_DIR}/test-scratch/faults)
set_tests_properties(faults PROPERTIES LABELS fault SKIP_RETURN_CODE 77 TIMEOUT 900)
