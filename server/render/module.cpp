// The renderer module, hexplan-render.so (module.h): the drawing functions behind a table,
// their exceptions turned into ModuleError. Only kModuleEntry is exported; the static
// libraries linked into the module stay private to it.
#include "render/module.h"

#include "io/json_codec.h"

#include <exception>
#include <stdexcept>

namespace hexplan::render {

namespace {

template <class Draw>
void guarded(std::string& png, ModuleError& error, Draw draw) {
  error = ModuleError{};
  try {
    png = draw();
  } catch (const io::InputError& e) {
    error.kind = ModuleError::Input;
    error.field = e.field();
    const std::string what = e.what();
    const std::string prefix = e.field() + ": ";
    error.message = !e.field().empty() && what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
  } catch (const std::invalid_argument& e) {
    // What the planner library refuses in its input (a map over the shape-test limit, a
    // terrain it cannot build): the input's fault, as the API's 422 says, not the renderer's.
    error.kind = ModuleError::Input;
    error.message = e.what();
  } catch (const std::exception& e) {
    error.kind = ModuleError::Other;
    error.message = e.what();
  } catch (...) {
    error.kind = ModuleError::Other;
    error.message = "unknown error in the renderer";
  }
}

void plan_png(std::string& png, ModuleError& error, const Plan& plan, const std::vector<TreeNodeRecord>* tree, View view,
              int step, int width, int height) {
  guarded(png, error, [&] { return render_plan_png(plan, tree, view, step, width, height); });
}
void line_chart_png(std::string& png, ModuleError& error, const LineChart& chart, int width, int height) {
  guarded(png, error, [&] { return render_line_chart_png(chart, width, height); });
}
void bar_chart_png(std::string& png, ModuleError& error, const BarChart& chart, int width, int height) {
  guarded(png, error, [&] { return render_bar_chart_png(chart, width, height); });
}

const ModuleTable kTable{HEXPLAN_VERSION, module_layout(), plan_png, line_chart_png, bar_chart_png};

}  // namespace

}  // namespace hexplan::render

extern "C" __attribute__((visibility("default"))) const hexplan::render::ModuleTable* hexplan_render_module_v1() {
  return &hexplan::render::kTable;
}
