add_executable(sweep_tests sweep_test.cpp)
target_link_libraries(sweep_tests PRIVATE hexplan_cli GTest::gtest_main hexplan_warnings)
target_compile_definitions(sweep_tests PRIVATE HEXPLAN_BINARY="$<TARGET_FILE:hexplan>" HEXPLAN_SOURCE_ROOT="${HEXPLAN_SOURCE_ROOT}")
add_dependencies(sweep_tests hexplan)
# The MPI tests need a hexplan built with -DHEXPLAN_MPI=ON (./test builds it so); without it they
# fail, saying so, rather than skip. RUN_SERIAL: mpirun's 3 ranks and the kill tests' timing.
gtest_discover_tests(sweep_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "HEXPLAN_ROOT=${HEXPLAN_SOURCE_ROOT}"
                     TIMEOUT 300 RUN_SERIAL TRUE)
