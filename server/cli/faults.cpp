// hexplan faults: a named spec of `hexplan sweep` (docs/sweep.md; --resume finishes a
// stopped one). Every single broken leg (6) and every pair (15) on each map, with each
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
#include "cli/csv.h"
#include "cli/sweep.h"
#include "cli/sweep_records.h"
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
  Plan plan;                          // read back from its file, without the map's footholds; the result from the record
  std::string status;                 // the record's: a plan status, or timeout, crashed, refused
  double goal_distance = 0;           // m
  bool done = false;
  std::string file;                   // the saved plan, relative to --out
  std::string check;                  // `hexplan check` on the saved file: "valid" or "invalid: ..."
  bool valid() const { return check == "valid"; }
};


// Red (0 m) -> yellow -> green (the goal) for the picture.
std::string colour(double fraction) {
  const double f = std::clamp(fraction, 0.0, 1.0);
  const int r = static_cast<int>(f < 0.5 ? 220 : 220 - (f - 0.5) * 2 * 180);
  const int g = static_cast<int>(f < 0.5 ? 60 + f * 2 * 160 : 220 - (1 - f) * 0);
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", r, g, 60);
  return buf;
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

// The Markdown lines on the plans' checks (both modes).
std::string check_lines(const std::vector<FaultRun>& runs) {
  std::ostringstream md;
  std::vector<const FaultRun*> invalid;
  for (const FaultRun& r : runs)
    if (!r.valid()) invalid.push_back(&r);
  if (invalid.empty()) {
    md << "\nEvery one of the " << runs.size() << " plans (in plans/) passes `hexplan check`.\n";
  } else {
    md << "\n**" << invalid.size() << " of the " << runs.size() << " plans fail `hexplan check`:**\n\n";
    for (const FaultRun* r : invalid) md << "- " << r->file << ": " << r->check << "\n";
  }
  return md.str();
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
        << r.status << ',' << (res.reached_goal ? "true" : "false") << ',' << res.advance << ',' << goal
        << ',' << res.steps << ',' << res.time_per_step_ms << ',' << csv_field(res.reason, true) << ','
        << csv_field(st.possible ? "possible" : st.reason, true) << ',' << csv_field(r.file, true) << ','
        << csv_field(r.check, true) << '\n';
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
    } else if (r.plan.states.empty()) {  // no plan (the run crashed, timed out or was refused)
      v.cls = "planner";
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
    const double goal = r.goal_distance;
    csv << r.family << ',' << r.map << ',' << r.terrain_seed << ',' << r.method << ',' << r.seed << ',' << params.preset
        << ',' << (r.fault.legs == 0 ? std::string("none") : fault_name(r.fault.legs)) << ','
        << (r.fault.legs == 0 ? std::string() : std::to_string(r.fault.step)) << ',' << r.status << ','
        << (res.reached_goal ? "true" : "false") << ',' << res.advance << ',' << goal << ',' << res.steps << ','
        << res.time_per_step_ms << ',' << verdicts[k].cls << ',' << csv_field(verdicts[k].proof, true) << ','
        << csv_field(res.reason, true) << ',' << csv_field(r.file, true) << ',' << csv_field(r.check, true) << '\n';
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

void write_faults_report(const SweepSpec& spec, const std::vector<SweepRecord>& records, const std::filesystem::path& out) {
  const bool family_mode = spec.report == "families";
  const Robot robot(io::load_robot(spec.robot));
  Params params = io::preset_from_text(spec.presets.front());
  apply_sets(params, spec.combos.front());
  std::vector<FaultCase> cases;
  for (const SweepFault& f : spec.faults) cases.push_back({f.legs, f.step});
  std::map<LegMask, StanceCheck> stance;  // whether each fault set can walk at all (docs/model.md §7.4)
  for (const FaultCase& c : cases)
    if (!stance.count(c.legs)) stance[c.legs] = check_stance(robot, static_cast<LegMask>(kAllLegs & ~c.legs), params.bm_min);

  // The runs in the order the command has always listed them: built-in maps by fault case,
  // map, method and seed; families by family, terrain seed, method, seed and fault case.
  std::vector<std::pair<std::vector<std::uint64_t>, FaultRun>> keyed;
  std::vector<std::string> families;
  for (const SweepRecord& rec : records) {
    const SweepRun run = spec.run(rec.index);
    FaultRun r;
    r.map = run.map->key;
    r.family = run.map->kind == SweepMap::Kind::Family ? run.map->source : "";
    r.terrain_seed = run.map->kind == SweepMap::Kind::Family ? run.map->seed : 0;
    r.method = run.method;
    r.seed = run.seed;
    r.fault = {run.fault.legs, run.fault.step};
    r.status = rec.status;
    r.goal_distance = rec.goal_distance;
    r.file = rec.plan;
    r.check = rec.check;
    if (family_mode && !rec.plan.empty()) {  // the proofs read the plan's states
      r.plan = io::plan_from_json(io::parse_json(io::read_file(out / rec.plan), rec.plan, 64));
      r.plan.map.points = {};
      r.plan.map.regions = {};
      r.plan.map.holes = {};
    }
    PlanResult& res = r.plan.result;
    res.reached_goal = rec.reached_goal;
    res.advance = rec.advance;
    res.steps = rec.steps;
    res.time_per_step_ms = rec.time_per_step_ms;
    res.reason = rec.reason;
    if (!r.family.empty() && std::find(families.begin(), families.end(), r.family) == families.end()) families.push_back(r.family);
    const std::uint64_t map_i = static_cast<std::uint64_t>(run.map - spec.maps.data());
    const std::uint64_t case_i = static_cast<std::uint64_t>(std::find(cases.begin(), cases.end(), r.fault) - cases.begin());
    const std::uint64_t method_i =
        static_cast<std::uint64_t>(std::find(spec.methods.begin(), spec.methods.end(), run.method) - spec.methods.begin());
    keyed.push_back({family_mode ? std::vector<std::uint64_t>{map_i, method_i, run.seed, case_i}
                                 : std::vector<std::uint64_t>{case_i, map_i, method_i, run.seed},
                     std::move(r)});
  }
  std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<FaultRun> runs;
  for (auto& [key, r] : keyed) runs.push_back(std::move(r));
  const int seeds = static_cast<int>(spec.seeds.size());
  if (family_mode) {
    std::uint64_t first = UINT64_MAX;
    for (const SweepMap& m : spec.maps) first = std::min(first, m.seed);
    std::string sets_text;
    for (const std::string& item : spec.fault_items) sets_text += (sets_text.empty() ? "" : ",") + item;
    std::vector<int> steps(spec.fault_steps.begin(), spec.fault_steps.end());
    const int count = static_cast<int>(spec.maps.size() / std::max<std::size_t>(1, families.size()));
    family_report(runs, families, count, first, spec.methods, seeds, cases, sets_text, steps, stance, robot, params, out);
  } else {
    std::vector<std::string> maps;
    std::map<std::string, MapSpec> specs;
    for (const SweepMap& m : spec.maps) {
      maps.push_back(m.key);
      specs[m.key] = m.load();
    }
    builtin_report(runs, cases, maps, spec.methods, seeds, specs, stance, params, out);
  }
}

int faults_command(const Argv& argv) {
  const Args args(argv, {"maps", "family", "count", "first-seed", "sets", "fault-steps", "methods", "seeds", "out", "preset",
                         "set", "jobs"}, {"resume"});
  if (!args.positionals().empty()) throw io::InputError(args.positionals()[0], "unexpected argument");
  const bool family_mode = args.has("family");
  if (family_mode && args.has("maps"))
    throw io::InputError("--family", "and --maps exclude each other: sweep terrain families or built-in maps, not both");
  if (!family_mode)
    for (const char* o : {"count", "first-seed"})
      if (args.has(o)) throw io::InputError(std::string("--") + o, "needs --family (it counts the maps of each family)");
  const int seeds = static_cast<int>(args.get_int("seeds", 1, 1, 100));
  const int jobs = static_cast<int>(args.get_int("jobs", 1, 1, 64));
  // Built-in mode keeps its fault sets (every single leg and every pair); family mode sweeps
  // the singles and the opposite pairs, and always runs the healthy reference, first.
  const std::string sets_text = args.get("sets", family_mode ? "singles,opposite,none" : "singles,pairs");
  bool with_none = false;
  parse_sets(sets_text, with_none);  // the option's own message on a bad item
  std::vector<std::string> items;
  if (with_none || family_mode) items.push_back("none");
  for (const std::string& item : split_list(sets_text))
    if (item != "none" && std::find(items.begin(), items.end(), item) == items.end()) items.push_back(item);
  parse_steps(args.get("fault-steps", "0"));

  // The named spec (docs/sweep.md): the command's options as spec fields.
  io::json spec = {{"name", family_mode ? "faults-families" : "faults"},
                   {"report", family_mode ? "families" : "faults"},
                   {"methods", split_list(args.get("methods", "sliding-mcts"))},
                   {"seeds", "1-" + std::to_string(seeds)},
                   {"faults", items},
                   {"fault_steps", args.get("fault-steps", "0")},
                   {"presets", {args.get("preset", kDefaultPreset)}},
                   {"save_plans", true}};
  spec["maps"] = io::json::array();
  if (family_mode) {
    const int count = static_cast<int>(args.get_int("count", 1, 1, 10000));
    const std::uint64_t first = args.get_seed("first-seed", 1);
    if (static_cast<std::uint64_t>(count - 1) > static_cast<std::uint64_t>(INT64_MAX) - first)
      throw io::InputError("--first-seed", "plus --count passes the largest seed " + std::to_string(INT64_MAX));
    const std::vector<std::string> families = split_list(args.get("family"));
    if (families.empty()) throw io::InputError("--family", "names no family");
    for (std::size_t i = 0; i < families.size(); ++i)
      if (std::find(families.begin(), families.begin() + static_cast<long>(i), families[i]) != families.begin() + static_cast<long>(i))
        throw io::InputError("--family", "\"" + families[i] + "\" is listed twice");
    for (const std::string& f : families)
      spec["maps"].push_back({{"family", f}, {"seeds", std::to_string(first) + "-" + std::to_string(first + static_cast<std::uint64_t>(count - 1))}});
  } else {
    for (const std::string& m : split_list(args.get("maps", "flat,segmented,hole,trenches,bricks"))) spec["maps"].push_back(m);
  }
  const SweepSpec parsed = parse_command_spec(spec, args.all("set"),
                                              {{"methods", "--methods"}, {"params", "--set"}, {"presets", "--preset"},
                                               {"fault_steps", "--fault-steps"}, {"maps", family_mode ? "--family" : "--maps"}});
  SweepOptions o;
  o.out = args.get("out", "out/faults");
  o.jobs = jobs;
  o.resume = args.has("resume");
  o.replace = !o.resume;  // faults has always written its folder afresh
  o.tool = "faults";
  o.command_line = {"hexplan", "faults"};
  o.command_line.insert(o.command_line.end(), argv.begin(), argv.end());
  const int code = run_sweep(parsed, o);
  if (code != 0) return code;
  // Every plan was saved and checked from its file as `hexplan check` does: any invalid one fails the command.
  std::size_t invalid = 0, total = 0;
  for (const SweepRecord& r : read_records(o.out / "records.jsonl", parsed, false)) {
    ++total;
    if (r.check.rfind("invalid", 0) == 0) {
      ++invalid;
      std::fprintf(stderr, "faults: INVALID PLAN %s: %s\n", (o.out / r.plan).string().c_str(), r.check.c_str());
    }
  }
  if (invalid > 0) {
    std::fprintf(stderr, "faults: %zu of %zu plans fail `hexplan check`\n", invalid, total);
    return 1;
  }
  return 0;
}

}  // namespace hexplan::cli
