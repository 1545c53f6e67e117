# Golden values (issue 31 item 2): the paper scenes' reference plans and seeded flights,
# compared with tests/golden/<scene>.json (docs/golden-values.md). UAVPLAN_UPDATE_GOLDEN=1
# rewrites the files instead, and the tests then fail.
# Each pinned flight is also judged by tests/support's independent judge.
uavplan_add_test(uavplan_golden_tests golden_values_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/independent_judge.cpp)
target_include_directories(uavplan_golden_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
