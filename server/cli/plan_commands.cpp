// plan, map, methods, params, check.
#include "cli/args.h"
#include "cli/commands.h"
#include "io/files.h"
#include "plan/planner.h"
#include "plan/validate.h"
#include "terrain/families.h"

#include <cstdint>
#include <cstdio>
#include <iostream>

namespace hexplan::cli {

namespace {

void write_output(const std::string& out, const std::string& text) {
  if (out.empty() || out == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fflush(stdout);
  } else {
    io::write_file_atomic(out, text);
  }
}

std::string summary(const Plan& p) {
  const PlanResult& r = p.result;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s on %s (seed %llu): %s, advance %.3f m in %d steps (%.3f m/step), %.3f s (%.3f ms/step), %llu nodes, %llu rollouts: %s",
                method_info(p.method).name, p.map.name.c_str(), static_cast<unsigned long long>(p.seed),
                status_name(r.status), r.advance, r.steps, r.avg_step_length, r.planning_time_s, r.time_per_step_ms,
                static_cast<unsigned long long>(r.nodes), static_cast<unsigned long long>(r.rollouts), r.reason.c_str());
  return buf;
}

}  // namespace

int plan_command(const Argv& argv) {
  const Args args(argv, {"map", "method", "seed", "broken", "fault", "preset", "set", "out", "robot"}, {"tree"});
  if (!args.positionals().empty()) throw io::InputError(args.positionals()[0], "unexpected argument");
  if (!args.has("map")) throw io::InputError("--map", "is required (a built-in map name or a path)");
  if (!args.has("method")) throw io::InputError("--method", "is required (see `hexplan methods`)");
  PlanRequest rq;
  const auto method = method_from_name(args.get("method"));
  if (!method) throw io::InputError("--method", "unknown method \"" + args.get("method") + "\" (see `hexplan methods`)");
  rq.method = *method;
  rq.map = io::load_map(args.get("map"));
  rq.robot = io::load_robot(args.get("robot", "elspider"));
  rq.seed = args.get_seed("seed", 1);
  rq.broken = io::broken_from_text(args.get("broken"));
  rq.faults = io::faults_from_text(args.all("fault"), "--fault", FaultSchedule::from_mask(rq.broken));
  rq.broken = rq.faults.at(0);  // the legs broken at the start, also in rq.faults
  rq.params = io::preset_from_text(args.get("preset", kDefaultPreset));
  apply_sets(rq.params, args.all("set"));
  PlanRun run(rq);
  run.run_to_end();
  const Plan plan = run.plan();
  io::json j = io::plan_to_json(plan);
  if (args.has("tree")) j["tree"] = io::tree_to_json(run.tree_records());
  write_output(args.get("out"), j.dump(1) + "\n");
  std::fprintf(stderr, "%s\n", summary(plan).c_str());
  return 0;
}

namespace {

// hexplan map family NAME --seed S: a map of a terrain family (docs/families.md), points and
// regions listed, so that it loads with `hexplan plan --map FILE` as it is.
int map_family(const Args& args) {
  const std::vector<std::string> names = family_names();
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  if (args.positionals().size() != 2)
    throw io::InputError("map family", "expects one family name: hexplan map family NAME --seed S (families: " + known + ")");
  if (args.has("count")) throw io::InputError("--count", "is not an option of `map family` (the seed draws the count)");
  if (!args.has("seed")) throw io::InputError("--seed", "is required (a whole number in [0, " + std::to_string(INT64_MAX) + "])");
  const std::string family = args.positionals()[1];
  if (family_summary(family).empty())
    throw io::InputError("family", "unknown terrain family \"" + family + "\" (known: " + known + ")");
  const std::uint64_t seed = args.get_seed("seed", 1);
  MapSpec m = make_family_map(family, seed);
  if (args.has("name")) {
    if (!io::valid_map_name(args.get("name")))
      throw io::InputError("--name", "must be 1-64 characters of A-Z, a-z, 0-9, _ and -, not starting with -, got \"" +
                                         args.get("name") + "\"");
    m.name = args.get("name");
  }
  write_output(args.get("out"), io::map_to_json(m).dump(1) + "\n");
  return 0;
}

}  // namespace

int map_command(const Argv& argv) {
  const Args args(argv, {"count", "seed", "name", "out"});
  if (!args.positionals().empty() && args.positionals()[0] == "family") return map_family(args);
  if (args.positionals().size() != 1 || args.positionals()[0] != "random")
    throw io::InputError("map", "the map generators are `hexplan map random --count N --seed S` and `hexplan map family NAME --seed S`");
  MapSpec m;
  const int count = static_cast<int>(args.get_int("count", 300, 0, io::kMaxRandomCount));
  const std::uint64_t seed = args.get_seed("seed", 1);
  m.name = args.get("name", "random-" + std::to_string(count) + "-seed" + std::to_string(seed));
  m.description = "Paper random field (§IV-A): " + std::to_string(count) + " footholds uniform at random, seed " +
                  std::to_string(seed) + ".";
  m.random = RandomField{count, seed};
  expand_random(m);
  write_output(args.get("out"), io::map_to_json(m).dump(1) + "\n");
  return 0;
}

int methods_command(const Argv& argv) {
  const Args args(argv, {}, {"json"});
  if (args.has("json")) {
    std::printf("%s\n", io::method_registry_json().dump(2).c_str());
    return 0;
  }
  for (const MethodInfo& m : method_registry()) std::printf("%-17s %-26s %s\n", m.name, m.title, m.help);
  return 0;
}

int params_command(const Argv& argv) {
  const Args args(argv, {}, {"json"});
  if (args.has("json")) {
    std::printf("%s\n", io::param_registry_json().dump(2).c_str());
    return 0;
  }
  std::printf("%-21s %-10s %-22s %-6s %-14s %s\n", "name", "default", "range", "unit", "methods", "meaning");
  for (const ParamInfo& p : param_registry()) {
    char range[64];
    std::snprintf(range, sizeof range, "[%g, %g]", p.min_value, p.max_value);
    std::printf("%-21s %-10g %-22s %-6s %-14s %s\n", p.name, p.default_value, range, p.unit, p.methods, p.help);
  }
  return 0;
}

int check_command(const Argv& argv) {
  const Args args(argv, {});
  if (args.positionals().size() != 1) throw io::InputError("check", "expects one plan file: hexplan check PLAN.json");
  const std::string path = args.positionals()[0];
  const Plan plan = io::plan_from_json(io::parse_json(io::read_file(path), path, 64));
  const std::vector<Violation> violations = check_plan(plan);
  for (const Violation& v : violations) {
    if (v.leg >= 0) std::printf("step %d, leg L%d: %s\n", v.step, v.leg + 1, v.message.c_str());
    else std::printf("step %d: %s\n", v.step, v.message.c_str());
  }
  const int transitions = static_cast<int>(plan.states.size()) - 1;
  if (violations.empty()) {
    std::printf("valid: %zu states, %d transitions satisfy every invariant of docs/model.md §12\n", plan.states.size(),
                std::max(transitions, 0));
    return 0;
  }
  std::printf("invalid: %zu violations in %d transitions\n", violations.size(), std::max(transitions, 0));
  return 1;
}

}  // namespace hexplan::cli
