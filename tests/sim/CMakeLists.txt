uavplan_add_test(uavplan_sim_tests
  certified_flight_test.cpp
  decision_time_test.cpp
  flight_simulator_test.cpp
  flown_track_judge_test.cpp
  paper_scenes_test.cpp
  point_mass_test.cpp
  simulation_stop_test.cpp)
uavplan_optimise_test_sources(certified_flight_test.cpp)

# The scenarios of ../shared/data/safety-findings, flown and judged by the test's own
# arithmetic (tests/support/independent_judge).
uavplan_add_test(uavplan_safety_findings_tests
  safety_findings_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/independent_escape.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/independent_judge.cpp)
target_include_directories(uavplan_safety_findings_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
# The random-event campaigns of both paper scenes in every mix, judged the same way.
uavplan_add_test(uavplan_campaign_judged_tests
  campaign_judged_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/independent_escape.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/independent_judge.cpp)
target_include_directories(uavplan_campaign_judged_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
if(UAVPLAN_SANITIZE)
  target_compile_definitions(uavplan_safety_findings_tests PRIVATE UAVPLAN_SANITIZED=1)
  target_compile_definitions(uavplan_campaign_judged_tests PRIVATE UAVPLAN_SANITIZED=1)
endif()
uavplan_optimise_test_sources(campaign_judged_test.cpp)
uavplan_optimise_test_sources(safety_findings_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/independent_judge.cpp
                              ${PROJECT_SOURCE_DIR}/tests/support/independent_escape.cpp)

# Seeded random worlds (issue 11): planners, missions and determinism over generated
# scenarios. Fewer worlds under the sanitizers, where every world costs ~10x.
uavplan_add_test(uavplan_random_worlds_tests
  random_worlds_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/random_world.cpp)
target_include_directories(uavplan_random_worlds_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
if(UAVPLAN_SANITIZE)
  target_compile_definitions(uavplan_random_worlds_tests PRIVATE UAVPLAN_RANDOM_WORLDS=12)
else()
  target_compile_definitions(uavplan_random_worlds_tests PRIVATE UAVPLAN_RANDOM_WORLDS=160
                             UAVPLAN_RANDOM_WORLD_SHARDS=4)
endif()
uavplan_optimise_test_sources(random_worlds_test.cpp)

# The oracle of what is reachable when nothing is certified (issue 31 item 7): a tool for
# scripts/least_harm_table.py, not a test (it searches one event's manoeuvres by brute force).
add_executable(uavplan_least_harm_oracle least_harm_oracle.cpp ${PROJECT_SOURCE_DIR}/tests/support/independent_judge.cpp)
target_link_libraries(uavplan_least_harm_oracle PRIVATE uavplan::uavplan uavplan_compile_options)
target_include_directories(uavplan_least_harm_oracle PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
