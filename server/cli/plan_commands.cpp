// plan, map, methods, params, check.
#include "cli/args.h"
#include "cli/commands.h"
#include "io/files.h"
#include "io/run_request.h"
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

// A command-line value as JSON: a number when it reads as one, else the text (so that the
// request builder judges it, with the message the API gives for the same value).
io::json value_json(const std::string& text) {
  if (!text.empty() && text.find_first_not_of("0123456789+-.eE") == std::string::npos) {
    io::json j = io::json::parse(text, nullptr, false);
    if (j.is_number()) return j;
  }
  return text;
}

// `hexplan plan`'s options as a POST /api/runs body (without the map, loaded apart).
io::json plan_request_body(const Args& args) {
  io::json body = io::json::object();
  body["method"] = args.get("method");
  if (args.has("seed")) body["seed"] = value_json(args.get("seed"));
  // --broken 2,5 -> "broken_legs": [2, 5]; --fault 3@12 -> "faults": [{"leg": 3, "step": 12}]
  // (a fault without @STEP strikes at step 0).
  if (args.has("broken")) {
    io::json legs = io::json::array();
    for (const std::string& item : split_list(args.get("broken"))) legs.push_back(value_json(item));
    body["broken_legs"] = legs;
  }
  if (args.has("fault")) {
    io::json faults = io::json::array();
    for (const std::string& item : args.all("fault")) {
      const auto at = item.find('@');
      faults.push_back({{"leg", value_json(item.substr(0, at))},
                        {"step", at == std::string::npos ? io::json(0) : value_json(item.substr(at + 1))}});
    }
    body["faults"] = faults;
  }
  // --preset P --set name=value... -> "params": {"preset": P, "name": value, ...}
  io::json params = io::json::object();
  if (args.has("preset")) params["preset"] = args.get("preset");
  for (const std::string& item : args.all("set")) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) throw io::InputError("--set", "expects name=value, got \"" + item + "\"");
    params[item.substr(0, eq)] = value_json(item.substr(eq + 1));
  }
  if (!params.empty()) body["params"] = params;
  return body;
}

}  // namespace

int plan_command(const Argv& argv) {
  const Args args(argv, {"map", "method", "seed", "broken", "fault", "preset", "set", "out", "robot"}, {"tree"});
  if (!args.positionals().empty()) throw io::InputError(args.positionals()[0], "unexpected argument");
  if (!args.has("map")) throw io::InputError("--map", "is required (a built-in map name or a path)");
  if (!args.has("method")) throw io::InputError("--method", "is required (see `hexplan methods`)");
  // The options become the API's request body, built by the one request builder
  // (io/run_request.h): the same request plans the same, or fails with the same message
  // (naming the API's field), here and in POST /api/runs.
  const PlanRequest rq = io::build_run_request(
                             plan_request_body(args), [&] { return io::load_map(args.get("map")); }, {},
                             args.get("robot", "elspider"))
                             .request;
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
