# Screenshot and pixel tests of the renderer (issue 4). Baselines: tests/golden/*.png;
# regenerate on purpose with HEXPLAN_UPDATE_GOLDEN=1 (tests/golden/README.md). Failure
# artefacts (expected/actual/diff PNGs) go to <build>/render-failures/.
add_executable(render_tests
  golden.cpp
  test_plans.cpp
  golden_test.cpp
  pixels_test.cpp
  chart_test.cpp
  input_test.cpp
)
target_include_directories(render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(render_tests PRIVATE hexplan_render hexplan_cli hexplan_io GTest::gtest_main Threads::Threads hexplan_warnings)
target_compile_definitions(render_tests PRIVATE
  HEXPLAN_SOURCE_ROOT="${HEXPLAN_SOURCE_ROOT}"
  HEXPLAN_RENDER_FAILURES="${CMAKE_BINARY_DIR}/render-failures")
gtest_discover_tests(render_tests TEST_PREFIX "render." DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "HEXPLAN_ROOT=${HEXPLAN_SOURCE_ROOT}" TIMEOUT 600)
