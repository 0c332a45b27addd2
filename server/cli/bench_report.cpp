#include "cli/bench_report.h"
#include "cli/csv.h"

#include "io/files.h"
#include "plan/plan.h"

#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace hexplan::cli {

std::uint64_t bench_map_seed(std::uint64_t seed, int density, int map_index) {
  return seed * 1000000ULL + static_cast<std::uint64_t>(density) * 1000ULL + static_cast<std::uint64_t>(map_index);
}

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
std::string title_of(const std::string& method) {
  const auto m = method_from_name(method);
  return m ? method_info(*m).title : method;
}
}  // namespace

std::vector<BenchCell> aggregate(const std::vector<BenchRow>& rows, const std::vector<int>& densities,
                                 const std::vector<std::string>& methods) {
  std::vector<BenchCell> cells;
  for (int d : densities)
    for (const std::string& m : methods) {
      BenchCell c;
      c.density = d;
      c.method = m;
      std::vector<double> adv, tps;
      double step_sum = 0;
      for (const BenchRow& r : rows) {
        if (r.density != d || r.method != m) continue;
        ++c.runs;
        adv.push_back(r.advance);  // a crashed run has advance 0; a timed-out one what it planned
        if (r.status == "crashed" || r.status == "timeout") {
          ++c.failed;
          continue;
        }
        if (r.reached_goal) ++c.passed;
        step_sum += r.avg_step_length;
        if (r.steps > 0) tps.push_back(r.time_per_step_ms);
      }
      if (c.runs == 0) continue;
      c.pass_rate = static_cast<double>(c.passed) / c.runs;
      for (double a : adv) c.mean_advance += a / static_cast<double>(adv.size());
      double ss = 0;
      for (double a : adv) ss += (a - c.mean_advance) * (a - c.mean_advance);
      c.sd_advance = adv.size() > 1 ? std::sqrt(ss / static_cast<double>(adv.size() - 1)) : 0.0;
      const int ok = c.runs - c.failed;
      c.mean_step_length = ok > 0 ? step_sum / ok : 0.0;
      c.median_time_per_step_ms = median(tps);
      for (double t : tps) c.mean_time_per_step_ms += t / static_cast<double>(tps.size());
      cells.push_back(c);
    }
  return cells;
}

std::string runs_csv(const std::vector<BenchRow>& rows) {
  std::ostringstream out;
  out << "density,map,map_seed,method,status,reached_goal,advance,steps,avg_step_length,mean_margin,"
         "planning_time_s,time_per_step_ms,nodes,rollouts,reason\n";
  char buf[512];
  for (const BenchRow& r : rows) {
    std::snprintf(buf, sizeof buf, "%d,%d,%llu,%s,%s,%s,%.6f,%d,%.6f,%.6f,%.6f,%.6f,%llu,%llu,", r.density,
                  r.map_index, static_cast<unsigned long long>(r.map_seed), r.method.c_str(), r.status.c_str(),
                  r.reached_goal ? "true" : "false", r.advance, r.steps, r.avg_step_length, r.mean_margin,
                  r.planning_time_s, r.time_per_step_ms, static_cast<unsigned long long>(r.nodes),
                  static_cast<unsigned long long>(r.rollouts));
    out << buf << csv_field(r.reason) << "\n";
  }
  return out.str();
}

io::json summary_json(const std::vector<BenchCell>& cells, const io::json& config) {
  io::json arr = io::json::array();
  for (const BenchCell& c : cells)
    arr.push_back({{"density", c.density},
                   {"method", c.method},
                   {"runs", c.runs},
                   {"passed", c.passed},
                   {"failed", c.failed},
                   {"pass_rate", c.pass_rate},
                   {"mean_advance", c.mean_advance},
                   {"sd_advance", c.sd_advance},
                   {"mean_step_length", c.mean_step_length},
                   {"median_time_per_step_ms", c.median_time_per_step_ms},
                   {"mean_time_per_step_ms", c.mean_time_per_step_ms}});
  return {{"format", "hexplan.bench/1"}, {"config", config}, {"cells", arr}};
}

std::string summary_md(const std::vector<BenchCell>& cells, const io::json& config) {
  std::ostringstream out;
  out << "# hexplan bench: the paper's random-terrain experiment\n\n";
  out << "Configuration: `" << config.dump() << "`\n";
  int density = -1;
  char buf[512];
  for (const BenchCell& c : cells) {
    if (c.density != density) {
      density = c.density;
      out << "\n## " << density << " footholds\n\n"
          << "| method | runs | pass rate | advance mean (m) | advance sd (m) | mean step (m) | median time/step (ms) | failed |\n"
          << "|---|---:|---:|---:|---:|---:|---:|---:|\n";
    }
    std::snprintf(buf, sizeof buf, "| %s | %d | %.0f%% | %.2f | %.2f | %.3f | %.4g | %d |\n", title_of(c.method).c_str(),
                  c.runs, 100.0 * c.pass_rate, c.mean_advance, c.sd_advance, c.mean_step_length,
                  c.median_time_per_step_ms, c.failed);
    out << buf;
  }
  return out.str();
}

