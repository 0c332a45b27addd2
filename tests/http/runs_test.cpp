// Runs: every method planned through the server gives exactly `make_plan`'s plan; the
// controls (cancel, pause, resume, step) and their conflicts; the run cap; retention.
#include "http_test_util.h"

#include "io/files.h"

namespace hexplan::test {

namespace {

// The request `hexplan plan` would make, with the server's defaults applied to it (the
// extended preset, docs/model.md §9).
PlanRequest reference_request(const json& map, const std::string& method, const json& params, std::uint64_t seed,
                              const json& broken = json::array()) {
  PlanRequest rq;
  rq.map = map.is_string() ? io::load_map(map.get<std::string>()) : io::map_from_json(map, "map");
  rq.robot = io::load_robot("elspider");
  rq.method = *method_from_name(method);
  rq.params = io::params_from_json(params, preset_params(kDefaultPreset));
  if (rq.params.time_limit_s == 0) rq.params.time_limit_s = 300;  // the server's time cap
  rq.seed = seed;
  rq.broken = io::broken_from_json(broken);
  return rq;
}

json long_run(const std::string& mode = "run") {
  // Sliding-MCTS on flat ground with many samples: tens of seconds, far longer than a test.
  return {{"map", "flat"}, {"method", "sliding-mcts"}, {"params", {{"n_samp", 5000}}}, {"seed", 1}, {"mode", mode}};
}

std::uint64_t iterations_of(int port, const std::string& id) {
  return get(port, "/api/runs/" + id).json_body["progress"]["iterations"].get<std::uint64_t>();
}

}  // namespace

TEST(HttpRuns, EveryMethodGivesTheCommandLinePlan) {
  TestServer server;
  const json params = {{"n_samp", 30}, {"n_iter", 40}};
  for (const MethodInfo& m : method_registry()) {
    SCOPED_TRACE(m.name);
    const std::string id = create_run(server.port(), {{"map", small_map()}, {"method", m.name}, {"params", params}, {"seed", 7}});
    const json run = wait_run_end(server.port(), id);
    ASSERT_EQ(run["status"], "finished");
    ASSERT_TRUE(run["plan"].is_object());
    const json expected = io::plan_to_json(make_plan(reference_request(small_map(), m.name, params, 7)));
    EXPECT_EQ(without_timing(run["plan"]), without_timing(expected));
    EXPECT_EQ(run["result"]["status"], "goal");
    EXPECT_EQ(run["result"], run["plan"]["result"]);
  }
}

TEST(HttpRuns, BuiltInMapByNameWithBrokenLegGivesTheCommandLinePlan) {
  TestServer server;
  const json params = {{"n_samp", 40}};
  const std::string id = create_run(server.port(), {{"map", "random-300"}, {"method", "sliding-mcts"}, {"params", params},
                                                    {"seed", 3}, {"broken_legs", {2}}});
  const json run = wait_run_end(server.port(), id);
  ASSERT_EQ(run["status"], "finished");
  const json expected = io::plan_to_json(make_plan(reference_request("random-300", "sliding-mcts", params, 3, {2})));
  EXPECT_EQ(without_timing(run["plan"]), without_timing(expected));
  EXPECT_EQ(run["plan"]["broken_legs"], json({2}));
}

TEST(HttpRuns, FaultsWithTheirStepAndThePaperPresetGiveTheCommandLinePlan) {
  TestServer server;
  // L3 breaks at step 4 (docs/model.md §7.3), in both presets.
  for (const char* preset : {"extended", "paper"}) {
    SCOPED_TRACE(preset);
    const json params = {{"n_samp", 30}, {"preset", preset}};
    const std::string id = create_run(server.port(), {{"map", small_map()}, {"method", "free-gait"}, {"params", params},
                                                      {"seed", 5}, {"faults", {{{"leg", 3}, {"step", 4}}}}});
    const json run = wait_run_end(server.port(), id);
    ASSERT_EQ(run["status"], "finished");
    PlanRequest rq = reference_request(small_map(), "free-gait", params, 5);
    rq.faults.step[2] = 4;
    EXPECT_EQ(without_timing(run["plan"]), without_timing(io::plan_to_json(make_plan(rq))));
    EXPECT_EQ(run["plan"]["faults"], json::array({{{"leg", 3}, {"step", 4}}}));
    EXPECT_EQ(run["plan"]["params"]["preset"], preset);
  }
  // A leg listed twice is a 400 naming the field.
  const auto r = post(server.port(), "/api/runs",
                      json{{"map", small_map()}, {"method", "tripod"}, {"broken_legs", {3}}, {"faults", {{{"leg", 3}, {"step", 2}}}}});
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(r.json_body["error"]["field"], "faults[0]");
}

TEST(HttpRuns, ContinueFromAStepWithAFaultIsThePlanWithThatFaultScheduled) {
  // "Replan from here": the free gait draws no random numbers, so continuing a healthy run
  // from state k with L3 broken at k gives the plan of a run with L3@k from the start
  // (docs/model.md §7.3); the first k+1 states are the healthy run's.
  TestServer server;
  const json params = json::object();
  const std::string healthy_id = create_run(server.port(), {{"map", small_map()}, {"method", "free-gait"}, {"seed", 5}});
  const json healthy = wait_run_end(server.port(), healthy_id);
  ASSERT_EQ(healthy["status"], "finished");
  const json& states = healthy["plan"]["states"];
  int k = -1;
  for (std::size_t i = 3; i + 1 < states.size() && k < 0; ++i)
    if (states[i]["contact"][2].get<bool>()) k = static_cast<int>(i);
  ASSERT_GT(k, 0) << "L3 stands in some state 3.. before the end";
  const std::string id = create_run(server.port(), {{"continue", {{"run", healthy_id}, {"step", k}}},
                                                    {"faults", {{{"leg", 3}, {"step", k}}}}});
  const json run = wait_run_end(server.port(), id);
  ASSERT_EQ(run["status"], "finished");
  EXPECT_EQ(run["method"], "free-gait");
  PlanRequest rq = reference_request(small_map(), "free-gait", params, 5);
  rq.faults.step[2] = k;
  json got = without_timing(run["plan"]), want = without_timing(io::plan_to_json(make_plan(rq)));
  // The free gait counts one iteration per transition tried: the continued run tried all
  // but the first k.
  EXPECT_EQ(got["result"]["iterations"].get<int>(), want["result"]["iterations"].get<int>() - k);
  got["result"].erase("iterations");
  want["result"].erase("iterations");
  EXPECT_EQ(got, want);
  for (int i = 0; i <= k; ++i) EXPECT_EQ(run["plan"]["states"][i], states[i]) << i;

  // Another method may plan the rest; the prefix stays.
  const std::string sid = create_run(server.port(), {{"continue", {{"run", healthy_id}, {"step", k}}},
                                                     {"method", "sliding-mcts"}, {"faults", {{{"leg", 3}, {"step", k}}}}});
  const json srun = wait_run_end(server.port(), sid);
  ASSERT_EQ(srun["status"], "finished");
  EXPECT_EQ(srun["plan"]["method"], "sliding-mcts");
  for (int i = 0; i <= k; ++i) EXPECT_EQ(srun["plan"]["states"][i], states[i]) << i;
  EXPECT_EQ(srun["plan"]["faults"], json::array({{{"leg", 3}, {"step", k}}}));

  // Bad continuations name their field.
  auto refused = [&](const json& body, int status, const std::string& field) {
    const Reply r = post(server.port(), "/api/runs", body);
    EXPECT_EQ(r.status, status) << r.body;
    EXPECT_EQ(r.field(), field) << r.body;
  };
  const int last = static_cast<int>(states.size()) - 1;
  refused({{"continue", {{"run", "r999"}, {"step", 1}}}}, 404, "continue.run");
  refused({{"continue", {{"run", healthy_id}, {"step", last + 1}}}}, 400, "continue.step");
  refused({{"continue", {{"run", healthy_id}, {"step", -1}}}}, 400, "continue.step");
  refused({{"continue", {{"run", healthy_id}}}}, 400, "continue.step");
  refused({{"continue", {{"step", 1}}}}, 400, "continue.run");
  refused({{"continue", {{"run", healthy_id}, {"step", 2}, {"from", 1}}}}, 400, "continue.from");
  refused({{"continue", {{"run", healthy_id}, {"step", 2}}}, {"map", "flat"}}, 400, "map");
  refused({{"continue", {{"run", healthy_id}, {"step", 4}}}, {"faults", {{{"leg", 2}, {"step", 3}}}}}, 400, "faults");
  refused({{"continue", {{"run", id}, {"step", k + 1}}}, {"faults", {{{"leg", 3}, {"step", k + 1}}}}}, 400, "faults");
  const std::string paused = create_run(server.port(), long_run("step"));
  refused({{"continue", {{"run", paused}, {"step", 0}}}}, 409, "continue.run");
  del(server.port(), "/api/runs/" + paused);
}

TEST(HttpRuns, ContinueWithParamsUsesThemAndOpensARunKeptOnlyOnDisk) {
  // The page replans with what it has selected now: params given with continue are the new
  // run's (over the preset's defaults, as for a run from the start), not the old run's. The
  // continued run here has left memory (only one ended run is kept there) and is read back
  // from <maps-dir>/.runs, as after a restart.
  http::Limits limits;
  limits.max_finished_runs = 1;
  TestServer server(limits);
  const std::string old_id = create_run(server.port(), {{"map", small_map()}, {"method", "free-gait"}, {"seed", 5}});
  const json old = wait_run_end(server.port(), old_id);
  ASSERT_EQ(old["status"], "finished");
  wait_run_end(server.port(), create_run(server.port(), {{"map", small_map()}, {"method", "tripod"}}));
  ASSERT_NE(get(server.port(), "/api/runs").json_body[0]["id"], old_id) << "the old run left memory";
  const json& states = old["plan"]["states"];
  int k = -1;
  for (std::size_t i = 3; i + 1 < states.size() && k < 0; ++i)
    if (states[i]["contact"][2].get<bool>()) k = static_cast<int>(i);
  ASSERT_GT(k, 0);
  const json params = {{"n_samp", 30}, {"c_ucb", 0.5}};
  const std::string id = create_run(server.port(), {{"continue", {{"run", old_id}, {"step", k}}}, {"method", "sliding-mcts"},
                                                    {"params", params}, {"seed", 2}, {"faults", {{{"leg", 3}, {"step", k}}}}});
  const json run = wait_run_end(server.port(), id);
  ASSERT_EQ(run["status"], "finished");
  EXPECT_EQ(run["plan"]["params"]["n_samp"], 30);
  EXPECT_EQ(run["plan"]["params"]["c_ucb"], 0.5);
  EXPECT_EQ(run["plan"]["params"]["preset"], "extended");
  // The same as the command line's request with those params, the old states 0..k as its
  // prefix and L3 breaking at k.
  PlanRequest rq = reference_request(small_map(), "sliding-mcts", params, 2);
  const Plan old_plan = io::plan_from_json(old["plan"]);
  rq.prefix.assign(old_plan.states.begin(), old_plan.states.begin() + k + 1);
  rq.faults.step[2] = k;
  EXPECT_EQ(without_timing(run["plan"]), without_timing(io::plan_to_json(make_plan(rq))));
  // Without params the continued run's are kept (the free gait's run had the defaults).
  const std::string same = create_run(server.port(), {{"continue", {{"run", old_id}, {"step", k}}}, {"method", "sliding-mcts"}});
  EXPECT_EQ(wait_run_end(server.port(), same)["plan"]["params"], old["plan"]["params"]);

  auto refused = [&](const json& body, int status, const std::string& field) {
    const Reply r = post(server.port(), "/api/runs", body);
    EXPECT_EQ(r.status, status) << r.body;
    EXPECT_EQ(r.field(), field) << r.body;
  };
  const json from = {{"run", old_id}, {"step", k}};
  refused({{"continue", from}, {"params", {{"n_samp", 0}}}}, 400, "params.n_samp");
  refused({{"continue", from}, {"params", {{"no_such", 1}}}}, 400, "params.no_such");
  refused({{"continue", from}, {"params", {{"max_nodes", 3000000}}}}, 400, "params.max_nodes");
  refused({{"continue", from}, {"params", 3}}, 400, "params");
  refused({{"continue", from}, {"broken_legs", {2}}}, 400, "broken_legs");
}

TEST(HttpRuns, StepThenResumeGivesTheSamePlanAsARunToTheEnd) {
  TestServer server;
  const json params = {{"n_samp", 30}};
  const std::string id = create_run(server.port(), {{"map", small_map()}, {"method", "sliding-mcts"}, {"params", params},
                                                    {"seed", 11}, {"mode", "step"}});
  json run = get(server.port(), "/api/runs/" + id).json_body;
  EXPECT_EQ(run["status"], "paused");
  EXPECT_EQ(run["mode"], "step");
  EXPECT_EQ(run["progress"]["iterations"], 0);
  Reply r = post(server.port(), "/api/runs/" + id + "/step", {{"iterations", 17}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json_body["iterations_done"], 17);
  EXPECT_EQ(r.json_body["progress"]["iterations"], 17);
  r = post(server.port(), "/api/runs/" + id + "/step", json::object());  // default: one iteration
  EXPECT_EQ(r.json_body["iterations_done"], 18);
  r = post(server.port(), "/api/runs/" + id + "/resume", json::object());
  ASSERT_EQ(r.status, 200) << r.body;
  run = wait_run_end(server.port(), id);
  ASSERT_EQ(run["status"], "finished");
  const json expected = io::plan_to_json(make_plan(reference_request(small_map(), "sliding-mcts", params, 11)));
  EXPECT_EQ(without_timing(run["plan"]), without_timing(expected));
}

TEST(HttpRuns, DefaultsAndCapsOfTheTimeLimit) {
  TestServer server;
  json run = get(server.port(), "/api/runs/" + create_run(server.port(), {{"map", small_map()}, {"method", "tripod"}})).json_body;
  EXPECT_EQ(run["params"]["time_limit_s"], 300.0);
  EXPECT_EQ(run["seed"], 1);
  run = get(server.port(), "/api/runs/" + create_run(server.port(), {{"map", small_map()}, {"method", "tripod"},
                                                                     {"params", {{"time_limit_s", 12.5}}}}))
            .json_body;
  EXPECT_EQ(run["params"]["time_limit_s"], 12.5);
}

TEST(HttpRuns, CancelEndsARunningRunAtOnce) {
  TestServer server;
  const std::string id = create_run(server.port(), long_run());
  ASSERT_TRUE(wait_until([&] { return iterations_of(server.port(), id) > 0; }, 10s));
  const auto t0 = std::chrono::steady_clock::now();
  const Reply r = del(server.port(), "/api/runs/" + id);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ measure  ] DELETE of a running sliding-mcts run answered in %.2f ms\n", ms);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json_body["status"], "cancelled");
  const json run = get(server.port(), "/api/runs/" + id).json_body;
  EXPECT_EQ(run["status"], "cancelled");
  EXPECT_EQ(run["result"]["status"], "cancelled");
  ASSERT_TRUE(run["plan"].is_object());
  EXPECT_EQ(run["plan"]["result"]["status"], "cancelled");
  EXPECT_GE(run["plan"]["states"].size(), 1u);
  const auto n = run["progress"]["iterations"].get<std::uint64_t>();
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(iterations_of(server.port(), id), n) << "a cancelled run must not iterate";
  EXPECT_EQ(del(server.port(), "/api/runs/" + id).json_body["status"], "cancelled") << "cancel is idempotent";
}

TEST(HttpRuns, PauseHoldsStepAdvancesExactlyResumeGoesOn) {
  TestServer server;
  const std::string id = create_run(server.port(), long_run());
  ASSERT_TRUE(wait_until([&] { return iterations_of(server.port(), id) > 0; }, 10s));
  Reply r = post(server.port(), "/api/runs/" + id + "/pause", json::object());
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json_body["status"], "paused");
  const std::uint64_t held = iterations_of(server.port(), id);
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(iterations_of(server.port(), id), held) << "a paused run must not iterate";
  EXPECT_EQ(post(server.port(), "/api/runs/" + id + "/pause", json::object()).status, 200) << "pause is idempotent";
  r = post(server.port(), "/api/runs/" + id + "/step", {{"iterations", 5}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json_body["iterations_done"], held + 5);
  EXPECT_EQ(r.json_body["status"], "paused");
  r = post(server.port(), "/api/runs/" + id + "/resume", json::object());
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json_body["status"], "running");
  EXPECT_TRUE(wait_until([&] { return iterations_of(server.port(), id) > held + 5; }, 10s));
  r = post(server.port(), "/api/runs/" + id + "/step", {{"iterations", 1}});
  EXPECT_EQ(r.status, 409) << "step on a running run";
  EXPECT_EQ(r.code(), "conflict");
  EXPECT_EQ(del(server.port(), "/api/runs/" + id).status, 200);
}

