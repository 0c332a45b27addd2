// hexplan faults: every single broken leg (6) and every pair (15) on each map, with each
// method and seed; a CSV, a Markdown table and an SVG picture (fault sets x maps coloured
// by the advance reached), progress on stderr. For a pair that cannot walk the table says
// why: no statically stable stance exists (docs/model.md §7.4, with the figure), or the
// planner fails. With --out DIR each run's plan is saved to DIR/plans/ and re-checked exactly
// as `hexplan check` does (from the saved file, docs/model.md §12): the CSV records the
// result per run, and any invalid plan makes the command exit 1 naming the plan.
//
// With --family NAME[,NAME...] --count N instead of --maps, the maps are N of each terrain
// family (planner/terrain/families.h, seeds --first-seed .. +N-1), the fault sets by default
// every single leg, the opposite pairs and the healthy robot, and each run that misses the
// goal is classified (docs/families.md): healthy-fails, impossible (with its proof) or planner.
// That mode writes families.csv, families-summary.csv and families.md, and prints the
// summary tables on stdout.
#include "cli/args.h"
#include "cli/commands.h"
#include "io/files.h"
#include "plan/planner.h"
#include "gait/stance.h"
#include "plan/validate.h"
#include "plan/fault_proof.h"
#include "terrain/families.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>
#include <set>
#include <thread>

