// The server under attack and under load (issue 13): the run state machine under racing
// controls, cancels that outlast the wait, slow clients, oversized bodies, foreign origins,
// unguessable ids. Races are made to happen in a chosen order with Limits::test_hook, or
// repeated in a bounded loop that hit them every time on the old code; every wait is
// bounded and no assertion depends on timing beyond "it did not hang".
#include "http_test_util.h"

#include <set>

#include <future>

namespace hexplan::test {

namespace {

json long_run(const std::string& mode = "run") {
  // Sliding-MCTS on flat ground with many samples: tens of seconds, far longer than a test.
  return {{"map", "flat"}, {"method", "sliding-mcts"}, {"params", {{"n_samp", 5000}}}, {"seed", 1}, {"mode", mode}};
}

std::string control(const std::string& id, const std::string& what) {
  return "POST /api/runs/" + id + "/" + what +
         " HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: 2\r\n\r\n{}";
}

}  // namespace

// Item 1: resume then pause, pipelined on one connection, 25 times. The old worker slept
// through the second pause without saying so: pause then waited 2 s and answered 200
// "running", step got 409 and the run never iterated again.
TEST(HttpHardening, ResumeThenPausePipelinedNeverWedgesTheRun) {
  TestServer server;
  const std::string id = create_run(server.port(), long_run("step"));
  for (int round = 0; round < 25; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    const auto replies = pipelined(server.port(), control(id, "resume") + control(id, "pause"), 2, 10s);
    ASSERT_EQ(replies.size(), 2u);
    ASSERT_EQ(replies[0].status, 200) << replies[0].body;
    ASSERT_EQ(replies[1].status, 200) << replies[1].body;
    ASSERT_EQ(replies[1].json_body["status"], "paused") << "pause answered before the run paused";
    const std::uint64_t held = get(server.port(), "/api/runs/" + id).json_body["progress"]["iterations"];
    const Reply step = post(server.port(), "/api/runs/" + id + "/step", {{"iterations", 2}});
    ASSERT_EQ(step.status, 200) << step.body;
    ASSERT_EQ(step.json_body["iterations_done"], held + 2) << "a paused run steps exactly";
  }
  const Reply r = post(server.port(), "/api/runs/" + id + "/resume", json::object());
  ASSERT_EQ(r.status, 200);
  const std::uint64_t at = get(server.port(), "/api/runs/" + id).json_body["progress"]["iterations"];
  EXPECT_TRUE(wait_until([&] { return get(server.port(), "/api/runs/" + id).json_body["progress"]["iterations"] > at; }, 10s))
      << "a resumed run iterates again";
  EXPECT_EQ(del(server.port(), "/api/runs/" + id).json_body["status"], "cancelled");
}

// Item 1, in a fixed order: the pause arrives after resume() has set the run running and
// before the parked worker is woken (the hook runs in that gap and sends the pause).
TEST(HttpHardening, APauseBeforeTheWorkerWakesFromTheLastOneStillPauses) {
  http::Limits limits;
  std::atomic<int> port{0};
  std::atomic<bool> armed{false};
  std::promise<Reply> paused;
  limits.test_hook = [&](const std::string& id, const char* point) {
    if (std::string(point) != "resumed" || !armed.exchange(false)) return;
    paused.set_value(post(port, "/api/runs/" + id + "/pause", json::object()));
  };
  TestServer server(limits);
  port = server.port();
  const std::string id = create_run(server.port(), long_run("step"));
  ASSERT_EQ(post(server.port(), "/api/runs/" + id + "/resume", json::object()).status, 200);
  ASSERT_TRUE(wait_until([&] { return get(server.port(), "/api/runs/" + id).json_body["progress"]["iterations"] > 0; }, 10s));
  ASSERT_EQ(post(server.port(), "/api/runs/" + id + "/pause", json::object()).json_body["status"], "paused");
  armed = true;  // the next resume sends a pause from inside the gap
  ASSERT_EQ(post(server.port(), "/api/runs/" + id + "/resume", json::object()).status, 200);
  auto f = paused.get_future();
  ASSERT_EQ(f.wait_for(10s), std::future_status::ready);
  const Reply p = f.get();
  EXPECT_EQ(p.status, 200) << p.body;
  EXPECT_EQ(p.json_body["status"], "paused");
  EXPECT_EQ(get(server.port(), "/api/runs/" + id).json_body["status"], "paused");
  EXPECT_EQ(post(server.port(), "/api/runs/" + id + "/step", {{"iterations", 1}}).status, 200);
}

// Item 6: the cancel comes while the iteration that ends the run is going, and that
// iteration outlasts the wait: DELETE answers 202, and the run must end cancelled.
TEST(HttpHardening, ACancelAnsweredAcceptedAlwaysEndsTheRunCancelled) {
  http::Limits limits;
  limits.control_wait = 100ms;
  std::atomic<int> port{0};
  std::promise<Reply> cancelled;
  limits.test_hook = [&](const std::string& id, const char* point) {
    // On the worker, after the last iteration, before the run is marked ended: the DELETE
    // waits 100 ms for an end that cannot come while this hook runs, so it answers 202.
    if (std::string(point) == "last_iteration") cancelled.set_value(del(port, "/api/runs/" + id));
  };
  TestServer server(limits);
  port = server.port();
  const std::string id =
      create_run(server.port(), {{"map", small_map()}, {"method", "sliding-mcts"}, {"params", {{"n_samp", 30}}}});
  auto f = cancelled.get_future();
  ASSERT_EQ(f.wait_for(30s), std::future_status::ready);
  const Reply d = f.get();
  ASSERT_EQ(d.status, 202) << d.body;
  EXPECT_EQ(d.json_body["cancel_pending"], true);
  const json run = wait_run_end(server.port(), id);
  EXPECT_EQ(run["status"], "cancelled");
  EXPECT_EQ(run["result"]["status"], "cancelled");
  EXPECT_EQ(run["plan"]["result"]["status"], "cancelled");
}

// A pause that outlasts the wait answers 202 "pause_pending", never 200 "running"; the run
// pauses at the iteration's end. A resume meanwhile withdraws the pause.
TEST(HttpHardening, APauseThatOutlastsTheWaitIs202AndStillPauses) {
  http::Limits limits;
  limits.control_wait = 0ms;  // every pause of a running run outlasts the wait
  TestServer server(limits);
  const std::string id = create_run(server.port(), long_run());
  ASSERT_TRUE(wait_until([&] { return get(server.port(), "/api/runs/" + id).json_body["progress"]["iterations"] > 0; }, 10s));
  Reply r = post(server.port(), "/api/runs/" + id + "/pause", json::object());
  if (r.status == 202) {
    EXPECT_EQ(r.json_body["pause_pending"], true);
    EXPECT_EQ(r.json_body["status"], "running");
  } else {
    EXPECT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.json_body["status"], "paused");
  }
  EXPECT_TRUE(wait_until([&] { return get(server.port(), "/api/runs/" + id).json_body["status"] == "paused"; }, 10s));
  EXPECT_EQ(post(server.port(), "/api/runs/" + id + "/pause", json::object()).status, 200) << "already paused";
  EXPECT_EQ(post(server.port(), "/api/runs/" + id + "/step", {{"iterations", 1}}).status, 200);
  EXPECT_EQ(post(server.port(), "/api/runs/" + id + "/resume", json::object()).json_body["status"], "running");
}

