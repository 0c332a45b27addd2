# The off-screen renderer (issue 4): plain draw data -> OSMesa (GL) -> PNG (libpng), text
# through stb_truetype with the font in assets/fonts/. The planner never includes it.
#
# Three parts, so that the hexplan binary does not load OSMesa and its LLVM at start:
#   hexplan_render          the drawing code (static; the render tests link it directly);
#   hexplan_render_module   hexplan-render.so: the drawing code behind one C entry point
#                           (module.h), opened by the binary on the first picture drawn;
#   hexplan_renderer        linked into the binary: view names and sizes (options.cpp) and
#                           the loader (renderer.h). Links no GL.
find_package(PNG REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

add_library(hexplan_render_options STATIC options.cpp)
target_include_directories(hexplan_render_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(hexplan_render_options PUBLIC hexplan_io PRIVATE hexplan_warnings)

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
  text.cpp
  top_view.cpp
  tree_view.cpp
  view3d.cpp
)
target_include_directories(hexplan_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(hexplan_render
  PUBLIC hexplan_io hexplan_render_options
  PRIVATE PNG::PNG PkgConfig::OSMESA PkgConfig::STB Threads::Threads hexplan_warnings)

add_library(hexplan_render_module MODULE module.cpp)
set_target_properties(hexplan_render_module PROPERTIES
  PREFIX "" OUTPUT_NAME hexplan-render
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(hexplan_render_module PRIVATE HEXPLAN_VERSION="${PROJECT_VERSION}")
# --exclude-libs: the static libraries' symbols stay private to the module; --no-undefined:
# a missing symbol fails the link, not the first picture. Not in sanitizer builds: there the
# executable that loads the module brings the sanitizer's runtime, which the module calls.
target_link_options(hexplan_render_module PRIVATE -Wl,--exclude-libs,ALL)
if(NOT HEXPLAN_FUZZ AND NOT HEXPLAN_SANITIZE)
  target_link_options(hexplan_render_module PRIVATE -Wl,--no-undefined)
endif()
target_link_libraries(hexplan_render_module PRIVATE hexplan_render hexplan_warnings)

add_library(hexplan_renderer STATIC renderer.cpp)
target_include_directories(hexplan_renderer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(hexplan_renderer PRIVATE
  HEXPLAN_VERSION="${PROJECT_VERSION}"
  HEXPLAN_BUILD_ROOT="${HEXPLAN_BUILD_ROOT}"
  HEXPLAN_LIB_FROM_BIN="${HEXPLAN_LIB_FROM_BIN}")
target_link_libraries(hexplan_renderer PUBLIC hexplan_render_options hexplan_io ${CMAKE_DL_LIBS} PRIVATE hexplan_warnings)
# Whatever links the loader can draw only once the module is built.
add_dependencies(hexplan_renderer hexplan_render_module)
