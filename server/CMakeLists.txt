# The application around the planner: JSON codecs and files (io/), the command line (cli/),
# the off-screen renderer (render/) and the HTTP server (http/).
add_library(hexplan_io STATIC io/json_codec.cpp io/files.cpp)
target_include_directories(hexplan_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(hexplan_io PRIVATE HEXPLAN_SOURCE_ROOT="${HEXPLAN_SOURCE_ROOT}")
target_link_libraries(hexplan_io PUBLIC hexplan_planner nlohmann_json::nlohmann_json PRIVATE hexplan_warnings)

# Subsystems with their own CMakeLists (each defines a library linked into the binary).
set(HEXPLAN_CLI_LIBS)
foreach(sub render http)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
    list(APPEND HEXPLAN_CLI_LIBS hexplan_${sub})
    string(TOUPPER ${sub} SUB)
    list(APPEND HEXPLAN_CLI_DEFS HEXPLAN_HAVE_${SUB})
  endif()
endforeach()

add_library(hexplan_cli STATIC cli/args.cpp cli/plan_commands.cpp cli/bench.cpp cli/bench_report.cpp cli/faults.cpp)
target_compile_definitions(hexplan_cli PRIVATE ${HEXPLAN_CLI_DEFS})
target_include_directories(hexplan_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexplan_cli PUBLIC hexplan_io ${HEXPLAN_CLI_LIBS} Threads::Threads PRIVATE hexplan_warnings)

add_executable(hexplan cli/main.cpp)
target_compile_definitions(hexplan PRIVATE ${HEXPLAN_CLI_DEFS})
target_link_libraries(hexplan PRIVATE hexplan_cli hexplan_warnings)
set_target_properties(hexplan PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