// Item 1's other half: four wedged runs held every slot. The controls in any order leave
// the count of active runs right, and cancelling frees the slot at once.
TEST(HttpHardening, RacingControlsOnFourRunsKeepTheSlotsConsistent) {
  TestServer server;
  std::vector<std::string> ids;
  for (int i = 0; i < 4; ++i) ids.push_back(create_run(server.port(), long_run("step")));
  std::vector<std::thread> drivers;
  std::atomic<int> bad{0};
  for (const std::string& id : ids)
    drivers.emplace_back([&, id] {
      for (int k = 0; k < 10; ++k) {
        const auto replies = pipelined(server.port(), control(id, "resume") + control(id, "pause") +
                                                          control(id, "resume") + control(id, "pause"), 4, 10s);
        if (replies.size() != 4 || replies[3].json_body.value("status", "") != "paused") ++bad;
      }
    });
  for (auto& t : drivers) t.join();
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(get(server.port(), "/api/health").json_body["runs"], 4);
  for (const std::string& id : ids) EXPECT_EQ(del(server.port(), "/api/runs/" + id).status, 200);
  EXPECT_EQ(get(server.port(), "/api/health").json_body["runs"], 0);
  EXPECT_EQ(post(server.port(), "/api/runs", long_run("step")).status, 201);
}

