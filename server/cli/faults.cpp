// hexplan faults: every single broken leg (6) and every pair (15) on each map, with each
// method and seed; a CSV, a Markdown table and an SVG picture (fault sets x maps coloured
// by the advance reached), progress on stderr. For a pair that cannot walk the table says
// why: no statically stable stance exists (docs/model.md §7.4, with the figure), or the
// planner fails. With --out DIR each run's plan is saved to DIR/plans/ and re-checked exactly
// as `hexplan check` does (from the saved file, docs/model.md §12): the CSV records the
// result per run, and any invalid plan makes the command exit 1 naming the plan.
#include "cli/args.h"
#include "cli/commands.h"
#include "io/files.h"
#include "plan/planner.h"
#include "gait/stance.h"
#include "plan/validate.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

namespace hexplan::cli {

namespace {

std::string fault_name(LegMask legs) {
  std::string s;
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(legs, i)) s += (s.empty() ? "L" : "+L") + std::to_string(i + 1);
  return s;
}

struct FaultRun {
  std::string map;
  std::string method;
  std::uint64_t seed = 1;
  LegMask broken = 0;
  Plan plan;
  bool done = false;
  std::string file;                   // the saved plan, relative to --out
  std::vector<Violation> violations;  // `hexplan check` on the saved file
};

std::string csv_field(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// Red (0 m) -> yellow -> green (the goal) for the picture.
std::string colour(double fraction) {
  const double f = std::clamp(fraction, 0.0, 1.0);
  const int r = static_cast<int>(f < 0.5 ? 220 : 220 - (f - 0.5) * 2 * 180);
  const int g = static_cast<int>(f < 0.5 ? 60 + f * 2 * 160 : 220 - (1 - f) * 0);
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", r, g, 60);
  return buf;
}

// The CSV's check column: "valid", or the count and the first violation as `check` prints it.
std::string check_summary(const std::vector<Violation>& violations) {
  if (violations.empty()) return "valid";
  const Violation& v = violations.front();
  return "invalid: " + std::to_string(violations.size()) + " violations, first at step " + std::to_string(v.step) +
         (v.leg >= 0 ? ", leg L" + std::to_string(v.leg + 1) : std::string()) + ": " + v.message;
}

}  // namespace

int faults_command(const Argv& argv) {
  const Args args(argv, {"maps", "methods", "seeds", "out", "preset", "set", "jobs"});
  if (!args.positionals().empty()) throw io::InputError(args.positionals()[0], "unexpected argument");
  const std::vector<std::string> maps = split_list(args.get("maps", "flat,segmented,hole,trenches,bricks"));
  const std::vector<std::string> methods = split_list(args.get("methods", "sliding-mcts"));
  if (maps.empty()) throw io::InputError("--maps", "names no map");
  if (methods.empty()) throw io::InputError("--methods", "names no method");
  for (const std::string& m : methods)
    if (!method_from_name(m)) throw io::InputError("--methods", "unknown method \"" + m + "\" (see `hexplan methods`)");
  const int seeds = static_cast<int>(args.get_int("seeds", 1, 1, 100));
  const int jobs = static_cast<int>(args.get_int("jobs", 1, 1, 64));
  Params params = io::preset_from_text(args.get("preset", kDefaultPreset));
  apply_sets(params, args.all("set"));
  const std::filesystem::path out = args.get("out", "out/faults");
  std::map<std::string, MapSpec> specs;
  std::map<std::string, std::string> map_by_name;  // the plan files are named by the map's name
  for (const std::string& m : maps) {
    specs[m] = io::load_map(m);  // fails loudly on a bad name
    const std::string& name = specs[m].name;
    if (name.empty() || name.find_first_of("/\\") != std::string::npos || name == "." || name == "..")
      throw io::InputError("--maps", "map \"" + m + "\" has name \"" + name + "\", which cannot name a plan file");
    if (map_by_name.count(name) && map_by_name[name] != m)
      throw io::InputError("--maps", "\"" + map_by_name[name] + "\" and \"" + m + "\" are both named \"" + name + "\"");
    map_by_name[name] = m;
  }
  const Robot robot(io::load_robot("elspider"));

  std::vector<LegMask> sets;  // 6 singles, then 15 pairs
  for (int i = 0; i < kLegs; ++i) sets.push_back(leg_bit(i));
  for (int i = 0; i < kLegs; ++i)
    for (int j = i + 1; j < kLegs; ++j) sets.push_back(static_cast<LegMask>(leg_bit(i) | leg_bit(j)));
  std::map<LegMask, StanceCheck> stance;
  for (LegMask f : sets) stance[f] = check_stance(robot, static_cast<LegMask>(kAllLegs & ~f), params.bm_min);

  std::vector<FaultRun> runs;
  for (LegMask f : sets)
    for (const std::string& m : maps)
      for (const std::string& method : methods)
        for (int s = 1; s <= seeds; ++s) runs.push_back({m, method, static_cast<std::uint64_t>(s), f, {}, false, {}, {}});

  std::atomic<std::size_t> next{0}, finished{0};
  std::mutex progress_mutex;
  std::exception_ptr failure;  // the first run that threw (a plan file that cannot be written)
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (std::size_t k; (k = next++) < runs.size();) try {
      FaultRun& r = runs[k];
      PlanRequest rq;
      rq.map = specs[r.map];
      rq.robot = robot.geometry();
      rq.params = params;
      rq.method = *method_from_name(r.method);
      rq.seed = r.seed;
      rq.faults = FaultSchedule::from_mask(r.broken);
      r.plan = make_plan(rq);
      // Save the plan and check it as `hexplan check` would: parsed back from the file.
      r.file = "plans/" + r.plan.map.name + "-" + r.method + "-" + fault_name(r.broken) + "-s" + std::to_string(r.seed) + ".json";
      const std::string text = io::plan_to_json(r.plan).dump(1) + "\n";
      io::write_file_atomic(out / r.file, text);
      r.violations = check_plan(io::plan_from_json(io::parse_json(text, r.file, 64)));
      r.done = true;
      const std::size_t n = ++finished;
      std::lock_guard<std::mutex> lock(progress_mutex);
      std::fprintf(stderr, "faults: %zu/%zu %s %s %s seed %llu: %s %.2f m, %s (%.0f s elapsed)\n", n, runs.size(),
                   r.map.c_str(), fault_name(r.broken).c_str(), r.method.c_str(), static_cast<unsigned long long>(r.seed),
                   status_name(r.plan.result.status), r.plan.result.advance,
                   r.violations.empty() ? "valid" : "INVALID",
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    } catch (...) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      if (!failure) failure = std::current_exception();
      next = runs.size();  // the others stop after their current run
    }
  };
  std::filesystem::create_directories(out / "plans");
  std::vector<std::thread> pool;
  for (int t = 0; t < jobs; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);

