#pragma once
// The bookkeeping of `hexplan bench`: one row per (map, method) run, the aggregation per
// density and method, and the files it writes (runs.csv, summary.json, summary.md, the
// paper's Figs. 10-12 as PNG).
#include "io/json_codec.h"

#include <filesystem>
#include <string>
#include <vector>

namespace hexplan::cli {

struct BenchRow {
  int density = 0;           // footholds in the random field
  int map_index = 0;         // 0-based, per density
  std::uint64_t map_seed = 0;
  std::string method;
  std::string status;        // goal, stuck, budget, cancelled, crashed, timeout
  std::string reason;
  bool reached_goal = false;
  double advance = 0;          // m
  int steps = 0;
  double avg_step_length = 0;  // m
  double mean_margin = 0;      // m
  double planning_time_s = 0;
  double time_per_step_ms = 0;
  std::uint64_t nodes = 0, rollouts = 0;
};

// Map i of density d is reproducible on its own: its seed is seed * 1,000,000 + d * 1,000 + i
// (i < 1000, d < 1000), and the same number seeds the run's planner.
std::uint64_t bench_map_seed(std::uint64_t seed, int density, int map_index);

struct BenchCell {  // one density x method
  int density = 0;
  std::string method;
  int runs = 0, passed = 0, failed = 0;  // failed: crashed or timed out
  double pass_rate = 0;                  // passed / runs
  double mean_advance = 0, sd_advance = 0;     // m (sample standard deviation)
  double mean_step_length = 0;                 // m, mean of the runs' avg_step_length
  double median_time_per_step_ms = 0;
  double mean_time_per_step_ms = 0;
};

// Cells in the order densities x methods as given (cells without rows are left out).
std::vector<BenchCell> aggregate(const std::vector<BenchRow>& rows, const std::vector<int>& densities,
                                 const std::vector<std::string>& methods);

std::string runs_csv(const std::vector<BenchRow>& rows);  // header + one line per row
io::json summary_json(const std::vector<BenchCell>& cells, const io::json& config);
std::string summary_md(const std::vector<BenchCell>& cells, const io::json& config);
// Writes the figures into dir; returns the file names written (none without the renderer).
std::vector<std::string> write_figures(const std::filesystem::path& dir, const std::vector<BenchRow>& rows,
                                       const std::vector<BenchCell>& cells, const std::vector<int>& densities,
                                       const std::vector<std::string>& methods);

io::json row_to_json(const BenchRow& row);
BenchRow row_from_json(const io::json& j);

}  // namespace hexplan::cli
