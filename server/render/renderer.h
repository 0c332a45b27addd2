#pragma once
// The renderer as the hexplan binary uses it: the drawing code (OSMesa, its LLVM, libpng)
// is a separate shared module, hexplan-render.so, opened on the first picture drawn, so
// the commands that draw nothing start without loading it (`ldd hexplan` lists no OSMesa).
//
// Where the module is looked for, first found wins:
//   1. next to the executable (the build tree: build/hexplan, build/hexplan-render.so);
//   2. the installed layout: PREFIX/bin/hexplan, PREFIX/lib/hexplan/hexplan-render.so;
//   3. for an executable inside the build tree (the test suites), the build tree's module.
// No module found, or one of another version or type layout: std::runtime_error naming the places
// looked in, on the first call (and again on each later one). Bad input: io::InputError
// with the field the drawing code names, exactly as render.h and chart.h describe.
#include "render/chart.h"
#include "render/render.h"

#include <filesystem>
#include <string>
#include <vector>

namespace hexplan::render::loaded {

// As render::render_plan_png (render.h).
std::string plan_png(const Plan& plan, const std::vector<TreeNodeRecord>* tree, View view, int step, int width, int height);
// As render::render_line_chart_png and render::render_bar_chart_png (chart.h).
std::string line_chart_png(const LineChart& chart, int width, int height);
std::string bar_chart_png(const BarChart& chart, int width, int height);

// The module's path, loading it if it is not loaded yet (throws as above).
std::filesystem::path module_path();

}  // namespace hexplan::render::loaded
