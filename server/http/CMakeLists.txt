# The HTTP server (`hexplan serve`): hardened cpp-httplib connection layer, JSON routes,
# the run manager (threads, cancel, pause, step), Server-Sent Event streams, user maps.
# Debian's cpp-httplib 0.11.4 is a compiled library; its .pc flags (OpenSSL, zlib, brotli)
# change its struct layouts, so everything that includes httplib.h compiles with them.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_library(hexplan_http STATIC
  connection.cpp
  errors.cpp
  validation.cpp
  map_store.cpp
  event_log.cpp
  run_events.cpp
  run.cpp
  run_views.cpp
  run_manager.cpp
  run_store.cpp
  big_reads.cpp
  event_stream.cpp
  routes_meta.cpp
  routes_runs.cpp
  static_files.cpp
  server.cpp
  serve_command.cpp
)
target_include_directories(hexplan_http PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# serve_command uses the CLI's option parser (hexplan_cli links this library back: a
# cycle CMake allows between static libraries).
target_link_libraries(hexplan_http
  PUBLIC hexplan_io PkgConfig::HTTPLIB Threads::Threads
  PRIVATE hexplan_cli hexplan_warnings)

# GET /api/runs/{id}/image.png, when the off-screen renderer is built.
if(TARGET hexplan_render)
  target_compile_definitions(hexplan_http PRIVATE HEXPLAN_HTTP_RENDER)
  target_link_libraries(hexplan_http PRIVATE hexplan_render)
endif()