std::vector<std::string> write_figures(const std::filesystem::path& dir, const std::vector<BenchRow>& rows,
                                       const std::vector<BenchCell>& cells, const std::vector<int>& densities,
                                       const std::vector<std::string>& methods) {
  using render::BarChart;
  using render::ChartSeries;
  using render::LineChart;
  std::vector<std::string> written;
  auto save = [&](const std::string& name, const std::string& png) {
    io::write_file_atomic(dir / name, png);
    written.push_back(name);
  };
  auto color_of = [&](const std::string& m) {
    const auto it = std::find(methods.begin(), methods.end(), m);
    return static_cast<int>(it - methods.begin());
  };
  // Fig. 10: advance per map, one chart per density.
  for (int d : densities) {
    LineChart c{"Advance per map, " + std::to_string(d) + " footholds (Fig. 10)", "map", "advance (m)", {}, false, true};
    for (const std::string& m : methods) {
      ChartSeries s;
      s.name = title_of(m);
      s.color = color_of(m);
      for (const BenchRow& r : rows)
        if (r.density == d && r.method == m) {
          s.x.push_back(r.map_index);
          s.y.push_back(r.advance);
        }
      if (!s.x.empty()) c.series.push_back(s);
    }
    save("fig10_advance_per_map_" + std::to_string(d) + ".png", render::loaded::line_chart_png(c, 1100, 600));
  }
  auto cell = [&](int d, const std::string& m) -> const BenchCell* {
    for (const BenchCell& c : cells)
      if (c.density == d && c.method == m) return &c;
    return nullptr;
  };
  // Fig. 11a: advance error bands vs density; Fig. 12a: time per step bands.
  LineChart bands{"Advance vs foothold density, mean +- sd (Fig. 11a)", "footholds", "advance (m)", {}, true, true};
  LineChart times{"Time per step vs foothold density, median and range (Fig. 12a)", "footholds", "time per step (ms)", {}, true, true};
  BarChart mean_adv{"Mean advance (Fig. 11b)", "advance (m)", {}, {}, "footholds"};
  BarChart mean_step{"Mean step length (Fig. 11c)", "step length (m)", {}, {}, "footholds"};
  for (int d : densities) {
    mean_adv.groups.push_back(std::to_string(d));
    mean_step.groups.push_back(std::to_string(d));
  }
  for (const std::string& m : methods) {
    ChartSeries band, time, adv, step;
    band.name = time.name = adv.name = step.name = title_of(m);
    band.color = time.color = adv.color = step.color = color_of(m);
    for (int d : densities) {
      const BenchCell* c = cell(d, m);
      const double nan = std::nan("");
      adv.y.push_back(c ? c->mean_advance : nan);
      adv.lo.push_back(c ? c->mean_advance - c->sd_advance : nan);
      adv.hi.push_back(c ? c->mean_advance + c->sd_advance : nan);
      step.y.push_back(c ? c->mean_step_length : nan);
      if (!c) continue;
      band.x.push_back(d);
      band.y.push_back(c->mean_advance);
      band.lo.push_back(c->mean_advance - c->sd_advance);
      band.hi.push_back(c->mean_advance + c->sd_advance);
      std::vector<double> t;
      for (const BenchRow& r : rows)
        if (r.density == d && r.method == m && r.steps > 0 && r.status != "crashed" && r.status != "timeout")
          t.push_back(r.time_per_step_ms);
      if (t.empty()) continue;
      std::sort(t.begin(), t.end());
      time.x.push_back(d);
      time.y.push_back(c->median_time_per_step_ms);
      time.lo.push_back(t.front());
      time.hi.push_back(t.back());
    }
    bands.series.push_back(band);
    times.series.push_back(time);
    mean_adv.series.push_back(adv);
    mean_step.series.push_back(step);
  }
  save("fig11a_advance_bands.png", render::loaded::line_chart_png(bands, 1100, 600));
  save("fig11b_mean_advance.png", render::loaded::bar_chart_png(mean_adv, 1100, 600));
  save("fig11c_mean_step_length.png", render::loaded::bar_chart_png(mean_step, 1100, 600));
  save("fig12a_time_per_step.png", render::loaded::line_chart_png(times, 1100, 600));
  return written;
}

io::json row_to_json(const BenchRow& r) {
  return {{"density", r.density}, {"map", r.map_index}, {"map_seed", r.map_seed}, {"method", r.method},
          {"status", r.status}, {"reason", r.reason}, {"reached_goal", r.reached_goal}, {"advance", r.advance},
          {"steps", r.steps}, {"avg_step_length", r.avg_step_length}, {"mean_margin", r.mean_margin},
          {"planning_time_s", r.planning_time_s}, {"time_per_step_ms", r.time_per_step_ms}, {"nodes", r.nodes},
          {"rollouts", r.rollouts}};
}

BenchRow row_from_json(const io::json& j) {
  BenchRow r;
  r.density = j.at("density").get<int>();
  r.map_index = j.at("map").get<int>();
  r.map_seed = j.at("map_seed").get<std::uint64_t>();
  r.method = j.at("method").get<std::string>();
  r.status = j.at("status").get<std::string>();
  r.reason = j.at("reason").get<std::string>();
  r.reached_goal = j.at("reached_goal").get<bool>();
  r.advance = j.at("advance").get<double>();
  r.steps = j.at("steps").get<int>();
  r.avg_step_length = j.at("avg_step_length").get<double>();
  r.mean_margin = j.at("mean_margin").get<double>();
  r.planning_time_s = j.at("planning_time_s").get<double>();
  r.time_per_step_ms = j.at("time_per_step_ms").get<double>();
  r.nodes = j.at("nodes").get<std::uint64_t>();
  r.rollouts = j.at("rollouts").get<std::uint64_t>();
  return r;
}

}  // namespace hexplan::cli
