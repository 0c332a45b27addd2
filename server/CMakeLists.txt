# The application around the planner: JSON codecs and files (io/), the command line (cli/),
# the off-screen renderer (render/) and the HTTP server (http/).
add_library(hexplan_io STATIC io/codec_util.cpp io/map_codec.cpp io/robot_codec.cpp io/params_codec.cpp io/fault_codec.cpp
  io/plan_codec.cpp io/tree_codec.cpp io/files.cpp io/run_request.cpp)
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
  cli/provenance.cpp
  cli/sweep.cpp
  cli/sweep_mpi.cpp
  cli/sweep_outputs.cpp
  cli/sweep_records.cpp
  cli/sweep_spec.cpp
)
target_include_directories(hexplan_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexplan_cli PUBLIC hexplan_io hexplan_http hexplan_renderer Threads::Threads PRIVATE hexplan_warnings)
# The build's git commit for provenance (cli/provenance.cpp): regenerated at every build,
# rewritten only when it changes (cmake/commit.cmake).
set(HEXPLAN_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(hexplan_commit_header
  COMMAND ${CMAKE_COMMAND} -DSRC=${HEXPLAN_SOURCE_ROOT} -DOUT=${HEXPLAN_GENERATED_DIR}/hexplan_commit.h
          -P ${HEXPLAN_SOURCE_ROOT}/cmake/commit.cmake
  BYPRODUCTS ${HEXPLAN_GENERATED_DIR}/hexplan_commit.h
  COMMENT "hexplan: the build's git commit")
add_dependencies(hexplan_cli hexplan_commit_header)
target_include_directories(hexplan_cli PRIVATE ${HEXPLAN_GENERATED_DIR})
target_compile_definitions(hexplan_cli PRIVATE HEXPLAN_VERSION="${PROJECT_VERSION}")
# `mpirun -np N hexplan sweep` (docs/sweep.md "MPI"): Debian's Open MPI.
option(HEXPLAN_MPI "Build hexplan sweep's MPI ranks (Open MPI)" OFF)
if(HEXPLAN_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(hexplan_cli PRIVATE MPI::MPI_CXX)
  set_source_files_properties(cli/sweep_mpi.cpp PROPERTIES COMPILE_DEFINITIONS HEXPLAN_WITH_MPI)
endif()
target_precompile_headers(hexplan_cli PRIVATE <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp>)

add_executable(hexplan cli/main.cpp)
target_compile_definitions(hexplan PRIVATE HEXPLAN_VERSION="${PROJECT_VERSION}")
target_link_libraries(hexplan PRIVATE hexplan_cli hexplan_warnings)
set_target_properties(hexplan PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