  std::ostringstream csv;
  csv << "broken,map,method,seed,preset,status,reached_goal,advance,goal_distance,steps,time_per_step_ms,reason,stance,plan,check\n";
  for (const FaultRun& r : runs) {
    const PlanResult& res = r.plan.result;
    const double goal = (specs[r.map].goal - specs[r.map].start).norm();
    csv << fault_name(r.broken) << ',' << r.map << ',' << r.method << ',' << r.seed << ',' << params.preset << ','
        << status_name(res.status) << ',' << (res.reached_goal ? "true" : "false") << ',' << res.advance << ',' << goal
        << ',' << res.steps << ',' << res.time_per_step_ms << ',' << csv_field(res.reason) << ','
        << csv_field(stance[r.broken].possible ? "possible" : stance[r.broken].reason) << ',' << csv_field(r.file) << ','
        << csv_field(check_summary(r.violations)) << '\n';
  }
  io::write_file_atomic(out / "faults.csv", csv.str());

  // Markdown: one row per fault set, one column per map and method; a cell is the goal
  // count over the seeds and the median advance.
  std::ostringstream md;
  md << "# Fault table\n\nPreset `" << params.preset << "`, seeds 1-" << seeds
     << ". A cell: runs that reached the goal / runs, and the median advance (m).\n\n| broken |";
  for (const std::string& m : maps)
    for (const std::string& method : methods) md << ' ' << m << (methods.size() > 1 ? " " + method : "") << " |";
  md << " why a pair cannot walk |\n|---|";
  for (std::size_t k = 0; k < maps.size() * methods.size(); ++k) md << "---|";
  md << "---|\n";
  std::map<std::pair<LegMask, std::string>, double> fraction;  // for the picture
  for (LegMask f : sets) {
    md << "| " << fault_name(f) << " |";
    bool all_fail = true;
    for (const std::string& m : maps)
      for (const std::string& method : methods) {
        std::vector<double> adv;
        int goals = 0;
        for (const FaultRun& r : runs)
          if (r.broken == f && r.map == m && r.method == method) {
            adv.push_back(r.plan.result.advance);
            goals += r.plan.result.reached_goal ? 1 : 0;
          }
        std::sort(adv.begin(), adv.end());
        const double median = adv.empty() ? 0 : adv[adv.size() / 2];
        char cell[64];
        std::snprintf(cell, sizeof cell, " %d/%zu, %.2f |", goals, adv.size(), median);
        md << cell;
        all_fail = all_fail && goals == 0;
        const double goal = (specs[m].goal - specs[m].start).norm();
        fraction[{f, m + "\n" + method}] = goal > 0 ? median / goal : 0;
      }
    const StanceCheck& st = stance[f];
    md << ' ' << (!st.possible ? st.reason : (all_fail && leg_count(f) == 2 ? "a stable stance exists for every swing: the planner fails" : "")) << " |\n";
  }
  std::vector<const FaultRun*> invalid;
  for (const FaultRun& r : runs)
    if (!r.violations.empty()) invalid.push_back(&r);
  if (invalid.empty()) {
    md << "\nEvery one of the " << runs.size() << " plans (in plans/) passes `hexplan check`.\n";
  } else {
    md << "\n**" << invalid.size() << " of the " << runs.size() << " plans fail `hexplan check`:**\n\n";
    for (const FaultRun* r : invalid) md << "- " << r->file << ": " << check_summary(r->violations) << "\n";
  }
  io::write_file_atomic(out / "faults.md", md.str());

