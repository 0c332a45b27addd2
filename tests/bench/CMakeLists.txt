# Google Benchmark microbenchmarks of the hot paths (not run by ./test):
#   cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DHEXPLAN_BENCH=ON
#   cmake --build build-bench --target transition_bench && build-bench/tests/bench/transition_bench
find_package(benchmark REQUIRED)
add_executable(transition_bench transition_bench.cpp ../planner/reference_feasibility.cpp)
target_link_libraries(transition_bench PRIVATE hexplan_io benchmark::benchmark hexplan_warnings)
target_compile_definitions(transition_bench PRIVATE HEXPLAN_SOURCE_ROOT="${HEXPLAN_SOURCE_ROOT}")
