// The hexplan command line: exit codes and messages on bad input, plan output and check.
#include "io/files.h"
#include "io/json_codec.h"

#include <gtest/gtest.h>

#include <array>
#include <set>
#include <sstream>
#include <cstdio>
#include <filesystem>
#include <sys/wait.h>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

namespace {

struct Result {
  int code;
  std::string out;  // stdout and stderr together
};

Result run(const std::string& args) {
  const std::string cmd = std::string(HEXPLAN_BINARY) + " " + args + " 2>&1";
  Result r{-1, {}};
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// A path in this process's own temporary folder (pid in the name: two builds testing at once
// on one machine never share, or remove, each other's files).
std::string tmp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("hexplan-cli-test-" + std::to_string(::getpid()) + "-" + name)).string();
}

}  // namespace

TEST(Cli, BadInputExitsTwoNamingTheProblem) {
  struct Case {
    std::string args, message;
  } cases[] = {
      {"plan --map flat --method nope", "hexplan plan: --method: unknown method \"nope\" (see `hexplan methods`)"},
      {"plan --map flat --method tripod --broken 7", "hexplan plan: --broken: leg numbers are 1-6 separated by commas, got \"7\""},
      {"plan --map flat --method tripod --set foo=1", "hexplan plan: --set: unknown parameter 'foo' (see `hexplan params`)"},
      {"plan --map flat --method tripod --set n_samp=0", "hexplan plan: --set: parameter n_samp = 0 is out of range [1, 100000]"},
      {"plan --map flat --method tripod --set n_samp=abc", "hexplan plan: --set n_samp: must be a finite number, got \"abc\""},
      {"plan --map /nonexistent/map.json --method tripod", "hexplan plan: /nonexistent/map.json: is not a readable file"},
      {"plan --map flat --method tripod --bogus 1", "hexplan plan: --bogus: is not an option of this command (see --help)"},
      {"plan --method tripod", "hexplan plan: --map: is required (a built-in map name or a path)"},
      {"frobnicate", "hexplan: unknown command \"frobnicate\""},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.args << "\n" << r.out;
  }
}

TEST(Cli, InvalidMapFileIsRejectedWithItsField) {
  const std::string path = tmp("bad-map.json");
  hexplan::io::write_file_atomic(path, R"({"format": "hexplan.map/1", "points": [[0, 0], [1e9, 0]]})");
  const Result r = run("plan --map " + path + " --method tripod");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("map.points[1][0]: must be in [-1000, 1000], got 1e+09"), std::string::npos) << r.out;
}

TEST(Cli, PlanWritesJsonAndASummaryAndCheckAcceptsIt) {
  const std::string path = tmp("plan.json");
  const Result r = run("plan --map segmented --method free-gait --broken 4 --out " + path);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("free-gait on segmented (seed 1): "), std::string::npos) << r.out;
  const auto j = hexplan::io::parse_json(hexplan::io::read_file(path));
  EXPECT_EQ(j["format"], "hexplan.plan/1");
  EXPECT_EQ(j["broken_legs"], hexplan::io::json::array({4}));
  EXPECT_EQ(j["params"]["bm_min"], 0.05);
  const Result ok = run("check " + path);
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(ok.out.find("valid: "), std::string::npos);
}

TEST(Cli, CheckReportsEachViolationWithStepAndLeg) {
  // Declare L2 broken at the start in a plan where it walks.
  for (const std::string preset : {"paper", "extended"}) {
    SCOPED_TRACE(preset);
    const std::string path = tmp("plan2-" + preset + ".json");
    ASSERT_EQ(run("plan --map flat --method tripod --preset " + preset + " --out " + path).code, 0);
    auto j = hexplan::io::parse_json(hexplan::io::read_file(path));
    j["broken_legs"] = hexplan::io::json::array({2});
    j["faults"] = hexplan::io::json::array({{{"leg", 2}, {"step", 0}}});
    j.erase("gait");  // derived from states and faults: a stale one is an error of its own (codec_test)
    const std::string bad = tmp("plan2-bad-" + preset + ".json");
    hexplan::io::write_file_atomic(bad, j.dump());
    const Result r = run("check " + bad);
    EXPECT_EQ(r.code, 1);
    if (preset == "paper") {
      // The paper: a leg broken at the start is up from the start (docs/model.md §7.3).
      EXPECT_NE(r.out.find("step 0, leg L2: leg broken at the start is on the ground"), std::string::npos) << r.out;
    } else {
      // Broken while standing: it may stay down at step 0, but the tripod swings L2 in
      // transition 1 or 2 (the tripods alternate) and lands it.
      EXPECT_EQ(r.out.find("step 0, leg L2"), std::string::npos) << r.out;
      const bool lands = r.out.find("step 1, leg L2: broken leg lands after its fault step") != std::string::npos ||
                         r.out.find("step 2, leg L2: broken leg lands after its fault step") != std::string::npos;
      EXPECT_TRUE(lands) << r.out;
    }
    EXPECT_NE(r.out.find("invalid: "), std::string::npos);
  }
}

TEST(Cli, MapRandomListsThePointsAndIsReproducible) {
  const Result a = run("map random --count 25 --seed 9");
  const Result b = run("map random --count 25 --seed 9");
  ASSERT_EQ(a.code, 0);
  EXPECT_EQ(a.out, b.out);
  const auto j = hexplan::io::parse_json(a.out);
  EXPECT_EQ(j["points"].size(), 25u);
  EXPECT_FALSE(j.contains("random"));
}