namespace hexplan::cli {

namespace {

std::string fault_name(LegMask legs) {
  std::string s;
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(legs, i)) s += (s.empty() ? "L" : "+L") + std::to_string(i + 1);
  return s;
}

// A fault set and the step it strikes at (docs/model.md §7.3): every leg of `legs` breaks at
// `step`. No legs: the healthy robot.
struct FaultCase {
  LegMask legs = 0;
  int step = 0;
  bool operator<(const FaultCase& o) const { return legs != o.legs ? legs < o.legs : step < o.step; }
  bool operator==(const FaultCase& o) const { return legs == o.legs && step == o.step; }
};

// "L3", "L1+L4@12" (the step when it is not the start), "none".
std::string case_name(const FaultCase& c) {
  if (c.legs == 0) return "none";
  return fault_name(c.legs) + (c.step > 0 ? "@" + std::to_string(c.step) : std::string());
}

struct FaultRun {
  std::string map;           // built-in mode: the --maps item; family mode: the map's name
  std::string family;        // family mode: the terrain family, else empty
  std::uint64_t terrain_seed = 0;  // family mode: the map's seed
  std::string method;
  std::uint64_t seed = 1;
  FaultCase fault;
  Plan plan;                          // once saved, without the map's footholds (the report needs neither)
  bool done = false;
  std::string file;                   // the saved plan, relative to --out
  std::vector<Violation> violations;  // `hexplan check` on the saved file
};

// A run not yet planned: its map (family mode: the map's name, with its family and terrain
// seed), method, planner seed and fault case.
FaultRun fault_run(const std::string& map, const std::string& method, int seed, const FaultCase& fault,
                   const std::string& family = {}, std::uint64_t terrain_seed = 0) {
  FaultRun r;
  r.map = map;
  r.family = family;
  r.terrain_seed = terrain_seed;
  r.method = method;
  r.seed = static_cast<std::uint64_t>(seed);
  r.fault = fault;
  return r;
}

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

// --sets: singles (each leg alone), opposite (L1+L4, L2+L5, L3+L6), pairs (all 15, the
// opposite ones among them), none (the healthy robot). The fault sets in the order listed,
// each once; `none` is returned apart.
std::vector<LegMask> parse_sets(const std::string& text, bool& none) {
  std::vector<LegMask> out;
  none = false;
  const auto add = [&](LegMask m) {
    if (std::find(out.begin(), out.end(), m) == out.end()) out.push_back(m);
  };
  const std::vector<std::string> items = split_list(text);
  if (items.empty()) throw io::InputError("--sets", "names no fault set (singles, opposite, pairs, none)");
  for (const std::string& item : items) {
    if (item == "singles") {
      for (int i = 0; i < kLegs; ++i) add(leg_bit(i));
    } else if (item == "opposite") {
      for (int i = 0; i < kLegs / 2; ++i) add(static_cast<LegMask>(leg_bit(i) | leg_bit(i + kLegs / 2)));
    } else if (item == "pairs") {
      for (int i = 0; i < kLegs; ++i)
        for (int j = i + 1; j < kLegs; ++j) add(static_cast<LegMask>(leg_bit(i) | leg_bit(j)));
    } else if (item == "none") {
      none = true;
    } else {
      throw io::InputError("--sets", "unknown fault set \"" + item + "\" (singles, opposite, pairs, none)");
    }
  }
  return out;
}

// --fault-steps: comma-separated steps K and ranges A-B (every step from A to B), each in
// [0, 10000]; sorted, each once, at most 1000.
std::vector<int> parse_steps(const std::string& text) {
  const auto number = [&](const std::string& t) {
    if (t.empty() || t.size() > 5 || t.find_first_not_of("0123456789") != std::string::npos || std::atoi(t.c_str()) > 10000)
      throw io::InputError("--fault-steps", "expects steps K in [0, 10000] or ranges A-B separated by commas, got \"" + text + "\"");
    return std::atoi(t.c_str());
  };
  std::set<int> steps;
  const std::vector<std::string> items = split_list(text);
  if (items.empty()) throw io::InputError("--fault-steps", "names no step");
  for (const std::string& item : items) {
    const auto dash = item.find('-');
    const int a = number(item.substr(0, dash));
    const int b = dash == std::string::npos ? a : number(item.substr(dash + 1));
    if (b < a) throw io::InputError("--fault-steps", "range \"" + item + "\" ends before it starts");
    for (int k = a; k <= b && steps.size() <= 1000; ++k) steps.insert(k);
    if (steps.size() > 1000) throw io::InputError("--fault-steps", "lists more than 1000 steps");
  }
  return {steps.begin(), steps.end()};
}

// Plans every run on `jobs` threads, saves each plan under out/plans/ and checks the saved file
// as `hexplan check` does; progress on stderr. Rethrows the first run that threw.
void run_all(std::vector<FaultRun>& runs, const std::function<MapSpec(const FaultRun&)>& map_of, const Robot& robot,
             const Params& params, const std::filesystem::path& out, int jobs) {
  std::atomic<std::size_t> next{0}, finished{0};
  std::mutex progress_mutex;
  std::exception_ptr failure;  // the first run that threw (a plan file that cannot be written)
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (std::size_t k; (k = next++) < runs.size();) try {
      FaultRun& r = runs[k];
      PlanRequest rq;
      rq.map = map_of(r);
      rq.robot = robot.geometry();
      rq.params = params;
      rq.method = *method_from_name(r.method);
      rq.seed = r.seed;
      rq.faults = FaultSchedule::from_mask(r.fault.legs, r.fault.step);
      r.plan = make_plan(rq);
      // Save the plan and check it as `hexplan check` would: parsed back from the file.
      r.file = "plans/" + r.plan.map.name + "-" + r.method + "-" + case_name(r.fault) + "-s" + std::to_string(r.seed) + ".json";
      const std::string text = io::plan_to_json(r.plan).dump(1) + "\n";
      io::write_file_atomic(out / r.file, text);
      r.violations = check_plan(io::plan_from_json(io::parse_json(text, r.file, 64)));
      // The report needs the result, the states, the start and the goal: not the footholds.
      r.plan.map.points = {};
      r.plan.map.regions = {};
      r.plan.map.holes = {};
      r.done = true;
      const std::size_t n = ++finished;
      std::lock_guard<std::mutex> lock(progress_mutex);
      std::fprintf(stderr, "faults: %zu/%zu %s %s %s seed %llu: %s %.2f m, %s (%.0f s elapsed)\n", n, runs.size(),
                   r.plan.map.name.c_str(), case_name(r.fault).c_str(), r.method.c_str(),
                   static_cast<unsigned long long>(r.seed), status_name(r.plan.result.status), r.plan.result.advance,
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
}

// The end of both modes: the invalid plans on stderr, exit 1 when there is any.
int finish(const std::vector<FaultRun>& runs, const std::filesystem::path& out) {
  std::size_t invalid = 0;
  for (const FaultRun& r : runs)
    if (!r.violations.empty()) {
      ++invalid;
      std::fprintf(stderr, "faults: INVALID PLAN %s: %s\n", (out / r.file).string().c_str(), check_summary(r.violations).c_str());
    }
  if (invalid > 0) {
    std::fprintf(stderr, "faults: %zu of %zu plans fail `hexplan check`\n", invalid, runs.size());
    return 1;
  }
  return 0;
}

// The Markdown lines on the plans' checks (both modes).
std::string check_lines(const std::vector<FaultRun>& runs) {
  std::ostringstream md;
  std::vector<const FaultRun*> invalid;
  for (const FaultRun& r : runs)
    if (!r.violations.empty()) invalid.push_back(&r);
  if (invalid.empty()) {
    md << "\nEvery one of the " << runs.size() << " plans (in plans/) passes `hexplan check`.\n";
  } else {
    md << "\n**" << invalid.size() << " of the " << runs.size() << " plans fail `hexplan check`:**\n\n";
    for (const FaultRun* r : invalid) md << "- " << r->file << ": " << check_summary(r->violations) << "\n";
  }
  return md.str();
}

std::string percent(int part, int whole) {
  if (whole == 0) return "-";
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0f%%", 100.0 * part / whole);
  return buf;
}

std::string fraction_csv(int part, int whole) {
  if (whole == 0) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", static_cast<double>(part) / whole);
  return buf;
}

// Built-in mode's report (faults.csv, faults.md, faults.svg), as before the families.
void builtin_report(const std::vector<FaultRun>& runs, const std::vector<FaultCase>& cases,
                    const std::vector<std::string>& maps, const std::vector<std::string>& methods, int seeds,
                    const std::map<std::string, MapSpec>& specs, const std::map<LegMask, StanceCheck>& stance,
                    const Params& params, const std::filesystem::path& out) {
  std::ostringstream csv;
  csv << "broken,map,method,seed,preset,status,reached_goal,advance,goal_distance,steps,time_per_step_ms,reason,stance,plan,check\n";
  for (const FaultRun& r : runs) {
    const PlanResult& res = r.plan.result;
    const MapSpec& spec = specs.at(r.map);
    const double goal = (spec.goal - spec.start).norm();
    const StanceCheck& st = stance.at(r.fault.legs);
    csv << case_name(r.fault) << ',' << r.map << ',' << r.method << ',' << r.seed << ',' << params.preset << ','
        << status_name(res.status) << ',' << (res.reached_goal ? "true" : "false") << ',' << res.advance << ',' << goal
        << ',' << res.steps << ',' << res.time_per_step_ms << ',' << csv_field(res.reason) << ','
        << csv_field(st.possible ? "possible" : st.reason) << ',' << csv_field(r.file) << ','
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
  std::map<std::pair<std::size_t, std::string>, double> fraction;  // (case, map and method): for the picture
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const FaultCase& f = cases[c];
    md << "| " << case_name(f) << " |";
    bool all_fail = true;
    for (const std::string& m : maps)
      for (const std::string& method : methods) {
        std::vector<double> adv;
        int goals = 0;
        for (const FaultRun& r : runs)
          if (r.fault == f && r.map == m && r.method == method) {
            adv.push_back(r.plan.result.advance);
            goals += r.plan.result.reached_goal ? 1 : 0;
          }
        std::sort(adv.begin(), adv.end());
        const double median = adv.empty() ? 0 : adv[adv.size() / 2];
        char cell[64];
        std::snprintf(cell, sizeof cell, " %d/%zu, %.2f |", goals, adv.size(), median);
        md << cell;
        all_fail = all_fail && goals == 0;
        const double goal = (specs.at(m).goal - specs.at(m).start).norm();
        fraction[{c, m + "\n" + method}] = goal > 0 ? median / goal : 0;
      }
    const StanceCheck& st = stance.at(f.legs);
    md << ' ' << (!st.possible ? st.reason : (all_fail && leg_count(f.legs) == 2 ? "a stable stance exists for every swing: the planner fails" : "")) << " |\n";
  }
  md << check_lines(runs);
  io::write_file_atomic(out / "faults.md", md.str());

  // The picture: fault sets down, maps (x methods) across, coloured by advance / goal distance.
  const int cw = 90, ch = 22, left = 70, top = 40;
  const int cols = static_cast<int>(maps.size() * methods.size()), rows = static_cast<int>(cases.size());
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
        const double fr = fraction[{static_cast<std::size_t>(r), m + "\n" + method}];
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
        << case_name(cases[static_cast<std::size_t>(r)]) << "</text>\n";
  svg << "<text x=\"" << left << "\" y=\"" << top + rows * ch + 20
      << "\">median advance / goal distance (preset " << params.preset << ")</text>\n</svg>\n";
  io::write_file_atomic(out / "faults.svg", svg.str());
  std::fprintf(stderr, "faults: %zu runs; wrote %s/faults.csv, faults.md, faults.svg and plans/\n", runs.size(),
               out.string().c_str());
}

// What a family-mode run came to (docs/families.md, "Classification"), in this order: the
// goal; healthy-fails when the healthy robot (same terrain, method and planner seed) misses
// the goal too; impossible when prove_goal_unreachable proves it; otherwise planner.
struct Verdict {
  std::string cls;    // goal, healthy-fails, impossible, planner
  std::string proof;  // impossible: the proof
};

// Counts of one family (and method) for the summary.
struct Tally {
  int runs = 0, goal = 0;
  int healthy_runs = 0, healthy_goal = 0;  // the reference runs
  int base = 0, base_goal = 0;             // faulted runs whose healthy counterpart reaches the goal
  int healthy_fails = 0, impossible = 0, planner = 0;
  void add(const FaultRun& r, const Verdict& v, bool healthy_reaches) {
    ++runs;
    goal += r.plan.result.reached_goal ? 1 : 0;
    if (r.fault.legs == 0) {
      ++healthy_runs;
      healthy_goal += r.plan.result.reached_goal ? 1 : 0;
    } else if (healthy_reaches) {
      ++base;
      base_goal += r.plan.result.reached_goal ? 1 : 0;
    }
    healthy_fails += v.cls == "healthy-fails" ? 1 : 0;
    impossible += v.cls == "impossible" ? 1 : 0;
    planner += v.cls == "planner" ? 1 : 0;
  }
};

// Family mode's report: families.csv (a row per run), families-summary.csv (per family and
// method, and per family with method "all"), families.md (the tables, the proofs, the
// checks); the summary tables also on stdout.
void family_report(const std::vector<FaultRun>& runs, const std::vector<std::string>& families, int count,
                   std::uint64_t first_seed, const std::vector<std::string>& methods, int seeds,
                   const std::vector<FaultCase>& cases, const std::string& sets_text, const std::vector<int>& steps,
                   const std::map<LegMask, StanceCheck>& stance, const Robot& robot, const Params& params,
                   const std::filesystem::path& out) {
  std::map<std::string, const FaultRun*> healthy;  // (map, method, seed) -> the reference run
  const auto key = [](const FaultRun& r) { return r.map + "\n" + r.method + "\n" + std::to_string(r.seed); };
  for (const FaultRun& r : runs)
    if (r.fault.legs == 0) healthy[key(r)] = &r;
  std::vector<Verdict> verdicts;
  std::vector<bool> healthy_reaches;
  for (const FaultRun& r : runs) {
    const FaultRun* h = healthy.at(key(r));
    healthy_reaches.push_back(h->plan.result.reached_goal);
    Verdict v;
    if (r.plan.result.reached_goal) {
      v.cls = "goal";
    } else if (!h->plan.result.reached_goal) {
      v.cls = "healthy-fails";
    } else {
      const FaultProof p = prove_goal_unreachable(robot, r.plan, r.fault.legs, r.fault.step, stance.at(r.fault.legs), params.bm_min);
      v.cls = p.proven ? "impossible" : "planner";
      v.proof = p.proven ? p.text : "";
    }
    verdicts.push_back(v);
  }

  std::ostringstream csv;
  csv << "family,map,terrain_seed,method,seed,preset,faults,fault_step,status,reached_goal,advance,goal_distance,steps,"
         "time_per_step_ms,class,proof,reason,plan,check\n";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const FaultRun& r = runs[k];
    const PlanResult& res = r.plan.result;
    const double goal = (r.plan.map.goal - r.plan.map.start).norm();
    csv << r.family << ',' << r.map << ',' << r.terrain_seed << ',' << r.method << ',' << r.seed << ',' << params.preset
        << ',' << (r.fault.legs == 0 ? std::string("none") : fault_name(r.fault.legs)) << ','
        << (r.fault.legs == 0 ? std::string() : std::to_string(r.fault.step)) << ',' << status_name(res.status) << ','
        << (res.reached_goal ? "true" : "false") << ',' << res.advance << ',' << goal << ',' << res.steps << ','
        << res.time_per_step_ms << ',' << verdicts[k].cls << ',' << csv_field(verdicts[k].proof) << ','
        << csv_field(res.reason) << ',' << csv_field(r.file) << ',' << csv_field(check_summary(r.violations)) << '\n';
  }
  io::write_file_atomic(out / "families.csv", csv.str());

  std::map<std::string, Tally> per_family;
  std::map<std::pair<std::string, std::string>, Tally> per_method;
  std::map<std::pair<std::size_t, std::string>, std::pair<int, int>> per_case;  // (case, family + method) -> goal, runs
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const FaultRun& r = runs[k];
    per_family[r.family].add(r, verdicts[k], healthy_reaches[k]);
    per_method[{r.family, r.method}].add(r, verdicts[k], healthy_reaches[k]);
    const std::size_t c = static_cast<std::size_t>(std::find(cases.begin(), cases.end(), r.fault) - cases.begin());
    auto& cell = per_case[{c, r.family + "\n" + r.method}];
    cell.first += r.plan.result.reached_goal ? 1 : 0;
    ++cell.second;
  }

  std::ostringstream scsv;
  scsv << "family,method,maps,runs,goal,pass_rate,healthy_runs,healthy_goal,faulted_runs_healthy_goal,"
          "faulted_goal_healthy_goal,pass_rate_healthy_goal,healthy_fails,impossible,planner\n";
  const auto summary_row = [&](const std::string& family, const std::string& method, const Tally& t) {
    scsv << family << ',' << method << ',' << count << ',' << t.runs << ',' << t.goal << ',' << fraction_csv(t.goal, t.runs)
         << ',' << t.healthy_runs << ',' << t.healthy_goal << ',' << t.base << ',' << t.base_goal << ','
         << fraction_csv(t.base_goal, t.base) << ',' << t.healthy_fails << ',' << t.impossible << ',' << t.planner << '\n';
  };
  for (const std::string& f : families) {
    for (const std::string& m : methods) summary_row(f, m, per_method[{f, m}]);
    summary_row(f, "all", per_family[f]);
  }
  io::write_file_atomic(out / "families-summary.csv", scsv.str());

  std::ostringstream tables;
  tables << "## Per family\n\n| family | maps | runs | goal | pass rate | healthy-fails | impossible | planner |\n"
            "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const std::string& f : families) {
    const Tally& t = per_family[f];
    tables << "| " << f << " | " << count << " | " << t.runs << " | " << t.goal << " | " << percent(t.goal, t.runs)
           << " | " << t.healthy_fails << " | " << t.impossible << " | " << t.planner << " |\n";
  }
  tables << "\n## Per family and method\n\n| family | method | runs | goal | pass rate | healthy reaches goal | "
            "pass rate where healthy reaches goal | healthy-fails | impossible | planner |\n"
            "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const std::string& f : families)
    for (const std::string& m : methods) {
      const Tally& t = per_method[{f, m}];
      tables << "| " << f << " | " << m << " | " << t.runs << " | " << t.goal << " | " << percent(t.goal, t.runs) << " | "
             << t.healthy_goal << "/" << t.healthy_runs << " | " << percent(t.base_goal, t.base) << " (" << t.base_goal
             << "/" << t.base << ") | " << t.healthy_fails << " | " << t.impossible << " | " << t.planner << " |\n";
    }

