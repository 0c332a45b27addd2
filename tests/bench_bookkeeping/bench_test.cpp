// The benchmark's bookkeeping: aggregation, CSV columns, and crashed / timed-out runs on a
// tiny configuration of the real command.
#include "cli/bench_report.h"
#include "io/files.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

using namespace hexplan;
using namespace hexplan::cli;

namespace {
BenchRow row(int density, const std::string& method, double advance, bool goal, double tps, const std::string& status = "") {
  BenchRow r;
  r.density = density;
  r.method = method;
  r.advance = advance;
  r.reached_goal = goal;
  r.status = status.empty() ? (goal ? "goal" : "stuck") : status;
  r.steps = 10;
  r.avg_step_length = advance / 10;
  r.time_per_step_ms = tps;
  return r;
}
int run(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string l;
  while (std::getline(ss, l)) out.push_back(l);
  return out;
}
}  // namespace

TEST(BenchReport, AggregatesPassRateMeanSdAndMedian) {
  const std::vector<BenchRow> rows = {row(300, "tripod", 8.0, true, 1.0), row(300, "tripod", 2.0, false, 3.0),
                                      row(300, "tripod", 2.0, false, 2.0), row(300, "wave", 0, false, 0, "crashed"),
                                      row(350, "tripod", 4.0, false, 5.0)};
  const auto cells = aggregate(rows, {300, 350}, {"tripod", "wave"});
  ASSERT_EQ(cells.size(), 3u);  // 350 x wave has no rows
  const BenchCell& t = cells[0];
  EXPECT_EQ(t.runs, 3);
  EXPECT_EQ(t.passed, 1);
  EXPECT_NEAR(t.pass_rate, 1.0 / 3, 1e-12);
  EXPECT_NEAR(t.mean_advance, 4.0, 1e-12);
  EXPECT_NEAR(t.sd_advance, std::sqrt(12.0), 1e-12);  // sample sd of 8, 2, 2: sqrt(24 / 2)
  EXPECT_NEAR(t.median_time_per_step_ms, 2.0, 1e-12);
  EXPECT_NEAR(t.mean_step_length, 0.4, 1e-12);
  const BenchCell& w = cells[1];
  EXPECT_EQ(w.method, "wave");
  EXPECT_EQ(w.failed, 1);
  EXPECT_EQ(w.passed, 0);
  EXPECT_EQ(cells[2].density, 350);
}

TEST(BenchReport, CsvHasTheDocumentedColumns) {
  BenchRow r = row(400, "sliding-mcts", 8.5, true, 4.25);
  r.reason = "reached the goal, finally";
  const auto l = lines(runs_csv({r}));
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0], "density,map,map_seed,method,status,reached_goal,advance,steps,avg_step_length,mean_margin,"
                  "planning_time_s,time_per_step_ms,nodes,rollouts,reason");
  EXPECT_EQ(l[1], "400,0,0,sliding-mcts,goal,true,8.500000,10,0.850000,0.000000,0.000000,4.250000,0,0,"
                  "\"reached the goal, finally\"");
  EXPECT_EQ(bench_map_seed(1, 350, 7), 1350007u);
}

TEST(BenchCommand, RecordsCrashedAndTimedOutRunsAndGoesOn) {
  // A folder of this process's own (mkdtemp): removing it can never touch another run's.
  std::string templ = (std::filesystem::temp_directory_path() / "hexplan-bench-test-XXXXXX").string();
  ASSERT_NE(::mkdtemp(templ.data()), nullptr);
  const std::filesystem::path dir = templ;
  const std::string bin = HEXPLAN_BINARY;
  // wave crashes (test hook), tripod runs; 2 maps of 300 footholds.
  ASSERT_EQ(run("HEXPLAN_BENCH_CRASH=wave " + bin + " bench --densities 300 --maps 2 --methods tripod,wave --jobs 2 --no-figures --out " +
                dir.string() + " 2>/dev/null"),
            0);
  const auto csv = lines(io::read_file(dir / "runs.csv"));
  ASSERT_EQ(csv.size(), 5u);
  int crashed = 0, tripod = 0;
  for (std::size_t k = 1; k < csv.size(); ++k) {
    if (csv[k].find(",wave,crashed,false,") != std::string::npos &&
        csv[k].find("killed by signal 6 (Aborted)") != std::string::npos)
      ++crashed;
    if (csv[k].find(",tripod,") != std::string::npos) ++tripod;
  }
  EXPECT_EQ(crashed, 2);
  EXPECT_EQ(tripod, 2);
  const auto summary = io::parse_json(io::read_file(dir / "summary.json"));
  ASSERT_EQ(summary["cells"].size(), 2u);
  EXPECT_EQ(summary["cells"][1]["method"], "wave");
  EXPECT_EQ(summary["cells"][1]["failed"], 2);
  EXPECT_EQ(summary["config"]["runs"], 4);
  const std::string md = io::read_file(dir / "summary.md");
  EXPECT_NE(md.find("## 300 footholds"), std::string::npos);
  EXPECT_NE(md.find("| Wave gait | 2 | 0% | 0.00 | 0.00 | 0.000 | 0 | 2 |"), std::string::npos) << md;

  // A per-run time limit far below what Sliding-MCTS needs: recorded as timeout.
  ASSERT_EQ(run(bin + " bench --densities 350 --maps 1 --methods sliding-mcts --run-time-limit 0.001 --no-figures --out " +
                dir.string() + " 2>/dev/null"),
            0);
  const auto csv2 = lines(io::read_file(dir / "runs.csv"));
  ASSERT_EQ(csv2.size(), 2u);
  EXPECT_NE(csv2[1].find(",sliding-mcts,timeout,false,"), std::string::npos) << csv2[1];
  EXPECT_NE(csv2[1].find("reached the time limit"), std::string::npos) << csv2[1];
  std::filesystem::remove_all(dir);
}

TEST(BenchCommand, RejectsBadOptions) {
  const std::string bin = HEXPLAN_BINARY;
  // Its --out is a folder of its own: if the option check came back broken, the bench would
  // write there, not into a shared /tmp path.
  std::string templ = (std::filesystem::temp_directory_path() / "hexplan-bench-reject-XXXXXX").string();
  ASSERT_NE(::mkdtemp(templ.data()), nullptr);
  const std::filesystem::path dir = templ;
  EXPECT_EQ(run(bin + " bench --methods tripod,nope --out " + (dir / "out").string() + " 2>/dev/null"), 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  std::filesystem::remove_all(dir);
  EXPECT_EQ(run(bin + " bench --densities 300,x 2>/dev/null"), 2);
  EXPECT_EQ(run(bin + " bench --maps 0 2>/dev/null"), 2);
}