TEST(Cli, ParamsAndMethodsListTheRegistry) {
  const Result p = run("params --json");
  ASSERT_EQ(p.code, 0);
  const auto j = hexplan::io::parse_json(p.out);
  bool found = false;
  for (const auto& e : j)
    if (e["name"] == "n_samp") {
      found = true;
      EXPECT_EQ(e["default"], 500);
      EXPECT_EQ(e["unit"], "count");
    }
  EXPECT_TRUE(found);
  const Result m = run("methods");
  EXPECT_NE(m.out.find("sliding-mcts"), std::string::npos);
  EXPECT_NE(m.out.find("fast-mcts-expert"), std::string::npos);
}

TEST(Cli, OutputToADeviceLeavesTheDeviceInPlace) {
  // Writing a plan to a device or pipe must write through it, never replace it by a file
  // (atomic renames apply to regular files only). The device is a FIFO this test makes in
  // its own temporary folder, so a regression replaces only that FIFO, never a system
  // device such as /dev/null.
  const std::filesystem::path dir = tmp("fifo-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string fifo = (dir / "plan.pipe").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  // O_RDWR opens a FIFO without waiting for a writer (Linux), so the program's open for
  // writing cannot block either; a reader thread drains it so a plan larger than the pipe
  // buffer cannot block the writer. Every wait is bounded: poll times out after 100 ms and
  // the thread stops once the command has returned.
  const int fd = ::open(fifo.c_str(), O_RDWR | O_NONBLOCK);
  ASSERT_GE(fd, 0) << std::strerror(errno);
  std::atomic<bool> done{false};
  std::string received;
  std::thread reader([&] {
    std::array<char, 4096> buf;
    while (true) {
      pollfd p{fd, POLLIN, 0};
      const bool last = done.load();
      if (::poll(&p, 1, 100) > 0) {
        const ssize_t n = ::read(fd, buf.data(), buf.size());
        if (n > 0) {
          received.append(buf.data(), static_cast<std::size_t>(n));
          continue;
        }
      }
      if (last) break;  // the command had returned before this empty poll: all is read
    }
  });
  const Result r = run("plan --map flat --method tripod --out " + fifo);
  done = true;
  reader.join();
  ::close(fd);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(std::filesystem::is_fifo(fifo));
  EXPECT_FALSE(std::filesystem::is_regular_file(fifo));
  // The plan went through the pipe: it parses and names the map it was planned on.
  const auto j = hexplan::io::parse_json(received);
  EXPECT_EQ(j["map"]["name"], "flat");
  std::filesystem::remove_all(dir);
}

TEST(Cli, FaultsSavesEveryPlanAndEachPassesCheck) {
  // A short flat map (the goal 1 m ahead) so the 21 runs take seconds.
  const std::filesystem::path dir = tmp("faults");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto map = hexplan::io::parse_json(hexplan::io::read_file(std::string(HEXPLAN_SOURCE_ROOT) + "/maps/flat.json"));
  map["name"] = "flat-short";
  map["goal"] = {{"x", 1.0}, {"y", 0.0}};
  const std::string map_path = (dir / "flat-short.json").string();
  hexplan::io::write_file_atomic(map_path, map.dump());
  const std::filesystem::path out = dir / "out";
  const Result r = run("faults --maps " + map_path + " --methods sliding-mcts --seeds 1 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;

  // The fault sets: each of the 6 legs alone and each of the 6*5/2 = 15 pairs, so one map,
  // one method and one seed make 21 plans, named <map>-<method>-<legs>-s<seed>.json.
  std::set<std::string> expected;
  for (int i = 1; i <= 6; ++i) {
    expected.insert("flat-short-sliding-mcts-L" + std::to_string(i) + "-s1.json");
    for (int j = i + 1; j <= 6; ++j)
      expected.insert("flat-short-sliding-mcts-L" + std::to_string(i) + "+L" + std::to_string(j) + "-s1.json");
  }
  ASSERT_EQ(expected.size(), 21u);
  std::set<std::string> found;
  for (const auto& e : std::filesystem::directory_iterator(out / "plans")) found.insert(e.path().filename().string());
  EXPECT_EQ(found, expected);

  // Each saved plan passes `hexplan check` on its own, and is the run its name says.
  for (const std::string& name : expected) {
    const std::string path = (out / "plans" / name).string();
    const Result c = run("check " + path);
    EXPECT_EQ(c.code, 0) << name << "\n" << c.out;
    EXPECT_NE(c.out.find("valid: "), std::string::npos) << name;
    const auto j = hexplan::io::parse_json(hexplan::io::read_file(path));
    EXPECT_EQ(j["map"]["name"], "flat-short") << name;
    EXPECT_EQ(j["method"], "sliding-mcts") << name;
    std::string legs;
    for (const auto& l : j["broken_legs"]) legs += (legs.empty() ? "L" : "+L") + std::to_string(l.get<int>());
    EXPECT_EQ("flat-short-sliding-mcts-" + legs + "-s1.json", name);
  }

  // The CSV names each run's plan file and records its check; the table says all passed.
  const std::string csv = hexplan::io::read_file((out / "faults.csv").string());
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_NE(line.find(",plan,check"), std::string::npos) << line;
  int rows = 0;
  while (std::getline(lines, line)) {
    ++rows;
    EXPECT_NE(line.find(",\"plans/flat-short-sliding-mcts-"), std::string::npos) << line;
    EXPECT_EQ(line.substr(line.size() - 8), ",\"valid\"") << line;
  }
  EXPECT_EQ(rows, 21);
  const std::string md = hexplan::io::read_file((out / "faults.md").string());
  EXPECT_NE(md.find("Every one of the 21 plans (in plans/) passes `hexplan check`."), std::string::npos) << md;
  std::filesystem::remove_all(dir);
}
