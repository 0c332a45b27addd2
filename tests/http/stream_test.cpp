// The event streams: exact events of step requests, a run-mode stream that rebuilds the
// final tree, late connects and Last-Event-ID reconnects without gap or duplicate, the
// stream cap, streams ending when the client or the server goes.
#include "http_test_util.h"

#include "io/files.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <future>
#include <map>

namespace hexplan::test {

namespace {

struct Recorder final : EventSink {
  std::vector<SearchEvent> events;
  void on_event(SearchEvent&& e) override { events.push_back(std::move(e)); }
};

json ids_of(const std::vector<std::uint32_t>& v) {
  json a = json::array();
  for (auto n : v) a.push_back(n);
  return a;
}

// What the stream must carry for one iteration's planner events (docs/api.md), reduced
// to the fields compared.
void expect_of(const SearchEvent& e, std::vector<json>& out) {
  switch (e.kind) {
    case EventKind::NodeAdded: out.push_back({{"type", "node_added"}, {"id", e.node}}); break;
    case EventKind::NodeUpdated: out.push_back({{"type", "node_updated"}, {"id", e.node}, {"visits", e.visits}}); break;
    case EventKind::Selected: out.push_back({{"type", "select"}, {"path", ids_of(e.nodes)}}); break;
    case EventKind::Expanded: out.push_back({{"type", "expand"}, {"node", e.node}, {"children", ids_of(e.nodes)}}); break;
    case EventKind::Rollout: out.push_back({{"type", "rollout"}, {"node", e.node}}); break;
    case EventKind::BackedUp: out.push_back({{"type", "backup"}, {"node", e.node}, {"path", ids_of(e.nodes)}}); break;
    case EventKind::MasterBranch: out.push_back({{"type", "master_branch"}, {"path", ids_of(e.nodes)}}); break;
    case EventKind::RootSlid: out.push_back({{"type", "root_slid"}, {"root", e.node}, {"old_root", e.parent}}); break;
    case EventKind::SearchReset: out.push_back({{"type", "search_reset"}, {"root", e.node}}); break;
    case EventKind::StepCommitted:
      out.push_back({{"type", "step_committed"}, {"index", e.step_index}});
      out.push_back({{"type", "gait_row"}, {"index", e.step_index}});
      break;
    case EventKind::Finished: break;  // the server sends `finished` after the run's progress
  }
}

// A streamed event reduced to the keys of `like`.
json project(const json& event, const json& like) {
  json out = json::object();
  for (auto it = like.begin(); it != like.end(); ++it) out[it.key()] = event.contains(it.key()) ? event[it.key()] : json();
  return out;
}

PlanRequest request_for(const json& map, const std::string& method, const json& params, std::uint64_t seed) {
  PlanRequest rq;
  rq.map = io::map_from_json(map, "map");
  rq.robot = io::load_robot("elspider");
  rq.method = *method_from_name(method);
  rq.params = io::params_from_json(params, preset_params(kDefaultPreset));
  rq.params.time_limit_s = 300;
  rq.seed = seed;
  return rq;
}

bool is_type(const json& e, const char* type) { return e.value("type", "") == type; }

json long_run() { return {{"map", "flat"}, {"method", "sliding-mcts"}, {"params", {{"n_samp", 5000}}}}; }

std::uint64_t seq_of(const json& e) { return e.value("seq", std::uint64_t{0}); }

void expect_contiguous(const std::vector<json>& events, std::uint64_t after) {
  for (const json& e : events) {
    ASSERT_EQ(seq_of(e), after + 1) << "gap or duplicate at " << e.dump().substr(0, 200);
    after = seq_of(e);
  }
}

}  // namespace

// n iterations of a step request give exactly the events of n iterations of the planner,
// each followed by an `iteration` event, then one `progress`.
class HttpStepStream : public ::testing::TestWithParam<const char*> {};

TEST_P(HttpStepStream, StepRequestsStreamExactlyTheirIterations) {
  const std::string method = GetParam();
  const json params = {{"n_samp", 6}, {"n_iter", 5}};
  TestServer server;
  const std::string id = create_run(server.port(), {{"map", small_map()}, {"method", method}, {"params", params},
                                                    {"seed", 5}, {"mode", "step"}});
  SseReader stream(server.port(), "/api/runs/" + id + "/events");
  ASSERT_EQ(stream.status(), 200);
  EXPECT_NE(stream.head().find("Content-Type: text/event-stream"), std::string::npos);
  const std::vector<json> first = stream.events_until([](const json&) { return true; });
  ASSERT_EQ(first.size(), 1u);
  const json& snapshot = first[0];
  ASSERT_TRUE(is_type(snapshot, "snapshot"));
  EXPECT_EQ(snapshot["run"]["status"], "paused");
  EXPECT_EQ(snapshot["states"].size(), 1u);
  std::uint64_t last = seq_of(snapshot);

  // The same run, in-process, records what each iteration emits.
  Recorder rec;
  PlanRun reference(request_for(small_map(), method, params, 5), &rec);
  EXPECT_EQ(snapshot["nodes"].size(), reference.tree_records().size());
  rec.events.clear();
  std::uint64_t done = 0;
  for (int n : {5, 12}) {
    if (reference.finished()) {  // the run ended within the first request: no more steps
      EXPECT_EQ(post(server.port(), "/api/runs/" + id + "/step", {{"iterations", n}}).status, 409);
      break;
    }
    std::vector<json> expected;
    int expected_iterations = 0;
    for (int i = 0; i < n && !reference.finished(); ++i, ++expected_iterations) {
      reference.iterate();
      for (const SearchEvent& e : rec.events) expect_of(e, expected);
      rec.events.clear();
      expected.push_back({{"type", "iteration"}, {"iteration", ++done}});
    }
    expected.push_back({{"type", "progress"}});
    const Reply r = post(server.port(), "/api/runs/" + id + "/step", {{"iterations", n}});
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.json_body["iterations_done"], done);
    const std::vector<json> got = stream.events_until([](const json& e) { return is_type(e, "progress"); });
    expect_contiguous(got, last);
    last = seq_of(got.back());
    ASSERT_EQ(got.size(), expected.size()) << method << ": step " << n;
    int iterations = 0;
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(project(got[k], expected[k]), expected[k]) << "event " << k;
      iterations += is_type(got[k], "iteration") ? 1 : 0;
    }
    EXPECT_EQ(iterations, expected_iterations) << "one iteration event per iteration";
    if (!reference.finished()) {
      EXPECT_EQ(expected_iterations, n) << "a run that goes on does all n iterations";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, HttpStepStream, ::testing::Values("sliding-mcts", "mcts", "fast-mcts-random", "free-gait"),
                         [](const ::testing::TestParamInfo<const char*>& param) {
                           std::string n = param.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(HttpStream, RunModeStreamRebuildsTheFinalTree) {
  TestServer server;
  const std::string id = create_run(server.port(), {{"map", "random-300"}, {"method", "sliding-mcts"},
                                                    {"params", {{"n_samp", 60}}}, {"seed", 2}});
  SseReader stream(server.port(), "/api/runs/" + id + "/events");
  ASSERT_EQ(stream.status(), 200);
  const std::vector<json> events = stream.events_until([](const json& e) { return is_type(e, "finished"); }, 60s);
  ASSERT_FALSE(events.empty());
  ASSERT_TRUE(is_type(events[0], "snapshot"));
  expect_contiguous(std::vector<json>(events.begin() + 1, events.end()), seq_of(events[0]));
  EXPECT_TRUE(stream.ended()) << "the server ends the stream after `finished`";

  std::map<std::uint32_t, std::pair<std::uint32_t, double>> tree;  // id -> visits, value
  for (const json& n : events[0]["nodes"]) tree[n["id"]] = {n["visits"], n["value"]};
  // The snapshot may already hold committed steps; the live ones follow on.
  int steps = static_cast<int>(events[0]["states"].size()) - 1;
  int rows = static_cast<int>(events[0]["gait"].size());
  EXPECT_EQ(rows, steps);
  std::vector<json> streamed_rows;  // the gait rows as the stream gave them, transition k at k-1
  for (const json& r : events[0]["gait"]) streamed_rows.push_back(r["legs"]);
  for (std::size_t k = 1; k < events.size(); ++k) {
    const json& e = events[k];
    const std::string type = e["type"];
    EXPECT_TRUE(type != "select" && type != "expand" && type != "rollout" && type != "backup" && type != "iteration")
        << "run mode streams no iteration phases, got " << type;
    if (type == "node_added") {
      const std::uint32_t nid = e["id"];
      EXPECT_EQ(tree.count(nid), 0u) << "node " << nid << " added twice";
      EXPECT_EQ(nid, tree.size()) << "node ids come in order";
      tree[nid] = {e["visits"], e["value"]};
    } else if (type == "node_updated") {
      ASSERT_EQ(tree.count(e["id"].get<std::uint32_t>()), 1u);
      tree[e["id"]] = {e["visits"], e["value"]};
    } else if (type == "step_committed") {
      EXPECT_EQ(e["index"], ++steps);
      EXPECT_TRUE(e["state"].is_object());
    } else if (type == "gait_row") {
      EXPECT_EQ(e["index"], ++rows);
      EXPECT_EQ(e["legs"].size(), 6u);
      streamed_rows.push_back(e["legs"]);
    }
  }
  const json run = get(server.port(), "/api/runs/" + id + "?tree=1").json_body;
  EXPECT_EQ(events.back()["status"], "finished");
  EXPECT_EQ(events.back()["result"], run["result"]);
  EXPECT_EQ(steps, run["result"]["steps"]);
  EXPECT_EQ(rows, steps);
  // The stream's gait rows are the plan's (both from plan/gait_chart), and the snapshot's
  // swing profile is the plan's.
  EXPECT_EQ(json(streamed_rows), run["plan"]["gait"]);
  EXPECT_EQ(events[0]["swing_profile"], run["plan"]["swing_profile"]);
  const json& final_tree = run["tree"];
  ASSERT_EQ(tree.size(), final_tree["id"].size());
  for (std::size_t i = 0; i < final_tree["id"].size(); ++i) {
    const auto& [visits, value] = tree[final_tree["id"][i].get<std::uint32_t>()];
    EXPECT_EQ(visits, final_tree["visits"][i]) << "node " << i;
    EXPECT_EQ(value, final_tree["value"][i].get<double>()) << "node " << i;
  }
  // A reconnect at the end has nothing to get: 204 tells an EventSource to stop.
  SseReader again(server.port(), "/api/runs/" + id + "/events", std::to_string(seq_of(events.back())));
  EXPECT_EQ(again.status(), 204);
  // A late connect to the ended run: a snapshot of the end, then the stream ends.
  SseReader late(server.port(), "/api/runs/" + id + "/events");
  const std::vector<json> snap = late.events_until([](const json&) { return true; });
  ASSERT_EQ(snap.size(), 1u);
  EXPECT_EQ(snap[0]["run"]["status"], "finished");
  EXPECT_EQ(seq_of(snap[0]), seq_of(events.back()));
  EXPECT_EQ(snap[0]["nodes"].size(), tree.size());
  EXPECT_EQ(snap[0]["gait"].size(), static_cast<std::size_t>(steps));
  EXPECT_TRUE(late.ended());
}

// The summary holds the final plan before any stream sees `finished`: a client that asks
// for the plan on that event gets it at once (the browser loads the plan then). Twenty
// step-mode runs (so the stream is open before the end), each summary asked for the moment
// its `finished` arrives: the window was between two statements, so this is a stress loop.
TEST(HttpStream, ThePlanIsInTheSummaryWhenFinishedIsStreamed) {
  TestServer server;
  for (int seed = 1; seed <= 20; ++seed) {
    const std::string id =
        create_run(server.port(), {{"map", small_map()}, {"method", "tripod"}, {"seed", seed}, {"mode", "step"}});
    SseReader stream(server.port(), "/api/runs/" + id + "/events");
    ASSERT_EQ(stream.status(), 200);
    ASSERT_TRUE(is_type(stream.events_until([](const json&) { return true; }).at(0), "snapshot"));
    // The small map's goal is 1.2 m ahead: the tripod gets there in a few transitions, far
    // fewer than 100 iterations (one transition each).
    ASSERT_EQ(post(server.port(), "/api/runs/" + id + "/step", {{"iterations", 100}}).status, 200);
    const std::vector<json> events = stream.events_until([](const json& e) { return is_type(e, "finished"); }, 30s);
    const json run = get(server.port(), "/api/runs/" + id).json_body;
    EXPECT_EQ(run["status"], "finished") << "seed " << seed;
    EXPECT_TRUE(run.contains("plan") && run["plan"].is_object()) << "seed " << seed;
    EXPECT_EQ(run["result"], events.back()["result"]) << "seed " << seed;
  }
}

TEST(HttpStream, LateConnectAndLastEventIdReconnectHaveNoGapNoDuplicate) {
  TestServer server;
  const std::string id = create_run(server.port(), long_run());
  ASSERT_TRUE(wait_until([&] { return get(server.port(), "/api/runs/" + id).json_body["progress"]["nodes"] > 50; }, 20s));
  std::uint64_t last = 0;
  {
    SseReader a(server.port(), "/api/runs/" + id + "/events");
    const std::vector<json> snap = a.events_until([](const json&) { return true; });
    ASSERT_TRUE(is_type(snap[0], "snapshot"));
    const std::size_t nodes = snap[0]["nodes"].size();
    EXPECT_GT(nodes, 50u);
    std::size_t next_node = nodes;
    const std::vector<json> live = a.events_until([&](const json& e) { return is_type(e, "node_added") && e["id"] >= nodes + 20; });
    expect_contiguous(live, seq_of(snap[0]));
    for (const json& e : live)
      if (is_type(e, "node_added")) {
        EXPECT_EQ(e["id"], next_node++) << "the first live node follows the snapshot's";
      }
    last = seq_of(live.back());
  }  // hang up
  SseReader b(server.port(), "/api/runs/" + id + "/events", std::to_string(last));
  ASSERT_EQ(b.status(), 200);
  const std::vector<json> resumed = b.events_until([&](const json& e) { return seq_of(e) >= last + 50; });
  EXPECT_FALSE(is_type(resumed[0], "snapshot")) << "the log still holds what follows: no snapshot";
  expect_contiguous(resumed, last);

  for (const std::string bad : {"garbage", "99999999999"}) {
    SseReader c(server.port(), "/api/runs/" + id + "/events", bad);
    const std::vector<json> e = c.events_until([](const json&) { return true; });
    EXPECT_TRUE(is_type(e[0], "snapshot")) << "Last-Event-ID " << bad;
  }
  ASSERT_EQ(del(server.port(), "/api/runs/" + id).status, 200);
  const std::vector<json> tail = b.events_until([](const json& e) { return is_type(e, "finished"); });
  expect_contiguous(tail, seq_of(resumed.back()));
  EXPECT_EQ(tail.back()["status"], "cancelled");
  EXPECT_TRUE(b.ended());
}

TEST(HttpStream, AReconnectTheLogNoLongerCoversGetsAFreshSnapshot) {
  http::Limits limits;
  limits.log_events = 20;
  TestServer server(limits);
  const std::string id = create_run(server.port(), {{"map", small_map()}, {"method", "sliding-mcts"}, {"mode", "step"}});
  std::uint64_t seen = 0;
  {
    SseReader a(server.port(), "/api/runs/" + id + "/events");
    seen = seq_of(a.events_until([](const json&) { return true; })[0]);
  }
  ASSERT_EQ(post(server.port(), "/api/runs/" + id + "/step", {{"iterations", 10}}).status, 200);
  SseReader b(server.port(), "/api/runs/" + id + "/events", std::to_string(seen));
  const std::vector<json> e = b.events_until([](const json&) { return true; });
  ASSERT_TRUE(is_type(e[0], "snapshot"));
  EXPECT_GT(seq_of(e[0]), seen + 20);
  EXPECT_EQ(e[0]["run"]["progress"]["iterations"], 10);
}

TEST(HttpStream, StreamCapAnswers503AtOnceAndFreesSlotsWhenClientsLeave) {
  TestServer server;
  const std::string id = create_run(server.port(), {{"map", small_map()}, {"method", "sliding-mcts"}, {"mode", "step"}});
  std::vector<std::unique_ptr<SseReader>> streams;
  for (int i = 0; i < 28; ++i) {
    streams.push_back(std::make_unique<SseReader>(server.port(), "/api/runs/" + id + "/events"));
    ASSERT_EQ(streams.back()->status(), 200) << "stream " << i + 1;
  }
  EXPECT_EQ(get(server.port(), "/api/health").json_body["streams"], 28) << "the API still answers";
  SseReader refused(server.port(), "/api/runs/" + id + "/events");
  EXPECT_EQ(refused.status(), 503);
  EXPECT_NE(refused.body().find("too_many_streams"), std::string::npos) << refused.body();
  // Every open stream still works: a step reaches all of them, as its `progress` event or,
  // for a stream whose writer first ran after the step (on a loaded machine it may), in the
  // snapshot it starts with (a stream sends what follows its snapshot: one run under load
  // waited 30 s for a `progress` event that its snapshot already held).
  ASSERT_EQ(post(server.port(), "/api/runs/" + id + "/step", {{"iterations", 2}}).status, 200);
  const auto saw_step = [](const json& e) {
    return is_type(e, "progress") ||
           (is_type(e, "snapshot") && e.value(json::json_pointer("/run/progress/iterations"), 0) == 2);
  };
  for (auto& s : streams) s->events_until(saw_step);
  for (int i = 0; i < 5; ++i) streams[static_cast<std::size_t>(i)]->hang_up();
  EXPECT_TRUE(wait_until([&] { return get(server.port(), "/api/health").json_body["streams"] == 23; }, 10s))
      << "streams end when their client goes away";
  SseReader again(server.port(), "/api/runs/" + id + "/events");
  EXPECT_EQ(again.status(), 200);
  EXPECT_EQ(get(server.port(), "/api/runs/r999/events").status, 404);
}

TEST(HttpStream, StopEndsOpenStreamsAndReturns) {
  auto server = std::make_unique<TestServer>();
  const std::string id = create_run(server->port(), long_run());
  std::vector<std::unique_ptr<SseReader>> streams;
  for (int i = 0; i < 10; ++i) {
    streams.push_back(std::make_unique<SseReader>(server->port(), "/api/runs/" + id + "/events"));
    ASSERT_EQ(streams.back()->status(), 200);
    streams.back()->events_until([](const json&) { return true; });
  }
  auto stopped = std::async(std::launch::async, [&] { server->stop(); });
  ASSERT_EQ(stopped.wait_for(10s), std::future_status::ready) << "stop did not return";
  std::printf("[ measure  ] stop with 10 streams open and a run going: %.3f s\n", server->stop_seconds());
  for (auto& s : streams) EXPECT_TRUE(s->ended());
}

// The real binary: SIGTERM and SIGINT stop it, with streams open.
class HttpServeSignal : public ::testing::TestWithParam<int> {};

TEST_P(HttpServeSignal, StopsWithStreamsOpen) {
  const std::filesystem::path maps = std::filesystem::temp_directory_path() / ("hexplan-serve-" + std::to_string(::getpid()));
  int port = 0;
  const pid_t pid = start_serve(maps, port);
  ASSERT_GT(pid, 0);
  ASSERT_GT(port, 0) << "serve printed no URL";
  const std::string id = create_run(port, long_run());
  std::vector<std::unique_ptr<SseReader>> streams;
  for (int i = 0; i < 5; ++i) streams.push_back(std::make_unique<SseReader>(port, "/api/runs/" + id + "/events"));
  for (auto& s : streams) ASSERT_EQ(s->status(), 200);
  const auto t0 = std::chrono::steady_clock::now();
  ::kill(pid, GetParam());
  int status = 0;
  const bool exited = wait_until([&] { return ::waitpid(pid, &status, WNOHANG) == pid; }, 10s);
  if (!exited) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
  }
  ASSERT_TRUE(exited) << "serve did not stop";
  std::printf("[ measure  ] %s with 5 streams open: exited after %.3f s\n", GetParam() == SIGINT ? "SIGINT" : "SIGTERM",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  for (auto& s : streams) EXPECT_TRUE(s->ended());
  std::error_code ec;
  std::filesystem::remove_all(maps, ec);
}

INSTANTIATE_TEST_SUITE_P(Signals, HttpServeSignal, ::testing::Values(SIGTERM, SIGINT),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return std::string(param.param == SIGINT ? "SIGINT" : "SIGTERM");
                         });

}  // namespace hexplan::test
