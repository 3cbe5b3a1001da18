# Fault tests (label "fault", docs/RELIABILITY.md): kills, a full disk, a
# read-only directory, concurrent runs, planted links, a replaced snapshot,
# against the twmock executable. Not in the default suite (scripts/test.sh
# excludes the label); .ci/run runs it. Skipped (77) without root.
add_test(NAME faults COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/faults.sh $<TARGET_FILE:twmock>
                             ${CMAKE_BINARY_DIR}/test-scratch/faults)
set_tests_properties(faults PROPERTIES LABELS fault SKIP_RETURN_CODE 77 TIMEOUT 900)
# The soak (tests/faults/soak.sh): 60 views killed 3 times at seeded moments,
# then the cross-device output and a filesystem without flock.
add_test(NAME soak COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/soak.sh $<TARGET_FILE:twmock>
                           ${CMAKE_BINARY_DIR}/test-scratch/soak 60 3 1)
set_tests_properties(soak PROPERTIES LABELS fault TIMEOUT 300)
# The long one: 2,000 views, 10 kills.
add_test(NAME soak_long COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/soak.sh $<TARGET_FILE:twmock>
                                ${CMAKE_BINARY_DIR}/test-scratch/soak-long 2000 10 7)
set_tests_properties(soak_long PROPERTIES LABELS science TIMEOUT 900)
