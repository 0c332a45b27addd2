// Loads the renderer module on first use (renderer.h) and calls through its table.
#include "render/renderer.h"

#include "io/files.h"
#include "io/json_codec.h"
#include "render/module.h"

#include <dlfcn.h>

#include <mutex>
#include <stdexcept>

namespace hexplan::render::loaded {

namespace fs = std::filesystem;

namespace {

struct Loaded {
  fs::path path;
  const ModuleTable* table = nullptr;
};

std::vector<fs::path> module_candidates() {
  const fs::path exe_dir = io::executable_dir();
  std::vector<fs::path> places{exe_dir / kModuleFile, exe_dir / HEXPLAN_LIB_FROM_BIN / kModuleFile};
  if (io::running_from_build_tree()) places.push_back(fs::path(HEXPLAN_BUILD_ROOT) / kModuleFile);
  return places;
}

Loaded load() {
  const std::vector<fs::path> places = module_candidates();
  for (const fs::path& p : places) {
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) continue;
    // RTLD_LOCAL: the module's symbols stay its own. Never closed: the drawing code keeps
    // its GL context for the life of the process.
    void* handle = dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) throw std::runtime_error("cannot load the renderer " + p.string() + ": " + dlerror());
    const auto entry = reinterpret_cast<ModuleEntry>(dlsym(handle, kModuleEntry));
    if (!entry) throw std::runtime_error("the renderer " + p.string() + " has no " + kModuleEntry);
    const ModuleTable* table = entry();
    if (std::string(table->version) != HEXPLAN_VERSION || table->layout != module_layout())
      throw std::runtime_error("the renderer " + p.string() + " is of hexplan " + table->version +
                               " or another build than this binary (" HEXPLAN_VERSION "); rebuild or reinstall both");
    return {p, table};
  }
  std::string looked;
  for (const fs::path& p : places) looked += (looked.empty() ? "" : ", ") + p.lexically_normal().string();
  throw std::runtime_error(std::string("the renderer module ") + kModuleFile + " is missing; looked in " + looked);
}

const Loaded& module() {
  static std::mutex mutex;
  static Loaded loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  if (!loaded.table) loaded = load();
  return loaded;
}

std::string checked(std::string png, const ModuleError& error) {
  switch (error.kind) {
    case ModuleError::None: return png;
    case ModuleError::Input: throw io::InputError(error.field, error.message);
    case ModuleError::Other: break;
  }
  throw std::runtime_error(error.message);
}

}  // namespace

std::string plan_png(const Plan& plan, const std::vector<TreeNodeRecord>* tree, View view, int step, int width, int height) {
  std::string png;
  ModuleError error;
  module().table->plan_png(png, error, plan, tree, view, step, width, height);
  return checked(std::move(png), error);
}

std::string line_chart_png(const LineChart& chart, int width, int height) {
  std::string png;
  ModuleError error;
  module().table->line_chart_png(png, error, chart, width, height);
  return checked(std::move(png), error);
}

std::string bar_chart_png(const BarChart& chart, int width, int height) {
  std::string png;
  ModuleError error;
  module().table->bar_chart_png(png, error, chart, width, height);
  return checked(std::move(png), error);
}

fs::path module_path() { return module().path; }

}  // namespace hexplan::render::loaded
