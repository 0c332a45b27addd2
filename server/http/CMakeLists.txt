# The HTTP server (`hexplan serve`): hardened cpp-httplib connection layer, JSON routes,
# the run manager (threads, cancel, pause, step), Server-Sent Event streams, user maps.
# Debian's cpp-httplib 0.11.4 is a compiled library; its .pc flags (OpenSSL, zlib, brotli)
# change its struct layouts, so everything that includes httplib.h compiles with them.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_library(hexplan_http STATIC
  connection.cpp
  connection_loop.cpp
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
  memory.cpp
  event_stream.cpp
  routes_meta.cpp
  routes_runs.cpp
  routes_nodes.cpp
  static_files.cpp
  server.cpp
)
target_include_directories(hexplan_http PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# GET /api/runs/{id}/image.png draws through the renderer module (render/renderer.h).
target_link_libraries(hexplan_http
  PUBLIC hexplan_io hexplan_renderer PkgConfig::HTTPLIB Threads::Threads
  PRIVATE hexplan_warnings)
# Every file here parses Eigen, nlohmann-json and httplib: parse them once (Eigen first,
# as httplib's <resolv.h> breaks Eigen included after it).
target_precompile_headers(hexplan_http PRIVATE <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp> <httplib.h>)
