// GET /api/health's `limits`: the values the server was started with (not copies of the
// defaults), and the ones a client plans by are the ones the server enforces.
#include "http_test_util.h"

namespace hexplan::test {

namespace {

http::Limits lowered() {
  http::Limits l;
  l.max_active_runs = 2;
  l.max_time_s = 7.5;
  l.max_nodes = 123457;
  l.max_step_iterations = 321;
  l.max_streams = 9;
  l.max_body_bytes = 200000;
  l.max_json_depth = 11;
  l.max_finished_runs = 5;
  l.finished_ttl = std::chrono::seconds{77};
  l.idle_ttl = std::chrono::seconds{66};
  l.max_user_maps = 12;
  l.max_saved_runs = 13;
  return l;
}

}  // namespace

TEST(HttpLimitsApi, HealthServesTheLimitsTheServerWasStartedWith) {
  const http::Limits l = lowered();
  const http::Limits defaults;
  // every value differs from its default, so a copy of the defaults cannot pass
  ASSERT_NE(l.max_active_runs, defaults.max_active_runs);
  ASSERT_NE(l.max_time_s, defaults.max_time_s);
  ASSERT_NE(l.max_nodes, defaults.max_nodes);
  TestServer server(l);
  const Reply r = get(server.port(), "/api/health");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json_body["status"], "ok");
  const json& got = r.json_body["limits"];
  ASSERT_TRUE(got.is_object()) << r.body;
  const json want = {{"max_active_runs", 2},
                     {"max_time_s", 7.5},
                     {"max_nodes", 123457},
                     {"max_run_threads", l.max_run_threads},
                     {"max_step_iterations", 321},
                     {"max_streams", 9},
                     {"max_body_bytes", 200000},
                     {"max_json_depth", 11},
                     {"max_finished_runs", 5},
                     {"finished_ttl_s", 77},
                     {"idle_ttl_s", 66},
                     {"max_user_maps", 12},
                     {"max_saved_runs", 13}};
  EXPECT_EQ(got, want) << got.dump();
}

TEST(HttpLimitsApi, DefaultServerServesTheDefaults) {
  TestServer server;
  const json got = get(server.port(), "/api/health").json_body["limits"];
  const http::Limits d;
  EXPECT_EQ(got["max_active_runs"], d.max_active_runs);
  EXPECT_EQ(got["max_time_s"], d.max_time_s);
  EXPECT_EQ(got["max_nodes"], d.max_nodes);
  EXPECT_EQ(got["max_run_threads"], d.max_run_threads);
  EXPECT_EQ(got["max_step_iterations"], d.max_step_iterations);
}

// What the client reads is what the server enforces: time_limit_s just over the served
// max_time_s and max_nodes just over the served max_nodes are refused naming the field, a
// run at both caps is taken, and the run past max_active_runs gets 429.
TEST(HttpLimitsApi, TheServedLimitsAreTheEnforcedOnes) {
  TestServer server(lowered());
  const json limits = get(server.port(), "/api/health").json_body["limits"];
  const double max_time = limits["max_time_s"].get<double>();
  const int max_nodes = limits["max_nodes"].get<int>();
  const int max_runs = limits["max_active_runs"].get<int>();
  const json long_time = {{"map", small_map()}, {"method", "mcts"}, {"params", {{"time_limit_s", max_time + 0.5}, {"max_nodes", max_nodes}}}};
  Reply refused = post(server.port(), "/api/runs", long_time);
  EXPECT_EQ(refused.status, 400) << refused.body;
  EXPECT_EQ(refused.field(), "params.time_limit_s") << refused.body;
  const json many_nodes = {{"map", small_map()}, {"method", "mcts"}, {"params", {{"time_limit_s", max_time}, {"max_nodes", max_nodes + 1}}}};
  refused = post(server.port(), "/api/runs", many_nodes);
  EXPECT_EQ(refused.status, 400) << refused.body;
  EXPECT_EQ(refused.field(), "params.max_nodes") << refused.body;
  // step-mode runs at the caps stay active (paused) until cancelled
  const json step_run = {{"map", "flat"}, {"method", "sliding-mcts"}, {"params", {{"n_samp", 5000}, {"max_nodes", max_nodes}, {"time_limit_s", max_time}}}, {"seed", 1}, {"mode", "step"}};
  std::vector<std::string> ids;
  for (int i = 0; i < max_runs; ++i) ids.push_back(create_run(server.port(), step_run));
  const Reply full = post(server.port(), "/api/runs", step_run);
  EXPECT_EQ(full.status, 429) << full.body;
  EXPECT_EQ(full.code(), "too_many_runs");
  for (const auto& id : ids) EXPECT_EQ(del(server.port(), "/api/runs/" + id).status, 200);
}

}  // namespace hexplan::test
