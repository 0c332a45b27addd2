// The files a sweep folder's records make (docs/sweep.md "Outputs"): outcomes.csv,
// results.csv, summary.md, the OMPL benchmark logs, and `hexplan bench`'s files.
#include "cli/bench_report.h"
#include "cli/csv.h"
#include "cli/sweep_records.h"
#include "io/files.h"
#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

namespace hexplan::cli {

namespace {

using io::json;
namespace fs = std::filesystem;


std::string fixed(double v, int digits = 6) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// The columns of outcomes.csv: a run's identity and what it came to. Each is the same
// whatever machine, shard or rank ran the run (the plan is deterministic, docs/model.md), so
// a merged sweep's outcomes.csv equals the one-machine file byte for byte.
const char* kOutcomeHeader =
    "index,id,map,method,seed,preset,params,faults,status,reached_goal,advance,goal_distance,steps,avg_step_length,"
    "mean_margin,nodes,rollouts,iterations,check,reason";

std::string outcome_cells(const SweepRecord& r, const SweepRun& run) {
  std::ostringstream s;
  s << r.index << ',' << r.id << ',' << csv_field(run.map->key) << ',' << run.method << ',' << run.seed << ',' << run.preset
    << ',' << csv_field(run.params_text()) << ',' << run.fault.name() << ',' << r.status << ','
    << (r.reached_goal ? "true" : "false") << ',' << fixed(r.advance) << ',' << fixed(r.goal_distance) << ',' << r.steps
    << ',' << fixed(r.avg_step_length) << ',' << fixed(r.mean_margin) << ',' << r.nodes << ',' << r.rollouts << ','
    << r.iterations << ',' << csv_field(r.check) << ',' << csv_field(r.reason);
  return s.str();
}


// The group a map belongs to in the summary: its family, its random field's density, or itself.
std::string map_group(const SweepMap& m) {
  switch (m.kind) {
    case SweepMap::Kind::Family: return "family " + m.source;
    case SweepMap::Kind::Random: return "random " + std::to_string(m.density);
    default: return m.key;
  }
}

struct SummaryTally {
  int runs = 0, goal = 0, failed = 0;  // failed: crashed, timeout or refused
  double advance = 0, steps = 0, time_per_step_ms = 0, step_length = 0;
  void add(const SweepRecord& r) {
    ++runs;
    goal += r.reached_goal ? 1 : 0;
    failed += (r.status == "crashed" || r.status == "timeout" || r.status == "refused") ? 1 : 0;
    advance += r.advance;
    steps += r.steps;
    time_per_step_ms += r.time_per_step_ms;
    step_length += r.avg_step_length;
  }
  std::string row() const {
    char buf[256];
    const double n = runs > 0 ? runs : 1;
    std::snprintf(buf, sizeof buf, "%d | %d | %s | %.2f | %.1f | %.3f | %.3g | %d", runs, goal, percent(goal, runs).c_str(),
                  advance / n, steps / n, step_length / n, time_per_step_ms / n, failed);
    return buf;
  }
};

std::string summary_md(const SweepSpec& spec, const std::vector<SweepRecord>& records, const json& meta) {
  std::vector<std::string> groups;
  std::map<std::pair<std::string, std::string>, SummaryTally> by_group, by_fault;
  std::map<std::string, SummaryTally> by_method;
  std::vector<std::string> fault_names;
  for (const SweepFault& f : spec.faults) fault_names.push_back(f.name());
  for (const SweepRecord& r : records) {
    const SweepRun run = spec.run(r.index);
    const std::string g = map_group(*run.map);
    if (std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
    by_group[{g, run.method}].add(r);
    by_fault[{run.fault.name(), run.method}].add(r);
    by_method[run.method].add(r);
  }
  std::ostringstream md;
  md << "# Sweep `" << spec.name << "`\n\n"
     << records.size() << " of the " << spec.run_count() << " runs of the spec (hash " << spec.hash << "), "
     << meta.value("state", std::string("?")) << ". hexplan " << meta.value("hexplan_version", std::string("?")) << ", commit "
     << meta.value("commit", std::string("?")) << "; sweep.json has the spec and the provenance of each session.\n\n"
     << "Columns: runs, runs that reached the goal, pass rate, mean advance (m), mean steps, mean step length (m), "
        "mean time per step (ms), failed runs (crashed, timed out or refused).\n\n"
     << "## Per method\n\n| method | runs | goal | pass rate | advance | steps | step length | ms/step | failed |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const std::string& m : spec.methods)
    if (by_method.count(m)) md << "| " << m << " | " << by_method[m].row() << " |\n";
  md << "\n## Per map group and method\n\n| maps | method | runs | goal | pass rate | advance | steps | step length | ms/step | failed |\n"
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const std::string& g : groups)
    for (const std::string& m : spec.methods)
      if (by_group.count({g, m})) md << "| " << g << " | " << m << " | " << by_group[{g, m}].row() << " |\n";
  md << "\n## Pass rate per fault set\n\nA cell: runs that reached the goal / runs.\n\n| faults |";
  for (const std::string& m : spec.methods) md << ' ' << m << " |";
  md << "\n|---|";
  for (std::size_t k = 0; k < spec.methods.size(); ++k) md << "---:|";
  md << '\n';
  for (const std::string& f : fault_names) {
    md << "| " << f << " |";
    for (const std::string& m : spec.methods) {
      const auto it = by_fault.find({f, m});
      md << ' ' << (it == by_fault.end() ? std::string("-") : std::to_string(it->second.goal) + "/" + std::to_string(it->second.runs) +
                                                               " (" + percent(it->second.goal, it->second.runs) + ")")
         << " |";
    }
    md << '\n';
  }
  std::size_t invalid = 0;
  for (const SweepRecord& r : records) invalid += r.check.rfind("invalid", 0) == 0 ? 1 : 0;
  md << "\n" << (invalid == 0 ? "Every plan passes `hexplan check`." : std::to_string(invalid) + " plans fail `hexplan check` (outcomes.csv, column check).")
     << "\n";
  return md.str();
}

// OMPL's benchmark log format (what ompl::tools::Benchmark writes and ompl_benchmark_statistics
// reads): one file per experiment, a map and a fault set; each method x preset x parameter
// combination a planner, each planner seed a run.
const std::vector<std::string> kStatusEnum = {"goal", "stuck", "budget", "cancelled", "running", "timeout", "crashed", "refused"};

std::string ompl_real(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string safe_file_part(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '_') ? c : '_';
  return out;
}

void write_ompl(const SweepSpec& spec, const std::vector<SweepRecord>& records, const json& meta, const fs::path& dir) {
  struct Planner {
    std::string name;  // "sliding-mcts", with the preset and parameters when the spec has more than one
    SweepRun run;      // of the first record (method, preset, params)
    std::vector<const SweepRecord*> runs;
  };
  // experiment name -> (planner name -> planner), in index order of their first run
  std::vector<std::string> experiments;
  std::map<std::string, std::vector<Planner>> planners;
  const bool named_by_preset = spec.presets.size() > 1, named_by_params = spec.combos.size() > 1;
  for (const SweepRecord& r : records) {
    const SweepRun run = spec.run(r.index);
    // One token: ompl_benchmark_statistics reads the experiment name as the line's last word.
    const std::string exp = run.map->key + ":" + run.fault.name();
    if (!planners.count(exp)) experiments.push_back(exp);
    std::vector<Planner>& ps = planners[exp];
    std::string name = run.method;
    if (named_by_preset || named_by_params) name += " [" + run.preset + (run.sets.empty() ? "" : " " + run.params_text()) + "]";
    auto it = std::find_if(ps.begin(), ps.end(), [&](const Planner& p) { return p.name == name; });
    if (it == ps.end()) {
      ps.push_back({name, run, {}});
      it = ps.end() - 1;
    }
    it->runs.push_back(&r);
  }
  fs::remove_all(dir);
  fs::create_directories(dir);
  const json& session = meta["sessions"].back();
  for (const std::string& exp : experiments) {
    std::ostringstream o;
    double total = 0;
    for (const Planner& p : planners[exp])
      for (const SweepRecord* r : p.runs) total += r->planning_time_s;
    const SweepRun first = planners[exp].front().run;
    o << "hexplan version " << meta.value("hexplan_version", std::string("?")) << "\n"
      << "Experiment " << exp << "\n"
      << "4 experiment properties\n"
      << "map TEXT = " << first.map->key << "\n"
      << "faults TEXT = " << first.fault.name() << "\n"
      << "sweep TEXT = " << spec.name << "\n"
      << "spec_hash TEXT = " << spec.hash << "\n"
      << "Running on " << session.value("host", std::string("unknown")) << "\n"
      << "Starting at " << session.value("date", std::string("unknown")) << "\n"
      << "<<<|\nhexplan sweep \"" << spec.name << "\" (commit " << meta.value("commit", std::string("?")) << "): " << spec.source.dump()
      << "\n|>>>\n"
      << "<<<|\n" << session.value("cpu_model", std::string("unknown")) << ", " << session.value("cores", 0) << " cores\n|>>>\n"
      << "0 is the random seed\n"
      << ompl_real(spec.run_time_limit_s) << " seconds per run\n"
      << "0 MB per run\n";
    std::set<std::size_t> counts;
    for (const Planner& p : planners[exp]) counts.insert(p.runs.size());
    if (counts.size() == 1) o << *counts.begin() << " runs per planner\n";
    o << ompl_real(total) << " seconds spent to collect the data\n"
      << "1 enum types\nstatus";
    for (const std::string& s : kStatusEnum) o << '|' << s;
    o << "\n" << planners[exp].size() << " planners\n";
    for (const Planner& p : planners[exp]) {
      o << p.name << "\n3 common properties\n"
        << "method = " << p.run.method << "\npreset = " << p.run.preset << "\nparams = "
        << (p.run.sets.empty() ? std::string("(defaults)") : p.run.params_text()) << "\n"
        << "14 properties for each run\n"
        << "solved BOOLEAN\nreached_goal BOOLEAN\nstatus ENUM\ntime REAL\nadvance REAL\ngoal_distance REAL\nsteps INTEGER\n"
           "avg_step_length REAL\nmean_margin REAL\ntime_per_step_ms REAL\nnodes INTEGER\nrollouts INTEGER\nseed INTEGER\n"
           "valid_plan BOOLEAN\n"
        << p.runs.size() << " runs\n";
      for (const SweepRecord* r : p.runs) {
        const SweepRun run = spec.run(r->index);
        const auto st = std::find(kStatusEnum.begin(), kStatusEnum.end(), r->status) - kStatusEnum.begin();
        o << (r->reached_goal ? 1 : 0) << "; " << (r->reached_goal ? 1 : 0) << "; " << st << "; " << ompl_real(r->planning_time_s)
          << "; " << ompl_real(r->advance) << "; " << ompl_real(r->goal_distance) << "; " << r->steps << "; "
          << ompl_real(r->avg_step_length) << "; " << ompl_real(r->mean_margin) << "; " << ompl_real(r->time_per_step_ms) << "; "
          << r->nodes << "; " << r->rollouts << "; " << run.seed << "; " << (r->check == "valid" ? 1 : 0) << "; \n";
      }
      if (method_info(*method_from_name(p.run.method)).search) {
        // Progress: the advance over planning time, a sample at the start and after each step.
        o << "2 progress properties for each run\ntime REAL\nadvance REAL\n" << p.runs.size() << " runs\n";
        for (const SweepRecord* r : p.runs) {
          for (const auto& [t, a] : r->progress) o << ompl_real(t) << ',' << ompl_real(a) << ",;";
          o << "\n";
        }
      }
      o << ".\n";
    }
    io::write_file_atomic(dir / (safe_file_part(exp) + ".log"), o.str());
  }
}

// `hexplan bench`'s files from the records of a spec of random fields.
void write_bench_report(const SweepSpec& spec, const std::vector<SweepRecord>& records, const json& meta, const fs::path& out,
                        bool figures) {
  std::vector<BenchRow> rows;
  std::vector<int> densities;
  for (const SweepMap& m : spec.maps)
    if (std::find(densities.begin(), densities.end(), m.density) == densities.end()) densities.push_back(m.density);
  for (const SweepRecord& r : records) {
    const SweepRun run = spec.run(r.index);
    BenchRow b;
    b.density = run.map->density;
    b.map_index = run.map->map_index;
    b.map_seed = run.map->seed;
    b.method = run.method;
    b.status = r.status;
    b.reason = r.reason;
    b.reached_goal = r.reached_goal;
    b.advance = r.advance;
    b.steps = r.steps;
    b.avg_step_length = r.avg_step_length;
    b.mean_margin = r.mean_margin;
    b.planning_time_s = r.planning_time_s;
    b.time_per_step_ms = r.time_per_step_ms;
    b.nodes = r.nodes;
    b.rollouts = r.rollouts;
    rows.push_back(b);
  }
  json config = spec.source;
  config["runs"] = rows.size();
  config["planned_runs"] = spec.run_count();
  config["state"] = meta.value("state", std::string("?"));
  const std::vector<BenchCell> cells = aggregate(rows, densities, spec.methods);
  io::write_file_atomic(out / "runs.csv", runs_csv(rows));
  io::write_file_atomic(out / "summary.json", summary_json(cells, config).dump(1) + "\n");
  io::write_file_atomic(out / "summary.md", summary_md(cells, config));
  if (figures && !rows.empty()) write_figures(out, rows, cells, densities, spec.methods);
}

// The summary's figures (Figs. 11b and 12a of the paper, by map group instead of density, and
// the pass rate per fault set): fig_pass_rate_per_fault.png, fig_mean_advance.png (mean +- sd),
// fig_time_per_step.png (median, and the range over the runs).
void write_summary_figures(const SweepSpec& spec, const std::vector<SweepRecord>& records, const fs::path& out) {
  using render::BarChart;
  using render::ChartSeries;
  std::vector<std::string> groups, faults;
  std::map<std::pair<std::string, std::string>, std::vector<const SweepRecord*>> by_group, by_fault;
  for (const SweepFault& f : spec.faults) faults.push_back(f.name());
  for (const SweepRecord& r : records) {
    const SweepRun run = spec.run(r.index);
    const std::string g = map_group(*run.map);
    if (std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
    by_group[{g, run.method}].push_back(&r);
    by_fault[{run.fault.name(), run.method}].push_back(&r);
  }
  BarChart pass{"Pass rate per fault set", "runs that reached the goal (%)", faults, {}, "fault set"};
  BarChart advance{"Mean advance per map group, mean +- sd", "advance (m)", groups, {}, "maps"};
  BarChart time{"Time per step per map group, median and range", "time per step (ms)", groups, {}, "maps"};
  const double nan = std::nan("");
  for (std::size_t k = 0; k < spec.methods.size(); ++k) {
    const std::string& m = spec.methods[k];
    ChartSeries p, a, t;
    p.name = a.name = t.name = m;
    p.color = a.color = t.color = static_cast<int>(k);
    for (const std::string& f : faults) {
      const auto it = by_fault.find({f, m});
      int goal = 0;
      if (it != by_fault.end())
        for (const SweepRecord* r : it->second) goal += r->reached_goal ? 1 : 0;
      p.y.push_back(it == by_fault.end() || it->second.empty() ? nan : 100.0 * goal / static_cast<double>(it->second.size()));
    }
    for (const std::string& g : groups) {
      const auto it = by_group.find({g, m});
      if (it == by_group.end() || it->second.empty()) {
        for (auto* v : {&a.y, &a.lo, &a.hi, &t.y, &t.lo, &t.hi}) v->push_back(nan);
        continue;
      }
      double sum = 0, sq = 0;
      std::vector<double> times;
      for (const SweepRecord* r : it->second) {
        sum += r->advance;
        sq += r->advance * r->advance;
        if (r->steps > 0) times.push_back(r->time_per_step_ms);
      }
      const double n = static_cast<double>(it->second.size()), mean = sum / n;
      const double sd = n > 1 ? std::sqrt(std::max(0.0, (sq - n * mean * mean) / (n - 1))) : 0;
      a.y.push_back(mean);
      a.lo.push_back(mean - sd);
      a.hi.push_back(mean + sd);
      std::sort(times.begin(), times.end());
      t.y.push_back(times.empty() ? nan : times[times.size() / 2]);
      t.lo.push_back(times.empty() ? nan : times.front());
      t.hi.push_back(times.empty() ? nan : times.back());
    }
    pass.series.push_back(p);
    advance.series.push_back(a);
    time.series.push_back(t);
  }
  io::write_file_atomic(out / "fig_pass_rate_per_fault.png", render::loaded::bar_chart_png(pass, 1100, 600));
  io::write_file_atomic(out / "fig_mean_advance.png", render::loaded::bar_chart_png(advance, 1100, 600));
  io::write_file_atomic(out / "fig_time_per_step.png", render::loaded::bar_chart_png(time, 1100, 600));
}

}  // namespace

void write_sweep_outputs(const SweepSpec& spec, const std::vector<SweepRecord>& records, const json& meta, const fs::path& out,
                         bool ompl, bool figures) {
  std::string outcomes = std::string(kOutcomeHeader) + "\n";
  std::string results = std::string(kOutcomeHeader) + ",planning_time_s,time_per_step_ms\n";
  for (const SweepRecord& r : records) {
    const SweepRun run = spec.run(r.index);
    const std::string cells = outcome_cells(r, run);
    outcomes += cells + "\n";
    results += cells + "," + fixed(r.planning_time_s) + "," + fixed(r.time_per_step_ms, 4) + "\n";
  }
  io::write_file_atomic(out / "outcomes.csv", outcomes);
  io::write_file_atomic(out / "results.csv", results);
  if (spec.report == "bench") {
    write_bench_report(spec, records, meta, out, figures);  // bench's own summary.md
    io::write_file_atomic(out / "sweep-summary.md", summary_md(spec, records, meta));
  } else {
    io::write_file_atomic(out / "summary.md", summary_md(spec, records, meta));
    if (spec.report == "faults" || spec.report == "families") write_faults_report(spec, records, out);
  }
  if (ompl) write_ompl(spec, records, meta, out / "ompl");
  if (figures && !records.empty() && spec.report != "bench") write_summary_figures(spec, records, out);
}

}  // namespace hexplan::cli