TEST(HttpRuns, EndedRunsRefuseControlsButCancelIsIdempotent) {
  TestServer server;
  const std::string id = create_run(server.port(), {{"map", small_map()}, {"method", "free-gait"}});
  wait_run_end(server.port(), id);
  for (const char* what : {"step", "pause", "resume"}) {
    const Reply r = post(server.port(), "/api/runs/" + id + "/" + what, json::object());
    EXPECT_EQ(r.status, 409) << what;
    EXPECT_EQ(r.code(), "conflict") << what;
  }
  const Reply r = del(server.port(), "/api/runs/" + id);
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.json_body["status"], "finished");
}

TEST(HttpRuns, TheFifthActiveRunGets429) {
  TestServer server;
  std::vector<std::string> ids;
  for (int i = 0; i < 4; ++i) ids.push_back(create_run(server.port(), long_run("step")));
  Reply r = post(server.port(), "/api/runs", long_run("step"));
  EXPECT_EQ(r.status, 429);
  EXPECT_EQ(r.code(), "too_many_runs");
  EXPECT_EQ(get(server.port(), "/api/health").json_body["runs"], 4);
  ASSERT_EQ(del(server.port(), "/api/runs/" + ids[0]).status, 200);
  r = post(server.port(), "/api/runs", long_run("step"));
  EXPECT_EQ(r.status, 201) << r.body;
}

