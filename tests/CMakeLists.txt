find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(planner_tests
  planner/geometry_test.cpp
  planner/model_test.cpp
  planner/search_test.cpp
  planner/methods_test.cpp
  planner/faults_test.cpp
  planner/terrain_test.cpp
  planner/families_test.cpp
  planner/rules_test.cpp
  planner/footholds_test.cpp
  planner/policy_test.cpp
  planner/reference_feasibility.cpp
  planner/gait_chart_test.cpp
  planner/swing_reach_test.cpp
  planner/listing_test.cpp
)
target_link_libraries(planner_tests PRIVATE hexplan_io GTest::gtest_main hexplan_warnings)
target_compile_definitions(planner_tests PRIVATE HEXPLAN_SOURCE_ROOT="${HEXPLAN_SOURCE_ROOT}")
gtest_discover_tests(planner_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "HEXPLAN_ROOT=${HEXPLAN_SOURCE_ROOT}" TIMEOUT 600)

add_executable(io_tests io/codec_test.cpp io/cli_test.cpp)
target_link_libraries(io_tests PRIVATE hexplan_io GTest::gtest_main hexplan_warnings)
target_compile_definitions(io_tests PRIVATE HEXPLAN_BINARY="$<TARGET_FILE:hexplan>" HEXPLAN_SOURCE_ROOT="${HEXPLAN_SOURCE_ROOT}")
add_dependencies(io_tests hexplan)
gtest_discover_tests(io_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "HEXPLAN_ROOT=${HEXPLAN_SOURCE_ROOT}" TIMEOUT 300)

# Test suites of the subsystems, each in its own folder with its own CMakeLists (a missing
# one fails the configuration).
add_subdirectory(render)
add_subdirectory(http)
add_subdirectory(bench_bookkeeping)
add_subdirectory(sweep)
add_subdirectory(install)

# Short libFuzzer runs of tests/fuzz (3 s per target from the committed seed corpus):
# scripts/fuzz builds build-fuzz/ with clang (ASan + libFuzzer) and fails on any finding.
add_test(NAME fuzz_smoke COMMAND ${HEXPLAN_SOURCE_ROOT}/scripts/fuzz --seconds 3)
set_tests_properties(fuzz_smoke PROPERTIES TIMEOUT 1800 RUN_SERIAL TRUE)

# The stored plans of tests/golden/plans (the renderer's fixtures, tests/golden/README.md):
# each must pass `hexplan check` (it exits 1 on any violation of docs/model.md §12, which
# fails the test), and together they must be what their one command, scripts/golden-plans,
# makes today (byte for byte, timing fields zeroed): a change in the planner or the plan
# format shows here, and `scripts/golden-plans` rewrites them.
file(GLOB HEXPLAN_GOLDEN_PLANS CONFIGURE_DEPENDS ${HEXPLAN_SOURCE_ROOT}/tests/golden/plans/*.json)
foreach(plan_file ${HEXPLAN_GOLDEN_PLANS})
  get_filename_component(plan_name ${plan_file} NAME_WE)
  add_test(NAME golden_plan_check.${plan_name} COMMAND hexplan check ${plan_file})
  set_tests_properties(golden_plan_check.${plan_name} PROPERTIES TIMEOUT 60 ENVIRONMENT "HEXPLAN_ROOT=${HEXPLAN_SOURCE_ROOT}")
endforeach()
add_test(NAME golden_plans_reproduce COMMAND ${HEXPLAN_SOURCE_ROOT}/scripts/golden-plans --check $<TARGET_FILE:hexplan>)
set_tests_properties(golden_plans_reproduce PROPERTIES TIMEOUT 300)
