# libFuzzer targets (HEXPLAN_FUZZ=ON, clang only; scripts/fuzz builds them in build-fuzz/):
# the map, plan, params and run-request codecs and the request head/connection loop.
foreach(target map plan params run_request request_head)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE hexplan_http hexplan_io)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address)
endforeach()
