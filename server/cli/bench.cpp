// bench: the paper's random-terrain experiment (§IV-A), a named spec of `hexplan sweep`
// (docs/sweep.md): random fields of each density, each method, the planner seeded with the
// map's seed. Every run is a child process, so a run that crashes or overruns its time limit
// is recorded as such and the benchmark goes on; Ctrl-C writes what has finished. Besides the
// sweep's files, --out gets bench's own: runs.csv, summary.json, summary.md and the figures.
#include "cli/args.h"
#include "cli/commands.h"
#include "cli/sweep.h"
#include "io/files.h"

#include <cstdio>
#include <cstdlib>
#include <thread>

namespace hexplan::cli {

int bench_command(const Argv& argv) {
  const Args args(argv, {"densities", "maps", "seed", "methods", "jobs", "preset", "set", "broken", "out", "run-time-limit"},
                  {"no-figures", "resume"});
  if (!args.positionals().empty()) throw io::InputError(args.positionals()[0], "unexpected argument");
  std::vector<int> densities;
  for (const std::string& d : split_list(args.get("densities", "300,350,400"))) {
    char* end = nullptr;
    const long v = std::strtol(d.c_str(), &end, 10);
    if (*end != '\0' || v < 0 || v > 999)
      throw io::InputError("--densities", "expects foothold counts 0-999 separated by commas, got \"" + d + "\"");
    densities.push_back(static_cast<int>(v));
  }
  if (densities.empty()) throw io::InputError("--densities", "names no density");
  const int maps = static_cast<int>(args.get_int("maps", 20, 1, 999));
  const std::uint64_t seed = args.get_seed("seed", 1);
  if (seed > 9000000000000ULL) throw io::InputError("--seed", "must be at most 9e12 (map seeds are seed * 1e6 + ...)");
  const std::vector<std::string> methods =
      split_list(args.get("methods", "tripod,wave,free-gait,fast-mcts-random,fast-mcts-expert,sliding-mcts"));
  if (methods.empty()) throw io::InputError("--methods", "names no method");
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const int jobs = static_cast<int>(args.get_int("jobs", cores, 1, 64));
  const std::string limit_text = args.get("run-time-limit", "600");
  char* end = nullptr;
  const double run_limit = std::strtod(limit_text.c_str(), &end);
  if (*end != '\0' || !(run_limit >= 0.001 && run_limit <= 86400))
    throw io::InputError("--run-time-limit", "must be a number of seconds in [0.001, 86400]");
  const LegMask broken = io::broken_from_text(args.get("broken"));

  // The spec: the paper's experiment by default, so its figures stay reproducible (docs/model.md §9).
  io::json spec = {{"name", "bench"}, {"report", "bench"}, {"seeds", "map"}, {"methods", methods},
                   {"presets", {args.get("preset", "paper")}}, {"run_time_limit_s", run_limit}};
  spec["maps"] = io::json::array();
  for (int d : densities) spec["maps"].push_back({{"random", d}, {"maps", maps}, {"seed", seed}});
  SweepFault fault;
  fault.legs = broken;
  spec["faults"] = {fault.name()};
  const SweepSpec parsed =
      parse_command_spec(spec, args.all("set"), {{"methods", "--methods"}, {"params", "--set"}, {"presets", "--preset"}});
  SweepOptions o;
  o.out = args.get("out", "out");
  o.jobs = jobs;
  o.resume = args.has("resume");
  o.replace = !o.resume;  // bench has always written its folder afresh
  o.figures = !args.has("no-figures");
  o.tool = "bench";
  o.command_line = {"hexplan", "bench"};
  o.command_line.insert(o.command_line.end(), argv.begin(), argv.end());
  return run_sweep(parsed, o);
}

}  // namespace hexplan::cli
