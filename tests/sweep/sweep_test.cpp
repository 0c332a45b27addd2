// hexplan sweep and merge (docs/sweep.md): the spec's cross product and ids, the refusals
// naming the field, and the real command as a study uses it: whole, in shards merged back,
// killed and resumed, inside a Slurm array, under mpirun with 3 ranks (one of them killed),
// and its OMPL logs read by Debian's own ompl_benchmark_statistics.
#include "cli/sweep_spec.h"
#include "io/files.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

using namespace hexplan;
using namespace hexplan::cli;
namespace fs = std::filesystem;

namespace {

const std::string kBin = HEXPLAN_BINARY;

struct Result {
  int code = -1;
  std::string out;  // stdout and stderr together
};

Result sh(const std::string& cmd) {
  Result r;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, n);
  const int st = ::pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// A folder of this test's own (mkdtemp), removed at the end.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string t = (fs::temp_directory_path() / "hexplan-sweep-test-XXXXXX").string();
    if (::mkdtemp(t.data())) path = t;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// The spec of the command tests: 2 maps x 2 fault cases x 2 methods x 2 planner seeds = 16
// runs; the Sliding-MCTS runs (n_samp 60) take a tenth of a second or so each.
const char* kSmallSpec = R"({"name": "test-small", "maps": ["flat", {"family": "jittered", "seeds": "7"}],
  "methods": ["tripod", "sliding-mcts"], "seeds": "1-2", "faults": ["none", "L3"], "params": {"n_samp": 60}})";
constexpr int kSmallRuns = 2 * 2 * 2 * 2;

fs::path write_spec(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}

std::string sweep(const fs::path& spec, const fs::path& out, const std::string& extra = "") {
  return kBin + " sweep " + spec.string() + " --out " + out.string() + " " + extra;
}

std::size_t record_lines(const fs::path& dir) { return lines_of(io::read_file(dir / "records.jsonl")).size(); }

// Starts `command` in the background as `sh -c "exec COMMAND"` (so the pid is the command's
// own), its output dropped.
pid_t start_in_background(const std::string& command) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec " + command + " >/dev/null 2>&1").c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Waits until DIR/records.jsonl holds at least `n` records (polling every 5 ms, at most 60 s).
bool wait_for_records(const fs::path& dir, std::size_t n) {
  for (const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60); std::chrono::steady_clock::now() < until;) {
    if (fs::exists(dir / "records.jsonl") && record_lines(dir) >= n) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// The one-machine result of kSmallSpec, made once for the tests that compare with it.
const fs::path& reference_folder() {
  static TempDir dir;
  static bool made = false;
  if (!made) {
    const fs::path spec = write_spec(dir.path, "small.json", kSmallSpec);
    const Result r = sh(sweep(spec, dir.path / "whole", "--jobs 2 --format csv,ompl"));
    EXPECT_EQ(r.code, 0) << r.out;
    made = true;
  }
  static const fs::path whole = dir.path / "whole";
  return whole;
}

SweepSpec parse(const std::string& text) { return parse_sweep_spec(io::parse_json(text), fs::path(HEXPLAN_SOURCE_ROOT)); }

}  // namespace

