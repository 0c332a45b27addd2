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
      // The request's own fields are judged by the API's request builder (io/run_request.h),
      // with its messages and field names (issue 21 item 8).
      {"plan --map flat --method nope",
       "hexplan plan: method: unknown method \"nope\" (one of: tripod, wave, free-gait, mcts, fast-mcts-random, "
       "fast-mcts-expert, sliding-mcts)"},
      {"plan --map flat --method tripod --broken 7", "hexplan plan: broken_legs[0]: must be in [1, 6], got 7"},
      {"plan --map flat --method tripod --broken 1,2,3,4",
       "hexplan plan: broken_legs: only 2 legs are usable: a hexapod needs at least three to stand"},
      {"plan --map flat --method tripod --set foo=1", "hexplan plan: params.foo: is not a known parameter (see GET /api/params)"},
      {"plan --map flat --method tripod --set n_samp=0", "hexplan plan: params.n_samp: parameter n_samp = 0 is out of range [1, 100000]"},
      {"plan --map flat --method tripod --set n_samp=abc", "hexplan plan: params.n_samp: must be a number"},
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

// Issue 21 item 1: `hexplan check` of a 3 MB file of 10^6 empty objects ran for minutes
// (nlohmann's callback parser is quadratic in them); read in one pass, it is refused as
// any file that is not a plan object is, and so is the same file with a single object.
TEST(Cli, CheckOfAMillionEmptyObjectsIsRefusedAsAnyNonPlan) {
  std::string text = "[";
  for (int i = 0; i < 1000000; ++i) text += i ? ",{}" : "{}";
  text += "]";
  const std::string many = tmp("million.json"), one = tmp("one.json");
  hexplan::io::write_file_atomic(many, text);
  hexplan::io::write_file_atomic(one, "[{}]");
  const Result expected = run("check " + one);
  ASSERT_EQ(expected.code, 2) << expected.out;
  const Result r = run("check " + many);
  EXPECT_EQ(r.code, expected.code) << r.out;
  EXPECT_EQ(r.out, expected.out);
  std::remove(many.c_str());
  std::remove(one.c_str());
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

TEST(Cli, MapFamilyIsReproducibleAndLoadsWithPlan) {
  const std::string dir = tmp("map-family");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/rotated.json";
  const Result a = run("map family rotated --seed 12 --out " + file);
  ASSERT_EQ(a.code, 0) << a.out;
  const Result b = run("map family rotated --seed 12");  // stdout: the same text
  ASSERT_EQ(b.code, 0);
  EXPECT_EQ(hexplan::io::read_file(file), b.out);
  const auto j = hexplan::io::parse_json(b.out);
  EXPECT_EQ(j["name"], "family-rotated-seed12");
  EXPECT_FALSE(j["points"].empty());
  EXPECT_FALSE(j.contains("random"));
  const Result p = run("plan --map " + file + " --method free-gait --out " + dir + "/plan.json");
  ASSERT_EQ(p.code, 0) << p.out;
  EXPECT_EQ(hexplan::io::parse_json(hexplan::io::read_file(dir + "/plan.json"))["map"]["name"], "family-rotated-seed12");
  EXPECT_EQ(run("check " + dir + "/plan.json").code, 0);
  // --name renames it; a region family (rubble: a grid with holes) loads as well.
  const Result n = run("map family rubble --seed 3 --name my-rubble --out " + dir + "/rubble.json");
  ASSERT_EQ(n.code, 0) << n.out;
  const Result q = run("plan --map " + dir + "/rubble.json --method free-gait --out " + dir + "/rubble-plan.json");
  ASSERT_EQ(q.code, 0) << q.out;
  EXPECT_EQ(hexplan::io::parse_json(hexplan::io::read_file(dir + "/rubble-plan.json"))["map"]["name"], "my-rubble");
  std::filesystem::remove_all(dir);
}

TEST(Cli, MapFamilyAndFaultsFamilyRefuseBadInputWithExitTwo) {
  struct Case {
    std::string args, message;
  } cases[] = {
      {"map family lava --seed 1", "hexplan map: family: unknown terrain family \"lava\" (known: flat, jittered, rotated, "
                                   "hexagonal, dense-random, stepping-stones, rubble)"},
      {"map family flat --seed -3", "hexplan map: --seed: must be in [0, 9223372036854775807], got -3"},
      {"map family flat --seed x1", "hexplan map: --seed: must be a whole number, got \"x1\""},
      {"map family flat", "hexplan map: --seed: is required"},
      {"map family flat --seed 1 --count 5", "hexplan map: --count: is not an option of `map family`"},
      {"map family flat --seed 1 --name a/b", "hexplan map: --name: must be 1-64 characters"},
      {"faults --family flat --maps flat", "hexplan faults: --family: and --maps exclude each other"},
      {"faults --family lava --count 1", "hexplan faults: --family: unknown terrain family \"lava\" (known: flat,"},
      {"faults --family flat,flat", "hexplan faults: --family: \"flat\" is listed twice"},
      {"faults --count 2", "hexplan faults: --count: needs --family"},
      {"faults --family flat --count 0", "hexplan faults: --count: must be in [1, 10000], got 0"},
      {"faults --family flat --sets singles,triples", "hexplan faults: --sets: unknown fault set \"triples\""},
      {"faults --family flat --fault-steps 9-3", "hexplan faults: --fault-steps: range \"9-3\" ends before it starts"},
      {"faults --family flat --fault-steps 1,x", "hexplan faults: --fault-steps: expects steps K in [0, 10000]"},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.args << "\n" << r.out;
  }
}

TEST(Cli, FaultsOverAFamilyWritesItsTablesAndClassifiesEachRun) {
  // One flat map, free gait, planner seed 1, only the healthy robot: 1 x 1 x 1 x 1 = 1 run.
  const std::filesystem::path out = tmp("faults-family");
  std::filesystem::remove_all(out);
  const Result r = run("faults --family flat --count 1 --sets none --methods free-gait --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("## Per family\n"), std::string::npos) << r.out;  // the tables, on stdout
  EXPECT_NE(r.out.find("## Per family and method\n"), std::string::npos) << r.out;
  const std::string plan = "plans/family-flat-seed1-free-gait-none-s1.json";
  ASSERT_TRUE(std::filesystem::exists(out / plan));
  EXPECT_EQ(run("check " + (out / plan).string()).code, 0);

  const std::string csv = hexplan::io::read_file((out / "families.csv").string());
  std::istringstream lines(csv);
  std::string header, row, extra;
  ASSERT_TRUE(std::getline(lines, header));
  ASSERT_TRUE(std::getline(lines, row));
  EXPECT_FALSE(std::getline(lines, extra)) << extra;  // exactly one run
  EXPECT_EQ(header.substr(0, 48), "family,map,terrain_seed,method,seed,preset,fault");
  EXPECT_EQ(row.rfind("flat,family-flat-seed1,1,free-gait,1,extended,none,,", 0), 0u) << row;
  // The healthy robot is its own reference: it reaches the goal (class goal) or it does not
  // (healthy-fails); it can never be impossible or the planner's.
  const bool reached = row.find(",true,") != std::string::npos;
  EXPECT_NE(row.find(reached ? ",goal,\"\"," : ",healthy-fails,\"\","), std::string::npos) << row;
  EXPECT_EQ(row.substr(row.size() - 8), ",\"valid\"") << row;

  const std::string md = hexplan::io::read_file((out / "families.md").string());
  const std::string family_row = std::string("| flat | 1 | 1 | ") + (reached ? "1 | 100% | 0 |" : "0 | 0% | 1 |") + " 0 | 0 |";
  EXPECT_NE(md.find(family_row), std::string::npos) << family_row << "\n" << md;
  EXPECT_NE(md.find("| none | " + std::string(reached ? "1/1" : "0/1") + " |"), std::string::npos) << md;
  EXPECT_NE(md.find("Every one of the 1 plans (in plans/) passes `hexplan check`."), std::string::npos) << md;
  const std::string summary = hexplan::io::read_file((out / "families-summary.csv").string());
  EXPECT_NE(summary.find(std::string("\nflat,free-gait,1,1,") + (reached ? "1,1.0000," : "0,0.0000,")), std::string::npos)
      << summary;
  std::filesystem::remove_all(out);
}

// A plan whose map needs more shape tests than the terrain's limit (docs/api.md: the API
// answers 422): `render` refuses it as bad input, exit 2 with the terrain's message, not 1
// (reserved for the renderer's own failures). The map: a 100 x 20 m region at resolution
// 0.1 (1000 x 200 grid points) under 300 holes each over all of it: 300 x 2e5 = 6e7 tests,
// past the limit of 5e7.
TEST(Cli, RenderOfAPlanWhoseMapIsPastTheShapeLimitIsBadInput) {
  const std::string plan_path = tmp("shape-limit-plan.json");
  ASSERT_EQ(run("plan --map flat --method tripod --preset paper --out " + plan_path).code, 0);
  auto plan = hexplan::io::parse_json(hexplan::io::read_file(plan_path));
  auto& map = plan["map"];
  map["bounds"] = {{"xmin", -1}, {"xmax", 100}, {"ymin", -1}, {"ymax", 20}};
  map["resolution"] = 0.1;
  map["regions"] = nlohmann::json::array({{{"shape", "rect"}, {"min", {0, 0}}, {"max", {99.9, 19.9}}}});
  map["holes"] = nlohmann::json::array();
  for (int k = 0; k < 300; ++k) map["holes"].push_back({{"shape", "rect"}, {"min", {0, 0}}, {"max", {99.9, 19.9}}});
  hexplan::io::write_file_atomic(plan_path, plan.dump());
  const Result r = run("render --plan " + plan_path + " --out " + tmp("shape-limit.png"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("50000000 shape tests"), std::string::npos) << r.out;
  std::filesystem::remove(plan_path);
}

// `serve --help` names the default maps folder, resolved as serve resolves it:
// $XDG_DATA_HOME/hexplan/maps when set, else $HOME/.local/share/hexplan/maps.
TEST(Cli, ServeHelpNamesTheDefaultMapsFolder) {
  for (const bool xdg : {false, true}) {
    const std::string env = xdg ? "env HOME=/tmp/hexplan-home XDG_DATA_HOME=/tmp/hexplan-xdg "
                                : "env -u XDG_DATA_HOME HOME=/tmp/hexplan-home ";
    std::string out;
    FILE* p = popen((env + HEXPLAN_BINARY + " serve --help 2>&1").c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::array<char, 4096> buf;
    std::size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
    EXPECT_EQ(WEXITSTATUS(pclose(p)), 0);
    const std::string expected = xdg ? "here: /tmp/hexplan-xdg/hexplan/maps" : "here: /tmp/hexplan-home/.local/share/hexplan/maps";
    EXPECT_NE(out.find(expected), std::string::npos) << out;
  }
}
