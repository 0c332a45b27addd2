#pragma once
// The boundary between the hexplan binary and the renderer module (renderer.h): the module
// exports one C function, kModuleEntry, returning a table of the drawing functions. C++
// objects cross it by reference (both sides are built from the same sources in the same
// build; version and layout are checked on loading); exceptions do not: each function catches what the drawing
// code throws and reports it in a ModuleError, which the binary throws again.
#include "render/chart.h"
#include "render/render.h"

#include <cstddef>
#include <string>
#include <vector>

namespace hexplan::render {

struct ModuleError {
  enum Kind { None, Input, Other } kind = None;
  std::string field;    // io::InputError::field() when kind == Input
  std::string message;  // the message without the "field: " prefix (Input), or what()
};

struct ModuleTable {
  // The project version and the sizes of the types passed, as the module was built: a
  // module from another build is refused.
  const char* version;
  std::size_t layout;
  void (*plan_png)(std::string& png, ModuleError& error, const Plan& plan, const std::vector<TreeNodeRecord>* tree,
                   View view, int step, int width, int height);
  void (*line_chart_png)(std::string& png, ModuleError& error, const LineChart& chart, int width, int height);
  void (*bar_chart_png)(std::string& png, ModuleError& error, const BarChart& chart, int width, int height);
};

// What the sizes of the types that cross the boundary add up to (a cheap guard against a
// module built from other headers).
constexpr std::size_t module_layout() {
  return sizeof(ModuleTable) + 3 * sizeof(ModuleError) + 5 * sizeof(Plan) + 7 * sizeof(TreeNodeRecord) +
         11 * sizeof(LineChart) + 13 * sizeof(BarChart) + 17 * sizeof(ChartSeries) + 19 * sizeof(std::string);
}

constexpr const char* kModuleFile = "hexplan-render.so";
constexpr const char* kModuleEntry = "hexplan_render_module_v1";
using ModuleEntry = const ModuleTable* (*)();

}  // namespace hexplan::render
