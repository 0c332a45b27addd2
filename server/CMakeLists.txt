# The application around the planner: JSON codecs and files (io/), the command line (cli/),
# the off-screen renderer (render/) and the HTTP server (http/).
add_library(hexplan_io STATIC io/codec_util.cpp io/map_codec.cpp io/robot_codec.cpp io/params_codec.cpp io/fault_codec.cpp
  io/plan_codec.cpp io/tree_codec.cpp io/files.cpp)
target_include_directories(hexplan_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(hexplan_io PRIVATE
  HEXPLAN_SOURCE_ROOT="${HEXPLAN_SOURCE_ROOT}"
  HEXPLAN_BUILD_ROOT="${HEXPLAN_BUILD_ROOT}"
  HEXPLAN_DATA_FROM_BIN="${HEXPLAN_DATA_FROM_BIN}")
target_link_libraries(hexplan_io PUBLIC hexplan_planner nlohmann_json::nlohmann_json PRIVATE hexplan_warnings)

add_subdirectory(render)
add_subdirectory(http)

# Every subcommand's entry code (render and serve draw on render/ and http/).
add_library(hexplan_cli STATIC
  cli/args.cpp
  cli/plan_commands.cpp
  cli/bench.cpp
  cli/bench_report.cpp
  cli/render_command.cpp
  cli/serve_command.cpp
  cli/faults.cpp
)
target_include_directories(hexplan_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexplan_cli PUBLIC hexplan_io hexplan_http hexplan_renderer Threads::Threads PRIVATE hexplan_warnings)
target_precompile_headers(hexplan_cli PRIVATE <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp>)

add_executable(hexplan cli/main.cpp)
target_compile_definitions(hexplan PRIVATE HEXPLAN_VERSION="${PROJECT_VERSION}")
target_link_libraries(hexplan PRIVATE hexplan_cli hexplan_warnings)
set_target_properties(hexplan PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
