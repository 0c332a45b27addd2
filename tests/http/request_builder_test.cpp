// Issue 21 item 8: POST /api/runs and `hexplan plan` build their plan requests with one
// builder (io/run_request.h), so the same request gets the same error message, or the same
// plan, from either. The CLI runs as the real binary (HEXPLAN_BINARY).
#include "http_test_util.h"

#include "io/files.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace hexplan::test {

namespace fs = std::filesystem;

namespace {

struct CliResult {
  int code = -1;
  std::string out, err;
};

// Runs `hexplan ARGS` (arguments without shell metacharacters) with stdout and stderr in files.
CliResult run_cli(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout", err = dir / "stderr";
  const std::string cmd = std::string(HEXPLAN_BINARY) + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  const auto slurp = [](const fs::path& p) {
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

struct Case {
  std::string cli;  // `hexplan plan --map flat` + this
  json api;         // POST /api/runs: {"map": "flat"} + this
  int status;       // the API's status (the CLI exits 2 for every one)
};

}  // namespace

// Bad requests, each given both ways: the CLI prints "hexplan plan: " and the API's message.
TEST(RequestBuilder, TheSameBadRequestGetsTheSameMessageFromTheCliAndTheApi) {
  TestServer server;
  const Case cases[] = {
      {"--method walk", {{"method", "walk"}}, 400},
      {"--method tripod --broken 1,2,3,4", {{"method", "tripod"}, {"broken_legs", {1, 2, 3, 4}}}, 422},
      {"--method tripod --broken 1,2,3,4,5,6", {{"method", "tripod"}, {"broken_legs", {1, 2, 3, 4, 5, 6}}}, 422},
      {"--method sliding-mcts --broken 1,2 --fault 3@5 --fault 4@9",
       {{"method", "sliding-mcts"}, {"broken_legs", {1, 2}}, {"faults", {{{"leg", 3}, {"step", 5}}, {{"leg", 4}, {"step", 9}}}}},
       422},
      {"--method tripod --broken 7", {{"method", "tripod"}, {"broken_legs", {7}}}, 400},
      {"--method tripod --broken 2,2", {{"method", "tripod"}, {"broken_legs", {2, 2}}}, 400},
      {"--method tripod --fault 3@-1", {{"method", "tripod"}, {"faults", {{{"leg", 3}, {"step", -1}}}}}, 400},
      {"--method mcts --set n_samp=0", {{"method", "mcts"}, {"params", {{"n_samp", 0}}}}, 400},
      {"--method mcts --set frobs=1", {{"method", "mcts"}, {"params", {{"frobs", 1}}}}, 400},
      {"--method mcts --preset fancy", {{"method", "mcts"}, {"params", {{"preset", "fancy"}}}}, 400},
      {"--method mcts --seed -4", {{"method", "mcts"}, {"seed", -4}}, 400},
      {"--method mcts --seed 2.5", {{"method", "mcts"}, {"seed", 2.5}}, 400},
  };
  for (const Case& c : cases) {
    json body = c.api;
    body["map"] = "flat";
    const Reply api = post(server.port(), "/api/runs", body);
    EXPECT_EQ(api.status, c.status) << c.cli << ": " << api.body;
    const std::string message = api.json_body["error"]["message"].get<std::string>();
    const CliResult cli = run_cli("plan --map flat " + c.cli + " --out " + (server.temp_dir() / "plan.json").string(),
                                  server.temp_dir());
    EXPECT_EQ(cli.code, 2) << c.cli << ": " << cli.err;
    EXPECT_EQ(cli.err, "hexplan plan: " + message + "\n") << c.cli;
  }
}

// The same request both ways gives the same plan (all but the time it took): method, seed,
// params over the preset, legs broken at the start and later, on the same map.
TEST(RequestBuilder, TheSameRequestGetsTheSamePlanFromTheCliAndTheApi) {
  TestServer server;
  const fs::path map_file = server.temp_dir() / "small.json";
  io::write_file_atomic(map_file, small_map().dump());
  const json api_body = {{"map", small_map()},
                         {"method", "sliding-mcts"},
                         {"seed", 7},
                         {"params", {{"n_samp", 40}, {"max_nodes", 3000}, {"time_limit_s", 300}}},
                         {"broken_legs", {2}},
                         {"faults", {{{"leg", 5}, {"step", 3}}}}};
  const std::string id = create_run(server.port(), api_body);
  const json run = wait_run_end(server.port(), id);
  ASSERT_TRUE(run["plan"].is_object()) << run.dump();
  const fs::path out = server.temp_dir() / "cli-plan.json";
  const CliResult cli = run_cli("plan --map " + map_file.string() +
                                    " --method sliding-mcts --seed 7 --set n_samp=40 --set max_nodes=3000"
                                    " --set time_limit_s=300 --broken 2 --fault 5@3 --out " + out.string(),
                                server.temp_dir());
  ASSERT_EQ(cli.code, 0) << cli.err;
  const json cli_plan = io::parse_json(io::read_file(out.string()), out.string(), 64);
  EXPECT_EQ(without_timing(cli_plan), without_timing(run["plan"]));
  EXPECT_GT(run["plan"]["states"].size(), 1u);
}

}  // namespace hexplan::test
