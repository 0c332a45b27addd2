// `hexplan render --plan FILE [--view top|3d|gait|tree|sheet] [--step K] [--size WxH] --out FILE.png`
// Draws through the renderer module (render/renderer.h), loaded here on first use.
#include "cli/args.h"
#include "cli/commands.h"
#include "io/files.h"
#include "render/renderer.h"

#include <cstdio>
#include <tuple>

namespace hexplan::cli {

int render_command(const Argv& argv) {
  const Args args(argv, {"plan", "view", "step", "size", "out"});
  if (!args.positionals().empty()) throw io::InputError(args.positionals()[0], "unexpected argument");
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
  const std::string png = render::loaded::plan_png(plan, &tree, view, step, width, height);
  io::write_file_atomic(args.get("out"), png);
  std::fprintf(stderr, "%s: %s view, %dx%d px, step %d of %d, %zu bytes\n", args.get("out").c_str(), render::view_name(view),
               width, height, step < 0 ? states - 1 : step, states - 1, png.size());
  return 0;
}

}  // namespace hexplan::cli
