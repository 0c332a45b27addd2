// The benchmark's bookkeeping: aggregation, CSV columns, and crashed / timed-out runs on a
// tiny configuration of the real command.
#include "cli/bench_report.h"
#include "io/files.h"

#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <fcntl.h>
#include <fstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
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

namespace {
// The children of process `parent` (from /proc/*/stat: its fourth field is the ppid).
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "stat");
    std::string stat;
    if (!std::getline(in, stat)) continue;
    const auto close = stat.rfind(')');  // the command name may hold spaces
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 1));
    char state = 0;
    long ppid = 0;
    if (rest >> state >> ppid && ppid == parent) out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}
}  // namespace

TEST(BenchCommand, RecordsCrashedAndTimedOutRunsAndGoesOn) {
  // A folder of this process's own (mkdtemp): removing it can never touch another run's.
  std::string templ = (std::filesystem::temp_directory_path() / "hexplan-bench-test-XXXXXX").string();
  ASSERT_NE(::mkdtemp(templ.data()), nullptr);
  const std::filesystem::path dir = templ;
  const std::string bin = HEXPLAN_BINARY;
  // A crashing run, made from outside (no hook in the shipped binary): the bench runs two
  // standard-MCTS runs one at a time (slow by design, and bounded by a 3 s run limit); the
  // test sends SIGSEGV to the first run's child process as soon as it exists. That run is
  // recorded as crashed by signal 11, the other one runs to its own end.
  const std::string out = dir.string();
  std::vector<std::string> args = {bin, "bench", "--densities", "300", "--maps", "2", "--methods", "mcts", "--jobs", "1",
                                   "--run-time-limit", "3", "--no-figures", "--out", out};
  const pid_t bench = ::fork();
  ASSERT_GE(bench, 0);
  if (bench == 0) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, 2);
    ::execv(bin.c_str(), argv.data());
    _exit(127);
  }
  using Clock = std::chrono::steady_clock;
  bool killed = false;
  for (const auto until = Clock::now() + std::chrono::seconds(30); !killed && Clock::now() < until;) {
    for (pid_t child : children_of(bench)) killed = killed || ::kill(child, SIGSEGV) == 0;
    if (!killed) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  int status = 0;
  pid_t waited = 0;
  for (const auto until = Clock::now() + std::chrono::seconds(60); waited == 0 && Clock::now() < until;) {
    waited = ::waitpid(bench, &status, WNOHANG);
    if (waited == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (waited == 0) {
    ::kill(bench, SIGKILL);
    ::waitpid(bench, &status, 0);
    FAIL() << "the bench did not end within 60 s";
  }
  ASSERT_TRUE(killed) << "no child process of the bench was seen within 30 s";
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const auto csv = lines(io::read_file(dir / "runs.csv"));
  ASSERT_EQ(csv.size(), 3u);  // header + 2 runs
  int crashed = 0, other = 0, timeouts = 0;
  for (std::size_t k = 1; k < csv.size(); ++k) {
    if (csv[k].find(",mcts,timeout,") != std::string::npos) ++timeouts;
    if (csv[k].find(",mcts,crashed,false,") != std::string::npos &&
        csv[k].find("killed by signal 11 (Segmentation fault)") != std::string::npos)
      ++crashed;
    else if (csv[k].find(",mcts,") != std::string::npos && csv[k].find(",crashed,") == std::string::npos)
      ++other;
  }
  EXPECT_EQ(crashed, 1);
  EXPECT_EQ(other, 1);
  const auto summary = io::parse_json(io::read_file(dir / "summary.json"));
  ASSERT_EQ(summary["cells"].size(), 1u);
  EXPECT_EQ(summary["cells"][0]["method"], "mcts");
  EXPECT_EQ(summary["cells"][0]["failed"], 1 + timeouts);  // a crashed or timed-out run is failed
  EXPECT_EQ(summary["config"]["runs"], 2);
  const std::string md = io::read_file(dir / "summary.md");
  EXPECT_NE(md.find("## 300 footholds"), std::string::npos);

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