  // The picture: fault sets down, maps (x methods) across, coloured by advance / goal distance.
  const int cw = 90, ch = 22, left = 70, top = 40;
  const int cols = static_cast<int>(maps.size() * methods.size()), rows = static_cast<int>(sets.size());
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << left + cols * cw + 10 << "\" height=\""
      << top + rows * ch + 30 << "\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"11\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  int c = 0;
  for (const std::string& m : maps)
    for (const std::string& method : methods) {
      svg << "<text x=\"" << left + c * cw + cw / 2 << "\" y=\"" << top - 8 << "\" text-anchor=\"middle\">" << m
          << (methods.size() > 1 ? " " + method : "") << "</text>\n";
      for (int r = 0; r < rows; ++r) {
        const double fr = fraction[{sets[static_cast<std::size_t>(r)], m + "\n" + method}];
        char label[16];
        std::snprintf(label, sizeof label, "%.0f%%", 100 * std::min(fr, 1.0));  // the last step may pass the goal
        svg << "<rect x=\"" << left + c * cw << "\" y=\"" << top + r * ch << "\" width=\"" << cw - 2 << "\" height=\""
            << ch - 2 << "\" fill=\"" << colour(fr) << "\"/><text x=\"" << left + c * cw + cw / 2 << "\" y=\""
            << top + r * ch + 15 << "\" text-anchor=\"middle\">" << label << "</text>\n";
      }
      ++c;
    }
  for (int r = 0; r < rows; ++r)
    svg << "<text x=\"" << left - 6 << "\" y=\"" << top + r * ch + 15 << "\" text-anchor=\"end\">"
        << fault_name(sets[static_cast<std::size_t>(r)]) << "</text>\n";
  svg << "<text x=\"" << left << "\" y=\"" << top + rows * ch + 20
      << "\">median advance / goal distance (preset " << params.preset << ")</text>\n</svg>\n";
  io::write_file_atomic(out / "faults.svg", svg.str());
  std::fprintf(stderr, "faults: %zu runs; wrote %s/faults.csv, faults.md, faults.svg and plans/\n", runs.size(),
               out.string().c_str());
  for (const FaultRun* r : invalid)
    std::fprintf(stderr, "faults: INVALID PLAN %s: %s\n", (out / r->file).string().c_str(), check_summary(r->violations).c_str());
  if (!invalid.empty()) {
    std::fprintf(stderr, "faults: %zu of %zu plans fail `hexplan check`\n", invalid.size(), runs.size());
    return 1;
  }
  return 0;
}

}  // namespace hexplan::cli