  std::string step_text;
  for (int k : steps) step_text += (step_text.empty() ? "" : ",") + std::to_string(k);
  std::ostringstream md;
  md << "# Fault sweep over terrain families\n\nPreset `" << params.preset << "`; terrain seeds " << first_seed << "-"
     << first_seed + static_cast<std::uint64_t>(count - 1) << " of each family; planner seeds 1-" << seeds
     << "; fault sets `" << sets_text << "` striking at step " << step_text
     << ", and the healthy robot as the reference (docs/families.md). `runs` counts the reference runs too. A run that "
        "misses the goal is `healthy-fails` when the healthy robot misses it on the same terrain with the same method "
        "and planner seed, else `impossible` when it is proven so (the proofs below), else `planner`. The pass rate "
        "where the healthy robot reaches the goal is over the faulted runs whose reference run reaches it.\n\n"
     << tables.str();
  md << "\n## Per fault set\n\nA cell: runs that reached the goal / runs.\n\n| faults |";
  for (const std::string& f : families)
    for (const std::string& m : methods) md << ' ' << f << (methods.size() > 1 ? " " + m : "") << " |";
  md << "\n|---|";
  for (std::size_t k = 0; k < families.size() * methods.size(); ++k) md << "---:|";
  md << '\n';
  for (std::size_t c = 0; c < cases.size(); ++c) {
    md << "| " << case_name(cases[c]) << " |";
    for (const std::string& f : families)
      for (const std::string& m : methods) {
        const auto it = per_case.find({c, f + "\n" + m});
        const std::pair<int, int> cell = it == per_case.end() ? std::pair<int, int>{0, 0} : it->second;
        md << ' ' << cell.first << '/' << cell.second << " |";
      }
    md << '\n';
  }
  std::size_t impossible = 0;
  for (const Verdict& v : verdicts) impossible += v.cls == "impossible" ? 1 : 0;
  if (impossible > 0) {
    md << "\n## Impossible runs\n\n";
    std::size_t listed = 0;
    for (std::size_t k = 0; k < runs.size() && listed < 50; ++k)
      if (verdicts[k].cls == "impossible") {
        md << "- " << runs[k].file << ": " << verdicts[k].proof << "\n";
        ++listed;
      }
    if (impossible > listed) md << "- ... and " << impossible - listed << " more (families.csv has every proof)\n";
  }
  md << check_lines(runs);
  io::write_file_atomic(out / "families.md", md.str());
  std::fputs(tables.str().c_str(), stdout);
  std::fflush(stdout);
  std::fprintf(stderr, "faults: %zu runs; wrote %s/families.csv, families-summary.csv, families.md and plans/\n",
               runs.size(), out.string().c_str());
}

}  // namespace