TEST(SweepSpec, CrossProductCountsEveryAxisAndDecodesIndicesSeedsFastest) {
  // maps: flat + 2 jittered seeds = 3; presets 2; n_samp 2 values; faults: none + 6 singles
  // = 7; methods 2; seeds 3: 3 * 2 * 2 * 7 * 2 * 3 = 504 runs.
  const SweepSpec s = parse(R"({"name": "x", "maps": ["flat", {"family": "jittered", "seeds": "1-2"}],
    "presets": ["paper", "extended"], "params": {"n_samp": [100, 200]}, "faults": ["none", "singles"],
    "methods": ["tripod", "sliding-mcts"], "seeds": "1-3"})");
  ASSERT_EQ(s.run_count(), 504u);
  const SweepRun r0 = s.run(0);
  EXPECT_EQ(r0.map->key, "flat");
  EXPECT_EQ(r0.preset, "paper");
  EXPECT_EQ(r0.params_text(), "n_samp=100");
  EXPECT_EQ(r0.fault.name(), "none");
  EXPECT_EQ(r0.method, "tripod");
  EXPECT_EQ(r0.seed, 1u);
  EXPECT_EQ(s.run(1).seed, 2u);             // seeds fastest
  EXPECT_EQ(s.run(3).method, "sliding-mcts");  // then methods (3 seeds)
  EXPECT_EQ(s.run(6).fault.name(), "L1");      // then faults (2 methods x 3 seeds = 6)
  EXPECT_EQ(s.run(42).params_text(), "n_samp=200");  // then params (7 x 6 = 42)
  EXPECT_EQ(s.run(84).preset, "extended");           // then presets (2 x 42 = 84)
  EXPECT_EQ(s.run(168).map->key, "family-jittered-seed1");  // maps slowest (2 x 84 = 168)
  const SweepRun last = s.run(503);
  EXPECT_EQ(last.map->key, "family-jittered-seed2");
  EXPECT_EQ(last.fault.name(), "L6");
  EXPECT_EQ(last.seed, 3u);
  EXPECT_THROW(s.run(504), std::out_of_range);
  std::set<std::string> ids;
  for (std::uint64_t i = 0; i < s.run_count(); ++i) ids.insert(s.run(i).id());
  EXPECT_EQ(ids.size(), 504u);
}

TEST(SweepSpec, ARunsIdDependsOnWhatItIsNotOnTheSpecsOrder) {
  const SweepSpec a = parse(R"({"name": "a", "maps": ["flat", "hole"], "methods": ["tripod", "sliding-mcts"], "seeds": [1, 2]})");
  const SweepSpec b = parse(R"({"name": "a", "maps": ["hole", "flat"], "methods": ["sliding-mcts", "tripod"], "seeds": [2, 1]})");
  ASSERT_EQ(a.run_count(), 8u);
  std::map<std::string, std::string> key_of;  // id -> key
  for (std::uint64_t i = 0; i < a.run_count(); ++i) key_of[a.run(i).id()] = a.run(i).key();
  for (std::uint64_t i = 0; i < b.run_count(); ++i) {
    ASSERT_TRUE(key_of.count(b.run(i).id())) << b.run(i).key();
    EXPECT_EQ(key_of[b.run(i).id()], b.run(i).key());
  }
  // Seeds are sorted as read, so b's run 0 is hole, sliding-mcts, seed 1.
  EXPECT_EQ(b.run(0).key(), "map=hole|preset=extended|params=|faults=none|method=sliding-mcts|seed=1");
  EXPECT_NE(a.hash, b.hash);  // another spec all the same: a folder of one is not resumed by the other
}

TEST(SweepSpec, ExpandsFaultSetsAtEachStepAndRandomFieldsWithBenchSeeds) {
  const SweepSpec s = parse(R"({"name": "f", "maps": [{"random": 300, "maps": 2, "seed": 3}], "methods": ["tripod"],
    "seeds": "map", "faults": ["opposite", "L2@4", "L1+L4"], "fault_steps": "0,5"})");
  // opposite: 3 pairs x 2 steps = 6, L2@4 once, L1+L4 at steps 0 and 5 of which step 0 and 5
  // are already there (L1+L4 is an opposite pair): 7 cases.
  ASSERT_EQ(s.faults.size(), 7u);
  EXPECT_EQ(s.faults[0].name(), "L1+L4");
  EXPECT_EQ(s.faults[1].name(), "L1+L4@5");
  EXPECT_EQ(s.faults[6].name(), "L2@4");
  // Map i of density d from seed S has seed S * 1e6 + d * 1e3 + i (bench's rule), and
  // "seeds": "map" plans with it.
  EXPECT_EQ(s.maps[1].seed, 3000000u + 300000u + 1u);
  EXPECT_EQ(s.run(7).seed, 3300001u);
  EXPECT_EQ(s.run_count(), 2u * 7u);
}

