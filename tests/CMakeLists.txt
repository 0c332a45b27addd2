find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(planner_tests
  planner/geometry_test.cpp
  planner/model_test.cpp
  planner/search_test.cpp
  planner/methods_test.cpp
  planner/faults_test.cpp
  planner/terrain_test.cpp
  planner/rules_test.cpp
  planner/gait_chart_test.cpp
)
target_link_libraries(planner_tests PRIVATE hexplan_io GTest::gtest_main hexplan_warnings)
target_compile_definitions(planner_tests PRIVATE HEXPLAN_SOURCE_ROOT="${HEXPLAN_SOURCE_ROOT}")
gtest_discover_tests(planner_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "HEXPLAN_ROOT=${HEXPLAN_SOURCE_ROOT}")

add_executable(io_tests io/codec_test.cpp io/cli_test.cpp)
target_link_libraries(io_tests PRIVATE hexplan_io GTest::gtest_main hexplan_warnings)
target_compile_definitions(io_tests PRIVATE HEXPLAN_BINARY="$<TARGET_FILE:hexplan>" HEXPLAN_SOURCE_ROOT="${HEXPLAN_SOURCE_ROOT}")
add_dependencies(io_tests hexplan)
gtest_discover_tests(io_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "HEXPLAN_ROOT=${HEXPLAN_SOURCE_ROOT}")

# Test suites of the subsystems, each in its own folder with its own CMakeLists (a missing
# one fails the configuration).
add_subdirectory(render)
add_subdirectory(http)
add_subdirectory(bench_bookkeeping)
add_subdirectory(install)

# Short libFuzzer runs of tests/fuzz (3 s per target from the committed seed corpus):
# scripts/fuzz builds build-fuzz/ with clang (ASan + libFuzzer) and fails on any finding.
add_test(NAME fuzz_smoke COMMAND ${HEXPLAN_SOURCE_ROOT}/scripts/fuzz --seconds 3)
set_tests_properties(fuzz_smoke PROPERTIES TIMEOUT 1800 RUN_SERIAL TRUE)