TEST(HttpRuns, ListGetTreeAndUnknownRuns) {
  TestServer server;
  const std::string a = create_run(server.port(), {{"map", small_map()}, {"method", "free-gait"}});
  const std::string b = create_run(server.port(), {{"map", small_map()}, {"method", "sliding-mcts"}, {"params", {{"n_samp", 20}}}});
  wait_run_end(server.port(), a);
  const json run = wait_run_end(server.port(), b);
  const json list = get(server.port(), "/api/runs").json_body;
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0]["id"], b) << "newest first";
  EXPECT_EQ(list[1]["id"], a);
  EXPECT_EQ(list[0]["method"], "sliding-mcts");
  EXPECT_EQ(list[0]["map"], "small");
  const json with_tree = get(server.port(), "/api/runs/" + b + "?tree=1").json_body;
  ASSERT_TRUE(with_tree["tree"].is_object());
  EXPECT_EQ(with_tree["tree"]["id"].size(), run["result"]["nodes"].get<std::size_t>());
  EXPECT_EQ(get(server.port(), "/api/runs/" + b + "?tree=maybe").status, 400);
  EXPECT_EQ(get(server.port(), "/api/runs/r999").status, 404);
  EXPECT_EQ(get(server.port(), "/api/runs/r999").code(), "not_found");
  EXPECT_EQ(del(server.port(), "/api/runs/nonsense").status, 404);
  EXPECT_EQ(post(server.port(), "/api/runs/r999/step", json::object()).status, 404);
}

