// `hexplan render --plan FILE [--view top|3d|gait|tree|sheet] [--step K] [--size WxH] --out FILE.png`
#include "cli/commands.h"
#include "io/files.h"
#include "render/render.h"

#include <cstdio>
#include <cstdlib>
#include <map>
#include <tuple>

namespace hexplan::cli {

namespace {

// The command's options, `--name value` or `--name=value` (the last one given wins), read
// the way cli::Args reads them. (Args lives in hexplan_cli, which links this library; a
// private reader keeps the libraries free of a dependency cycle.)
class RenderArgs {
public:
  explicit RenderArgs(const Argv& argv) {
    static const char* const kOptions[] = {"plan", "view", "step", "size", "out"};
    for (std::size_t i = 0; i < argv.size(); ++i) {
      const std::string& a = argv[i];
      if (a.rfind("--", 0) != 0) throw io::InputError(a, "unexpected argument");
      std::string name = a.substr(2), value;
      const auto eq = name.find('=');
      const bool inline_value = eq != std::string::npos;
      if (inline_value) value = name.substr(eq + 1), name = name.substr(0, eq);
      bool known = false;
      for (const char* o : kOptions) known = known || name == o;
      if (!known) throw io::InputError("--" + name, "is not an option of this command (see --help)");
      if (!inline_value) {
        if (i + 1 >= argv.size()) throw io::InputError("--" + name, "needs a value");
        value = argv[++i];
      }
      values_[name] = value;
    }
  }
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::string get(const std::string& name, const std::string& fallback = "") const {
    const auto it = values_.find(name);
    return it == values_.end() ? fallback : it->second;
  }
  long long get_int(const std::string& name, long long fallback, long long lo, long long hi) const {
    if (!has(name)) return fallback;
    const std::string v = get(name);
    char* end = nullptr;
    const long long x = std::strtoll(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || x < lo || x > hi)
      throw io::InputError("--" + name, "must be a whole number in " + std::to_string(lo) + ".." + std::to_string(hi) + "; got \"" + v + "\"");
    return x;
  }

private:
  std::map<std::string, std::string> values_;
};

}  // namespace

int render_command(const Argv& argv) {
  const RenderArgs args(argv);
  if (!args.has("plan")) throw io::InputError("--plan", "is required (a plan file from `hexplan plan --out`)");
  if (!args.has("out")) throw io::InputError("--out", "is required (the PNG file to write)");
  render::View view = render::View::Sheet;
  try {
    view = render::parse_view(args.get("view", "sheet"));
  } catch (const io::InputError& e) {
    throw io::InputError("--view", std::string(e.what()).substr(e.field().size() + 2));
  }
  auto [width, height] = render::default_size(view);
  if (args.has("size")) std::tie(width, height) = render::parse_size(args.get("size"), "--size");

  const io::json j = io::parse_json(io::read_file(args.get("plan")), args.get("plan"));
  const Plan plan = io::plan_from_json(j);
  std::vector<TreeNodeRecord> tree;
  if (j.is_object() && j.contains("tree")) tree = io::tree_from_json(j.at("tree"), "tree");
  const int states = static_cast<int>(plan.states.size());
  const int step = static_cast<int>(args.get_int("step", -1, -1, states - 1));
  if (view == render::View::Tree && tree.empty())
    throw io::InputError("--view tree", "the plan file has no search tree: make it with `hexplan plan --tree` (search methods only)");
  const std::string png = render::render_plan_png(plan, &tree, view, step, width, height);
  io::write_file_atomic(args.get("out"), png);
  std::fprintf(stderr, "%s: %s view, %dx%d px, step %d of %d, %zu bytes\n", args.get("out").c_str(), render::view_name(view),
               width, height, step < 0 ? states - 1 : step, states - 1, png.size());
  return 0;
}

}  // namespace hexplan::cli