TEST(SweepSpec, RefusesBadSpecsNamingTheField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"maps": ["flat"], "methods": ["tripod"]})", "name: is required"},
      {R"({"name": "x", "maps": ["flat"], "methods": ["tripod"], "mpas": 1})", "mpas: is not a field of a sweep spec"},
      {R"({"name": "x", "maps": ["nowhere"], "methods": ["tripod"]})", "maps[0]: \"nowhere\" is neither a built-in map"},
      {R"({"name": "x", "maps": ["flat", {"family": "lava", "seeds": "1"}], "methods": ["tripod"]})",
       "maps[1].family: unknown terrain family \"lava\""},
      {R"({"name": "x", "maps": [{"family": "flat", "seeds": "5-1"}], "methods": ["tripod"]})",
       "maps[0].seeds: range \"5-1\" ends before it starts"},
      {R"({"name": "x", "maps": ["flat", "flat"], "methods": ["tripod"]})", "maps[1]: gives map \"flat\" a second time"},
      {R"({"name": "x", "maps": ["flat"], "methods": ["tripod", "walk"]})", "methods[1]: unknown method \"walk\""},
      {R"({"name": "x", "maps": ["flat"], "methods": ["tripod"], "faults": ["L7"]})", "faults[0]: \"L7\" is not a fault set"},
      {R"({"name": "x", "maps": ["flat"], "methods": ["tripod"], "params": {"n_samp": [100, -1]}})", "params.n_samp: "},
      {R"({"name": "x", "maps": ["flat"], "methods": ["tripod"], "params": {"warp": [1]}})", "params.warp: "},
      {R"({"name": "x", "maps": ["flat"], "methods": ["tripod"], "presets": ["fast"]})", "presets[0]: "},
      {R"({"name": "x", "maps": ["flat"], "methods": ["tripod"], "seeds": "1-200000"})", "seeds: lists more than 100000"},
      {R"({"name": "x", "maps": ["flat"], "methods": ["tripod"], "run_time_limit_s": 0})", "run_time_limit_s: must be"},
      {R"({"name": "x", "maps": [{"family": "flat", "seeds": "1-100000"}], "methods": ["tripod", "wave", "free-gait"],
          "faults": ["none", "pairs"], "seeds": "1-100000"})", "makes more than 100000000 runs"},
  };
  for (const auto& [text, message] : cases) {
    try {
      parse(text);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const io::InputError& e) {
      EXPECT_NE(e.message().find(message), std::string::npos) << e.message() << "\n  expected: " << message;
    }
  }
}

TEST(SweepCommand, ShardsMergedGiveTheOneMachineOutcomesByteForByte) {
  const fs::path& whole = reference_folder();
  TempDir dir;
  const fs::path spec = write_spec(dir.path, "small.json", kSmallSpec);
  for (int k = 1; k <= 3; ++k) {
    const Result r = sh(sweep(spec, dir.path / ("s" + std::to_string(k)), "--jobs 1 --shard " + std::to_string(k) + "/3"));
    ASSERT_EQ(r.code, 0) << r.out;
  }
  // Shard k runs the indices that are k-1 modulo 3: of 0..15, 6, 5 and 5 runs.
  EXPECT_EQ(record_lines(dir.path / "s1"), 6u);
  EXPECT_EQ(record_lines(dir.path / "s2"), 5u);
  EXPECT_EQ(record_lines(dir.path / "s3"), 5u);
  const Result m = sh(kBin + " merge " + (dir.path / "s3").string() + " " + (dir.path / "s1").string() + " " +
                      (dir.path / "s2").string() + " --out " + (dir.path / "m").string());
  ASSERT_EQ(m.code, 0) << m.out;
  EXPECT_EQ(io::read_file(dir.path / "m" / "outcomes.csv"), io::read_file(whole / "outcomes.csv"));
  EXPECT_EQ(lines_of(io::read_file(dir.path / "m" / "outcomes.csv")).size(), 1u + kSmallRuns);
  const io::json meta = io::parse_json(io::read_file(dir.path / "m" / "sweep.json"));
  EXPECT_EQ(meta["state"], "complete");
  EXPECT_EQ(meta["merged_from"].size(), 3u);

  // Two of three shards: the 5 runs of shard 2 (indices 1, 4, 7, 10, 13) are named missing.
  const Result part = sh(kBin + " merge " + (dir.path / "s1").string() + " " + (dir.path / "s3").string() + " --out " +
                         (dir.path / "m2").string());
  EXPECT_EQ(part.code, 1) << part.out;
  EXPECT_EQ(count_of(part.out, "is in none of the folders"), 5u) << part.out;
  EXPECT_NE(part.out.find("merge: run 4 ("), std::string::npos) << part.out;
  // A shard given twice: its 6 runs are named duplicated, the runs of the other shards missing.
  const Result dup = sh(kBin + " merge " + (dir.path / "s1").string() + " " + (dir.path / "s1").string() + " --out " +
                        (dir.path / "m3").string());
  EXPECT_EQ(dup.code, 1);
  EXPECT_EQ(count_of(dup.out, "the first is kept"), 6u) << dup.out;
  EXPECT_EQ(count_of(dup.out, "is in none of the folders"), 10u) << dup.out;
}