TEST(HttpRuns, EndedRunsAreKeptBoundedAndTreesReleasedFirst) {
  http::Limits limits;
  limits.max_finished_runs = 2;
  limits.retained_tree_nodes = 1;  // every finished tree but none is released
  TestServer server(limits);
  std::vector<std::string> ids;
  for (int i = 0; i < 3; ++i) {
    ids.push_back(create_run(server.port(), {{"map", small_map()}, {"method", "fast-mcts-random"}, {"seed", i + 1}}));
    wait_run_end(server.port(), ids.back());
  }
  const json list = get(server.port(), "/api/runs").json_body;
  ASSERT_EQ(list.size(), 2u) << "only the newest two ended runs are kept in memory";
  EXPECT_EQ(list[0]["id"], ids[2]);
  EXPECT_EQ(list[1]["id"], ids[1]);
  const Reply dropped = get(server.port(), "/api/runs/" + ids[0]);
  EXPECT_EQ(dropped.status, 200) << "a run dropped from memory still opens from disk";
  EXPECT_EQ(dropped.json_body["status"], "finished");
  const json kept = get(server.port(), "/api/runs/" + ids[2] + "?tree=1").json_body;
  EXPECT_EQ(kept["status"], "finished");
  EXPECT_TRUE(kept["plan"].is_object()) << "the plan stays when the tree goes";
  EXPECT_TRUE(kept["tree"].is_null()) << "over the tree budget the tree is released";
}