// Item 8: a page of another origin cannot drive the API, even with an empty body (which
// needs no Content-Type, so a browser sends it without a preflight).
TEST(HttpHardening, AForeignOriginIsRefusedEvenWithAnEmptyBody) {
  TestServer server;
  const std::string id = create_run(server.port(), long_run("step"));
  const auto with_origin = [&](const std::string& method, const std::string& path, const std::string& origin) {
    return raw_request(server.port(), method + " " + path + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(server.port()) +
                                          "\r\nOrigin: " + origin + "\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
  };
  for (const char* route : {"step", "pause", "resume"}) {
    SCOPED_TRACE(route);
    const RawReply r = with_origin("POST", "/api/runs/" + id + "/" + route, "http://evil.example");
    EXPECT_EQ(r.status(), 403);
    EXPECT_NE(r.bytes.find("forbidden_origin"), std::string::npos);
  }
  EXPECT_EQ(with_origin("POST", "/api/maps/random", "http://evil.example").status(), 403);
  EXPECT_EQ(with_origin("DELETE", "/api/runs/" + id, "null").status(), 403);
  EXPECT_EQ(with_origin("GET", "/api/runs/" + id + "?tree=1", "http://evil.example").status(), 403);
  EXPECT_EQ(with_origin("POST", "/api/runs/" + id + "/step", "http://127.0.0.1:1").status(), 403) << "another port is another origin";
  const json run = get(server.port(), "/api/runs/" + id).json_body;
  EXPECT_EQ(run["status"], "paused") << "no refused request changed the run";
  EXPECT_EQ(run["progress"]["iterations"], 0);
  // The server's own page (Origin = the Host it was reached at) and clients without an
  // Origin are answered.
  const RawReply own = with_origin("POST", "/api/runs/" + id + "/step", "http://127.0.0.1:" + std::to_string(server.port()));
  EXPECT_EQ(own.status(), 200) << own.bytes;
  EXPECT_EQ(get(server.port(), "/api/runs/" + id).json_body["progress"]["iterations"], 1);
  EXPECT_EQ(with_origin("GET", "/", "http://evil.example").status(), 200) << "static files are not the API";
}

// Item 8: run ids are random, not r1, r2, ...
TEST(HttpHardening, RunIdsAreUnguessable) {
  TestServer server;
  std::set<std::string> ids;
  for (int i = 0; i < 3; ++i) {
    const std::string id = create_run(server.port(), {{"map", small_map()}, {"method", "tripod"}});
    EXPECT_EQ(id.size(), 17u) << id;
    EXPECT_EQ(id[0], 'r');
    EXPECT_EQ(id.find_first_not_of("0123456789abcdef", 1), std::string::npos) << id;
    ids.insert(id);
    wait_run_end(server.port(), id);
  }
  EXPECT_EQ(ids.size(), 3u);
  EXPECT_EQ(ids.count("r1"), 0u);
  EXPECT_EQ(get(server.port(), "/api/runs/r1").status, 404);
}

}  // namespace hexplan::test