int faults_command(const Argv& argv) {
  const Args args(argv, {"maps", "family", "count", "first-seed", "sets", "fault-steps", "methods", "seeds", "out", "preset",
                         "set", "jobs"});
  if (!args.positionals().empty()) throw io::InputError(args.positionals()[0], "unexpected argument");
  const bool family_mode = args.has("family");
  if (family_mode && args.has("maps"))
    throw io::InputError("--family", "and --maps exclude each other: sweep terrain families or built-in maps, not both");
  if (!family_mode)
    for (const char* o : {"count", "first-seed"})
      if (args.has(o)) throw io::InputError(std::string("--") + o, "needs --family (it counts the maps of each family)");
  const std::vector<std::string> methods = split_list(args.get("methods", "sliding-mcts"));
  if (methods.empty()) throw io::InputError("--methods", "names no method");
  for (const std::string& m : methods)
    if (!method_from_name(m)) throw io::InputError("--methods", "unknown method \"" + m + "\" (see `hexplan methods`)");
  const int seeds = static_cast<int>(args.get_int("seeds", 1, 1, 100));
  const int jobs = static_cast<int>(args.get_int("jobs", 1, 1, 64));
  Params params = io::preset_from_text(args.get("preset", kDefaultPreset));
  apply_sets(params, args.all("set"));
  const std::filesystem::path out = args.get("out", "out/faults");
  // Built-in mode keeps its fault sets (every single leg and every pair); family mode sweeps
  // the singles and the opposite pairs, and always runs the healthy reference.
  const std::string sets_text = args.get("sets", family_mode ? "singles,opposite,none" : "singles,pairs");
  bool with_none = false;
  const std::vector<LegMask> sets = parse_sets(sets_text, with_none);
  const std::vector<int> steps = parse_steps(args.get("fault-steps", "0"));
  std::vector<FaultCase> cases;
  if (with_none || family_mode) cases.push_back({0, 0});
  for (LegMask f : sets)
    for (int k : steps) cases.push_back({f, k});
  const Robot robot(io::load_robot("elspider"));
  // Whether each fault set can walk at all (docs/model.md §7.4): after the options are checked
  // (with five working legs it takes a good part of a second per set).
  std::map<LegMask, StanceCheck> stance;
  const auto check_stances = [&] {
    for (const FaultCase& c : cases)
      if (!stance.count(c.legs)) stance[c.legs] = check_stance(robot, static_cast<LegMask>(kAllLegs & ~c.legs), params.bm_min);
  };

  std::vector<FaultRun> runs;
  if (family_mode) {
    const std::vector<std::string> known = family_names();
    std::string known_text;
    for (const std::string& n : known) known_text += (known_text.empty() ? "" : ", ") + n;
    const std::vector<std::string> families = split_list(args.get("family"));
    if (families.empty()) throw io::InputError("--family", "names no family (" + known_text + ")");
    for (std::size_t i = 0; i < families.size(); ++i) {
      if (std::find(known.begin(), known.end(), families[i]) == known.end())
        throw io::InputError("--family", "unknown terrain family \"" + families[i] + "\" (known: " + known_text + ")");
      if (std::find(families.begin(), families.begin() + static_cast<long>(i), families[i]) != families.begin() + static_cast<long>(i))
        throw io::InputError("--family", "\"" + families[i] + "\" is listed twice");
    }
    const int count = static_cast<int>(args.get_int("count", 1, 1, 10000));
    const std::uint64_t first = args.get_seed("first-seed", 1);
    if (static_cast<std::uint64_t>(count - 1) > static_cast<std::uint64_t>(INT64_MAX) - first)
      throw io::InputError("--first-seed", "plus --count passes the largest seed " + std::to_string(INT64_MAX));
    for (const std::string& f : families)
      for (int i = 0; i < count; ++i) {
        const std::uint64_t ts = first + static_cast<std::uint64_t>(i);
        const std::string name = "family-" + f + "-seed" + std::to_string(ts);  // as generate_family names it
        for (const std::string& method : methods)
          for (int s = 1; s <= seeds; ++s)
            for (const FaultCase& c : cases) runs.push_back(fault_run(name, method, s, c, f, ts));
      }
    check_stances();
    // Each run draws its map again (a few milliseconds): the maps are not all held at once.
    run_all(runs, [](const FaultRun& r) { return make_family_map(r.family, r.terrain_seed); }, robot, params, out, jobs);
    family_report(runs, families, count, first, methods, seeds, cases, sets_text, steps, stance, robot, params, out);
    return finish(runs, out);
  }

  const std::vector<std::string> maps = split_list(args.get("maps", "flat,segmented,hole,trenches,bricks"));
  if (maps.empty()) throw io::InputError("--maps", "names no map");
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
  for (const FaultCase& c : cases)
    for (const std::string& m : maps)
      for (const std::string& method : methods)
        for (int s = 1; s <= seeds; ++s) runs.push_back(fault_run(m, method, s, c));
  check_stances();
  run_all(runs, [&specs](const FaultRun& r) { return specs.at(r.map); }, robot, params, out, jobs);
  builtin_report(runs, cases, maps, methods, seeds, specs, stance, params, out);
  return finish(runs, out);
}

}  // namespace hexplan::cli