TEST(HttpRuns, AnAbandonedPausedRunIsCancelledAWatchedOneIsNot) {
  http::Limits limits;
  limits.idle_ttl = std::chrono::seconds(1);
  TestServer server(limits);
  const std::string watched = create_run(server.port(), long_run("step"));
  const std::string id = create_run(server.port(), long_run("step"));
  SseReader stream(server.port(), "/api/runs/" + watched + "/events");
  ASSERT_EQ(stream.status(), 200);
  // Housekeeping runs on list requests: poll the list, never touching the runs themselves.
  EXPECT_TRUE(wait_until([&] { return get(server.port(), "/api/runs").json_body[0]["status"] == "cancelled"; }, 10s));
  EXPECT_EQ(get(server.port(), "/api/runs").json_body[1]["status"], "paused") << "a run with a stream open stays";
  EXPECT_EQ(get(server.port(), "/api/health").json_body["runs"], 1);
  EXPECT_EQ(get(server.port(), "/api/runs/" + id).json_body["result"]["status"], "cancelled");
}

TEST(HttpRuns, ImageOfAFinishedRun) {
  TestServer server;
  const std::string id = create_run(server.port(), {{"map", small_map()}, {"method", "free-gait"}});
  wait_run_end(server.port(), id);
  const Reply r = get(server.port(), "/api/runs/" + id + "/image.png?view=gait&w=320&h=200");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.header("Content-Type"), "image/png");
  EXPECT_EQ(r.body.substr(1, 3), "PNG");
  EXPECT_EQ(get(server.port(), "/api/runs/" + id + "/image.png?view=sideways").status, 400);
  EXPECT_EQ(get(server.port(), "/api/runs/" + id + "/image.png?w=5").status, 400);
  EXPECT_EQ(get(server.port(), "/api/runs/" + id + "/image.png?view=tree").status, 409) << "a gait has no tree";
  const std::string running = create_run(server.port(), long_run("step"));
  EXPECT_EQ(get(server.port(), "/api/runs/" + running + "/image.png").status, 409);
}

TEST(HttpMeta, HealthMethodsParams) {
  TestServer server;
  const json health = get(server.port(), "/api/health").json_body;
  EXPECT_EQ(health["status"], "ok");
  EXPECT_EQ(health["runs"], 0);
  EXPECT_EQ(health["streams"], 0);
  const json methods = get(server.port(), "/api/methods").json_body;
  ASSERT_EQ(methods.size(), 7u);
  EXPECT_EQ(methods[0]["name"], "tripod");
  EXPECT_EQ(methods[6]["name"], "sliding-mcts");
  EXPECT_EQ(methods[6]["search"], true);
  const json params = get(server.port(), "/api/params").json_body;
  bool found = false;
  for (const json& p : params)
    if (p["name"] == "n_samp") {
      found = true;
      EXPECT_EQ(p["default"], 500);
      EXPECT_EQ(p["integer"], true);
    }
  EXPECT_TRUE(found);
}

}  // namespace hexplan::test
