# Integration tests of the HTTP server: each test starts the server in-process on an
# ephemeral loopback port (bind_to_any_port) with a temporary user maps folder and web/
# folder, and talks to it with httplib's client or raw sockets (for malformed requests
# and the event streams). ServeTest also runs the real binary to check SIGTERM.
add_executable(http_tests
  http_test_util.cpp
  runs_test.cpp
  stream_test.cpp
  input_test.cpp
  maps_static_test.cpp
  nodes_test.cpp
  hardening_test.cpp
  attack_test.cpp
  edges_test.cpp
  probe_test.cpp
  memory_test.cpp
  memory_limits_test.cpp
  request_builder_test.cpp
  connections_test.cpp
  limits_api_test.cpp
  legsets_api_test.cpp
)
target_link_libraries(http_tests PRIVATE hexplan_http GTest::gtest_main hexplan_warnings)
target_compile_definitions(http_tests PRIVATE HEXPLAN_BINARY="$<TARGET_FILE:hexplan>")
add_dependencies(http_tests hexplan)
gtest_discover_tests(http_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "HEXPLAN_ROOT=${HEXPLAN_SOURCE_ROOT}" TIMEOUT 120)