TEST(SweepCommand, MergeRefusesAShardOfAnotherSpec) {
  TempDir dir;
  const fs::path a = write_spec(dir.path, "a.json", R"({"name": "a", "maps": ["flat"], "methods": ["tripod"]})");
  const fs::path b = write_spec(dir.path, "b.json", R"({"name": "b", "maps": ["flat"], "methods": ["wave"]})");
  ASSERT_EQ(sh(sweep(a, dir.path / "a")).code, 0);
  ASSERT_EQ(sh(sweep(b, dir.path / "b")).code, 0);
  const Result r = sh(kBin + " merge " + (dir.path / "a").string() + " " + (dir.path / "b").string() + " --out " +
                      (dir.path / "m").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("is a sweep of another spec (\"b\""), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir.path / "m" / "outcomes.csv"));
  // A sweep into a folder of another spec is refused too, and leaves its records alone.
  const Result into = sh(sweep(b, dir.path / "a"));
  EXPECT_EQ(into.code, 2);
  EXPECT_NE(into.out.find("holds a sweep of another spec (\"a\""), std::string::npos) << into.out;
  EXPECT_EQ(record_lines(dir.path / "a"), 1u);
}

TEST(SweepCommand, AKilledSweepResumesToTheSameOutcomes) {
  const fs::path& whole = reference_folder();
  TempDir dir;
  const fs::path spec = write_spec(dir.path, "small.json", kSmallSpec);
  const fs::path out = dir.path / "out";
  const pid_t pid = start_in_background(sweep(spec, out, "--jobs 1"));
  ASSERT_GE(pid, 0);
  // kill -9 once two runs are recorded (the runs take a tenth of a second or more each).
  const bool killed = wait_for_records(out, 2);
  ::kill(pid, SIGKILL);
  sh("pkill -9 -f '" + out.string() + "'");  // the run in flight, orphaned
  ::waitpid(pid, nullptr, 0);
  ASSERT_TRUE(killed) << "the sweep recorded fewer than 2 runs within 60 s";
  const std::size_t before = record_lines(out);
  ASSERT_LT(before, static_cast<std::size_t>(kSmallRuns)) << "the sweep ended before it was killed";

  const Result again = sh(sweep(spec, out));
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.out.find("add --resume to finish it"), std::string::npos) << again.out;
  const Result resumed = sh(sweep(spec, out, "--resume --jobs 2"));
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  EXPECT_NE(resumed.out.find("(" + std::to_string(before) + " already recorded)"), std::string::npos) << resumed.out;
  EXPECT_EQ(record_lines(out), static_cast<std::size_t>(kSmallRuns));  // each run once
  EXPECT_EQ(io::read_file(out / "outcomes.csv"), io::read_file(whole / "outcomes.csv"));
  const io::json meta = io::parse_json(io::read_file(out / "sweep.json"));
  EXPECT_EQ(meta["sessions"].size(), 2u);
  EXPECT_EQ(meta["sessions"][1]["runs_recorded_before"], before);
}

