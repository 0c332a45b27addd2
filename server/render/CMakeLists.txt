# The off-screen renderer (issue 4): plain draw data -> OSMesa (GL) -> PNG (libpng), text
# through stb_truetype with the font in assets/fonts/. The planner never includes it.
find_package(PNG REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

add_library(hexplan_render STATIC
  axes.cpp
  canvas.cpp
  chart.cpp
  gait_view.cpp
  gl_raster.cpp
  image.cpp
  mesh.cpp
  plan_scene.cpp
  render.cpp
  render_command.cpp
  text.cpp
  top_view.cpp
  tree_view.cpp
  view3d.cpp
)
target_include_directories(hexplan_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(hexplan_render
  PUBLIC hexplan_io
  PRIVATE PNG::PNG PkgConfig::OSMESA PkgConfig::STB Threads::Threads hexplan_warnings)