TEST(SweepCommand, CtrlCKeepsWhatFinishedAndResumeRunsTheRest) {
  const fs::path& whole = reference_folder();
  TempDir dir;
  const fs::path spec = write_spec(dir.path, "small.json", kSmallSpec);
  const fs::path out = dir.path / "out";
  const pid_t pid = start_in_background(sweep(spec, out, "--jobs 1"));
  ASSERT_GE(pid, 0);
  const bool sent = wait_for_records(out, 2) && ::kill(pid, SIGINT) == 0;
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(sent);
  // Exit 130; the outputs hold exactly the recorded runs (the run in flight is dropped).
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::size_t kept = record_lines(out);
  ASSERT_LT(kept, static_cast<std::size_t>(kSmallRuns));
  EXPECT_EQ(lines_of(io::read_file(out / "outcomes.csv")).size(), 1 + kept);
  EXPECT_EQ(io::parse_json(io::read_file(out / "sweep.json"))["state"], "interrupted");
  const Result resumed = sh(sweep(spec, out, "--resume --jobs 2"));
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  EXPECT_EQ(io::read_file(out / "outcomes.csv"), io::read_file(whole / "outcomes.csv"));
}

TEST(SweepCommand, ATornLastRecordIsDroppedAndRunAgain) {
  const fs::path& whole = reference_folder();
  TempDir dir;
  const fs::path spec = write_spec(dir.path, "small.json", kSmallSpec);
  const fs::path out = dir.path / "out";
  fs::copy(whole, out, fs::copy_options::recursive);
  // A machine that stopped mid-write: the last line cut in half.
  std::vector<std::string> lines = lines_of(io::read_file(out / "records.jsonl"));
  const std::string last = lines.back();
  lines.pop_back();
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  text += last.substr(0, last.size() / 2);
  { std::ofstream(out / "records.jsonl", std::ios::binary) << text; }
  const Result r = sh(sweep(spec, out, "--resume"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("is incomplete (a record torn by a crash)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(15 already recorded)"), std::string::npos) << r.out;
  EXPECT_EQ(record_lines(out), static_cast<std::size_t>(kSmallRuns));
  EXPECT_EQ(io::read_file(out / "outcomes.csv"), io::read_file(whole / "outcomes.csv"));
  // A bad line that is not the last one is corruption, not a crash: refused, naming it.
  { std::ofstream(out / "records.jsonl", std::ios::binary | std::ios::app) << "{\"index\": 3}\n"; }
  const Result bad = sh(sweep(spec, out, "--resume"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("records.jsonl line 17: record: has no field \"id\""), std::string::npos) << bad.out;
}

TEST(SweepCommand, ASlurmArrayTaskRunsItsShard) {
  TempDir dir;
  const fs::path spec = write_spec(dir.path, "small.json", kSmallSpec);
  // Task 4 of the array 3-5 is the second of three: shard 2/3, indices 1, 4, 7, 10, 13.
  const Result r = sh("SLURM_ARRAY_TASK_ID=4 SLURM_ARRAY_TASK_MIN=3 SLURM_ARRAY_TASK_MAX=5 SLURM_ARRAY_TASK_COUNT=3 " +
                      sweep(spec, dir.path / "t", "--jobs 2"));
  ASSERT_EQ(r.code, 0) << r.out;
  const io::json meta = io::parse_json(io::read_file(dir.path / "t" / "sweep.json"));
  EXPECT_EQ(meta["shard"], "2/3");
  std::set<int> indices;
  for (const std::string& l : lines_of(io::read_file(dir.path / "t" / "records.jsonl")))
    indices.insert(io::parse_json(l)["index"].get<int>());
  EXPECT_EQ(indices, (std::set<int>{1, 4, 7, 10, 13}));
  // An array with a step (1-9:4, three tasks) cannot be cut into shards by its task ids.
  const Result step = sh("SLURM_ARRAY_TASK_ID=5 SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_MAX=9 SLURM_ARRAY_TASK_COUNT=3 " +
                         sweep(spec, dir.path / "u"));
  EXPECT_EQ(step.code, 2);
  EXPECT_NE(step.out.find("shards need a contiguous array"), std::string::npos) << step.out;
}

TEST(SweepCommand, TheSlurmArrayScriptsTasksMergeToTheOneMachineOutcomes) {
  // scripts/slurm/sweep.sbatch as Slurm runs it: once per task of --array=0-2, with the
  // array's variables set; each task its own folder; then the merge scripts/slurm/submit queues.
  const fs::path& whole = reference_folder();
  TempDir dir;
  const fs::path spec = write_spec(dir.path, "small.json", kSmallSpec);
  const std::string script = std::string(HEXPLAN_SOURCE_ROOT) + "/scripts/slurm/sweep.sbatch";
  for (int task = 0; task < 3; ++task) {
    const Result r = sh("HEXPLAN=" + kBin + " SLURM_CPUS_PER_TASK=1 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=2 "
                        "SLURM_ARRAY_TASK_COUNT=3 SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " " + script + " " +
                        spec.string() + " " + (dir.path / "root").string());
    ASSERT_EQ(r.code, 0) << r.out;
  }
  // Task 0 again, as a requeued task: --resume finds its shard complete and runs nothing.
  const Result again = sh("HEXPLAN=" + kBin + " SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=2 SLURM_ARRAY_TASK_COUNT=3 "
                          "SLURM_ARRAY_TASK_ID=0 " + script + " " + spec.string() + " " + (dir.path / "root").string());
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("0/0 runs (6 already recorded)"), std::string::npos) << again.out;
  const Result m = sh(kBin + " merge " + (dir.path / "root").string() + "/shard-* --out " + (dir.path / "merged").string());
  ASSERT_EQ(m.code, 0) << m.out;
  EXPECT_EQ(io::read_file(dir.path / "merged" / "outcomes.csv"), io::read_file(whole / "outcomes.csv"));
  // Outside an array the script says what it is for.
  const Result bare = sh(script + " " + spec.string() + " " + (dir.path / "root").string());
  EXPECT_NE(bare.code, 0);
  EXPECT_NE(bare.out.find("one task of a job array"), std::string::npos) << bare.out;
}

TEST(SweepCommand, OmplLogsLoadIntoOmplsOwnDatabase) {
  const fs::path& whole = reference_folder();
  TempDir dir;
  const fs::path db = dir.path / "sweep.db";
  std::string logs;
  for (const auto& e : fs::directory_iterator(whole / "ompl")) logs += " " + e.path().string();
  const Result r = sh("ompl_benchmark_statistics" + logs + " -d " + db.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto query = [&](const std::string& sql) {
    const Result q = sh("sqlite3 " + db.string() + " \"" + sql + "\"");
    EXPECT_EQ(q.code, 0) << q.out;
    return q.out;
  };
  // One experiment per map and fault set (2 x 2), one planner per method (one preset, one
  // parameter value: the names carry no suffix), a row per run.
  EXPECT_EQ(query("SELECT COUNT(*) FROM experiments"), "4\n");
  EXPECT_EQ(query("SELECT name FROM plannerConfigs ORDER BY name"), "sliding-mcts\ntripod\n");
  EXPECT_EQ(query("SELECT COUNT(*) FROM runs"), std::to_string(kSmallRuns) + "\n");
  EXPECT_EQ(query("SELECT COUNT(*) FROM runs WHERE solved = reached_goal"), std::to_string(kSmallRuns) + "\n");
  // Progress: the search methods only, a sample at the start and one at each iteration that
  // committed steps (an iteration may commit several), each in the database. The series rise
  // in time and end at the run's advance.
  std::size_t expected = 0, goals = 0;
  for (const std::string& l : lines_of(io::read_file(whole / "records.jsonl"))) {
    const io::json rec = io::parse_json(l);
    goals += rec["reached_goal"].get<bool>() ? 1 : 0;
    const io::json& p = rec["progress"];
    if (rec["method"] != "sliding-mcts") {
      EXPECT_TRUE(p.empty());
      continue;
    }
    ASSERT_GE(p.size(), 2u);
    EXPECT_EQ(p[0], io::json::array({0.0, 0.0}));
    EXPECT_LE(p.size(), rec["steps"].get<std::size_t>() + 1);
    for (std::size_t k = 1; k < p.size(); ++k) EXPECT_GT(p[k][0].get<double>(), p[k - 1][0].get<double>());
    EXPECT_EQ(p.back()[1].get<double>(), rec["advance"].get<double>());
    expected += p.size();
  }
  EXPECT_EQ(query("SELECT COUNT(*) FROM progress"), std::to_string(expected) + "\n");
  EXPECT_EQ(query("SELECT SUM(solved) FROM runs"), std::to_string(goals) + "\n");
  EXPECT_EQ(query("SELECT COUNT(*) FROM experiments WHERE map = 'flat'"), "2\n");  // an experiment property
}

namespace {
// mpirun as root (docs/sweep.md): Open MPI's documented switches, and --oversubscribe for 3
// ranks on a 2-core machine.
std::string mpirun(int ranks, const std::string& command) {
  return "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 mpirun -np " +
         std::to_string(ranks) + " " + command;
}
}  // namespace

TEST(SweepMpi, ThreeRanksGiveTheOneProcessOutcomes) {
  const fs::path& whole = reference_folder();
  TempDir dir;
  const fs::path spec = write_spec(dir.path, "small.json", kSmallSpec);
  const Result r = sh(mpirun(3, sweep(spec, dir.path / "mpi")));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(io::read_file(dir.path / "mpi" / "outcomes.csv"), io::read_file(whole / "outcomes.csv"));
  EXPECT_EQ(record_lines(dir.path / "mpi"), static_cast<std::size_t>(kSmallRuns));
}

TEST(SweepMpi, ARankThatDiesStopsTheSweepAndResumeFinishesIt) {
  const fs::path& whole = reference_folder();
  TempDir dir;
  const fs::path spec = write_spec(dir.path, "small.json", kSmallSpec);
  const fs::path out = dir.path / "mpi";
  const pid_t pid = start_in_background(mpirun(3, sweep(spec, out, "--jobs 0")));
  ASSERT_GE(pid, 0);
  // Rank 2 (found by its OMPI_COMM_WORLD_RANK) is killed once a run is recorded.
  bool killed = false;
  for (const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
       !killed && std::chrono::steady_clock::now() < until;) {
    if (wait_for_records(out, 1)) {
      for (const auto& e : fs::directory_iterator("/proc")) {
        const std::string name = e.path().filename().string();
        if (name.find_first_not_of("0123456789") != std::string::npos) continue;
        std::ifstream env(e.path() / "environ", std::ios::binary);
        std::string text((std::istreambuf_iterator<char>(env)), std::istreambuf_iterator<char>());
        std::ifstream cmd(e.path() / "cmdline", std::ios::binary);
        std::string cmdline((std::istreambuf_iterator<char>(cmd)), std::istreambuf_iterator<char>());
        if (text.find(std::string("OMPI_COMM_WORLD_RANK=2") + '\0') != std::string::npos &&
            cmdline.find(out.string()) != std::string::npos && cmdline.find("sweep") != std::string::npos) {
          killed = ::kill(std::stoi(name), SIGKILL) == 0 || killed;
        }
      }
    }
    if (!killed) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(killed) << "rank 2 was not found running within 60 s";
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "mpirun reported success after a rank died";
  const std::size_t before = record_lines(out);
  EXPECT_LT(before, static_cast<std::size_t>(kSmallRuns));
  // What was recorded is intact, and --resume (here without MPI) runs the rest.
  const Result resumed = sh(sweep(spec, out, "--resume --jobs 2"));
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  EXPECT_EQ(record_lines(out), static_cast<std::size_t>(kSmallRuns));
  EXPECT_EQ(io::read_file(out / "outcomes.csv"), io::read_file(whole / "outcomes.csv"));
}
