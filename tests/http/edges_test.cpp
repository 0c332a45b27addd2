// Issue 13, items 9 and 10: map fields, ranges, idle streams, corrupt saved files, NUL in
// messages, deleting maps, the maps index and compact saved files.
#include "http_test_util.h"

#include "io/files.h"

#include <sys/stat.h>

#include <fstream>
#include <future>

namespace hexplan::test {

namespace fs = std::filesystem;

namespace {

std::string request_close(const std::string& head) { return head + "Host: 127.0.0.1\r\nConnection: close\r\n\r\n"; }

std::string body_of(const RawReply& r) {
  const auto p = r.bytes.find("\r\n\r\n");
  return p == std::string::npos ? std::string() : r.bytes.substr(p + 4);
}

std::string header_of(const RawReply& r, const std::string& name) {
  const std::string head = r.bytes.substr(0, r.bytes.find("\r\n\r\n") + 2);
  const auto p = head.find("\r\n" + name + ": ");
  if (p == std::string::npos) return {};
  const auto start = p + 4 + name.size();
  return head.substr(start, head.find("\r\n", start) - start);
}

// A map with `n` explicit points on a line (each point is its own foothold).
json points_map(int n, const std::string& description) {
  json m = small_map();
  m["description"] = description;
  m["points"] = json::array();
  for (int i = 0; i < n; ++i) m["points"].push_back({0.001 * i, 0.5});
  return m;
}

// A server process on the maps folder `maps`, for the length of `body(port)`.
void serve_on(const fs::path& maps, const std::function<void(int)>& body) {
  http::ServerConfig cfg;
  cfg.port = 0;
  cfg.maps_dir = maps;
  cfg.web_dir = maps;  // no front end needed
  http::Server server(cfg);
  const int port = server.bind();
  std::thread t([&] { server.run(); });
  body(port);
  server.stop();
  t.join();
}

}  // namespace

// docs/api.md: every object's field names are checked, the map's included. A typo must
// not replace a saved map with an empty one.
TEST(HttpEdges, UnknownFieldsInsideAMapAreRejected) {
  TestServer server;
  ASSERT_EQ(put(server.port(), "/api/maps/mine", small_map()).status, 201);
  Reply r = put(server.port(), "/api/maps/mine", {{"x", 1}});
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(r.field(), "map.x");
  json m = small_map();
  m["goal"]["z"] = 1;
  EXPECT_EQ(put(server.port(), "/api/maps/mine", m).field(), "map.goal.z");
  m = small_map();
  m["regions"][0]["radius"] = 1;  // a rect has no radius
  EXPECT_EQ(put(server.port(), "/api/maps/mine", m).field(), "map.regions[0].radius");
  m = small_map();
  m["bounds"]["zmax"] = 1;
  EXPECT_EQ(post(server.port(), "/api/runs", {{"map", m}, {"method", "tripod"}}).field(), "map.bounds.zmax");
  const json kept = get(server.port(), "/api/maps/mine").json_body;
  EXPECT_EQ(kept["regions"].size(), 1u) << "the saved map is unchanged";
}

// Ranges on static files: one range is 206; two ranges (in one header or two headers) and
// a range past the end are 416 with the whole JSON error and `Content-Range: bytes */size`.
TEST(HttpEdges, RangeEdgeCases) {
  TestServer server;
  const std::string file = "export const answer = 42;\n";  // web/app.js, 26 bytes
  RawReply r = raw_request(server.port(), request_close("GET /app.js HTTP/1.1\r\nRange: bytes=7-11\r\n"));
  EXPECT_EQ(r.status(), 206);
  EXPECT_EQ(body_of(r), file.substr(7, 5));
  EXPECT_EQ(header_of(r, "Content-Range"), "bytes 7-11/26");
  r = raw_request(server.port(), request_close("GET /app.js HTTP/1.1\r\nRange: bytes=-3\r\n"));
  EXPECT_EQ(r.status(), 206);
  EXPECT_EQ(body_of(r), file.substr(23));
  EXPECT_EQ(header_of(r, "Content-Range"), "bytes 23-25/26");
  for (const std::string& range : {std::string("Range: bytes=0-1,3-4\r\n"), std::string("Range: bytes=0-1\r\nRange: bytes=3-4\r\n"),
                                   std::string("Range: bytes=26-\r\n"), std::string("Range: bytes=100-200\r\n")}) {
    SCOPED_TRACE(range);
    r = raw_request(server.port(), request_close("GET /app.js HTTP/1.1\r\n" + range));
    EXPECT_EQ(r.status(), 416);
    EXPECT_EQ(header_of(r, "Content-Range"), "bytes */26");
    const json err = json::parse(body_of(r), nullptr, false);
    ASSERT_TRUE(err.is_object()) << "the whole error body: " << body_of(r);
    EXPECT_EQ(err["error"]["code"], "range_not_satisfiable");
  }
  // A range past the end of a file is clamped to it.
  r = raw_request(server.port(), request_close("GET /app.js HTTP/1.1\r\nRange: bytes=20-1000\r\n"));
  EXPECT_EQ(r.status(), 206);
  EXPECT_EQ(header_of(r, "Content-Range"), "bytes 20-25/26");
  // A Range on the API is 416, its error body whole.
  r = raw_request(server.port(), request_close("GET /api/health HTTP/1.1\r\nRange: bytes=0-1\r\n"));
  EXPECT_EQ(r.status(), 416);
  EXPECT_TRUE(json::parse(body_of(r), nullptr, false).is_object()) << body_of(r);
}

// A client that opens streams on a paused run and never reads them loses the slots once
// the streams have been idle for Limits::stream_idle.
TEST(HttpEdges, IdleStreamsOnAPausedRunGiveUpTheirSlots) {
  http::Limits limits;
  limits.max_streams = 4;
  limits.stream_idle = 500ms;
  TestServer server(limits);
  const std::string id = create_run(server.port(), {{"map", "flat"}, {"method", "sliding-mcts"}, {"mode", "step"}});
  std::vector<std::unique_ptr<SseReader>> idle;
  for (int i = 0; i < 4; ++i) {
    idle.push_back(std::make_unique<SseReader>(server.port(), "/api/runs/" + id + "/events"));
    ASSERT_EQ(idle.back()->status(), 200);
  }
  SseReader refused(server.port(), "/api/runs/" + id + "/events");
  EXPECT_EQ(refused.status(), 503);
  EXPECT_TRUE(wait_until([&] { return get(server.port(), "/api/health").json_body["streams"] == 0; }, 10s))
      << "idle streams still hold their slots";
  for (auto& s : idle) EXPECT_TRUE(s->ended());
  SseReader fresh(server.port(), "/api/runs/" + id + "/events");
  EXPECT_EQ(fresh.status(), 200);
}

// A saved map whose file is corrupt is the server's problem (500 corrupt_map, naming the
// map), not a 400 blaming the client's request.
TEST(HttpEdges, ACorruptSavedMapIsAServerError) {
  TestServer server;
  ASSERT_EQ(put(server.port(), "/api/maps/broken", small_map()).status, 201);
  std::ofstream(server.maps_dir() / "broken.json", std::ios::trunc) << "{\"format\": \"hexplan.map/1\", \"resolution\": ";
  Reply r = get(server.port(), "/api/maps/broken");
  EXPECT_EQ(r.status, 500);
  EXPECT_EQ(r.code(), "corrupt_map");
  EXPECT_NE(r.json_body["error"]["message"].get<std::string>().find("\"broken\""), std::string::npos);
  r = post(server.port(), "/api/runs", {{"map", "broken"}, {"method", "tripod"}});
  EXPECT_EQ(r.status, 500);
  EXPECT_EQ(r.code(), "corrupt_map");
  EXPECT_EQ(del(server.port(), "/api/maps/broken").status, 200) << "a corrupt map can be deleted";
}

// Messages are whole even when what they quote holds a NUL.
TEST(HttpEdges, MessagesAreNotCutAtANul) {
  TestServer server;
  const std::string method = std::string("tri") + '\0' + "pod-after-nul";
  Reply r = post(server.port(), "/api/runs", {{"map", small_map()}, {"method", method}});
  EXPECT_EQ(r.status, 400);
  const std::string message = r.json_body["error"]["message"];
  EXPECT_NE(message.find("pod-after-nul"), std::string::npos) << message;
  EXPECT_NE(message.find("one of: tripod"), std::string::npos) << message;
  r = post(server.port(), "/api/runs", {{"map", small_map()}, {"method", "tripod"}, {"params", {{std::string("n_s") + '\0' + "amp", 1}}}});
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(r.json_body["error"]["message"].get<std::string>().find("amp"), std::string::npos) << r.body;
}

// DELETE /api/maps/{name}: the 1,000-map cap can be worked with.
TEST(HttpEdges, SavedMapsCanBeDeleted) {
  http::Limits limits;
  limits.max_user_maps = 2;
  TestServer server(limits);
  ASSERT_EQ(put(server.port(), "/api/maps/a", small_map()).status, 201);
  ASSERT_EQ(put(server.port(), "/api/maps/b", small_map()).status, 201);
  Reply r = put(server.port(), "/api/maps/c", small_map());
  EXPECT_EQ(r.status, 422);
  EXPECT_NE(r.body.find("DELETE /api/maps/"), std::string::npos);
  r = del(server.port(), "/api/maps/a");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.json_body, json({{"name", "a"}, {"deleted", true}}));
  EXPECT_FALSE(fs::exists(server.maps_dir() / "a.json"));
  EXPECT_EQ(get(server.port(), "/api/maps/a").status, 404);
  EXPECT_EQ(put(server.port(), "/api/maps/c", small_map()).status, 201) << "room again";
  EXPECT_EQ(del(server.port(), "/api/maps/a").status, 404) << "already deleted";
  EXPECT_EQ(del(server.port(), "/api/maps/flat").status, 409) << "built-in";
  EXPECT_EQ(del(server.port(), "/api/maps/bad.name").status, 400) << "a malformed name";
  const json list = get(server.port(), "/api/maps").json_body;
  std::vector<std::string> saved;
  for (const json& m : list)
    if (!m["builtin"].get<bool>()) saved.push_back(m["name"]);
  EXPECT_EQ(saved, (std::vector<std::string>{"b", "c"}));
}

// GET /api/maps reads descriptions from the index: a map file changed behind the index's
// back with its size and time kept is not parsed again (so its old description stays),
// one whose time changed is; the index outlives a restart. Saved files are compact.
TEST(HttpEdges, TheMapListComesFromAnIndexAndSavedMapsAreCompact) {
  const fs::path maps = fs::temp_directory_path() / ("hexplan-index-" + std::to_string(::getpid()));
  fs::remove_all(maps);
  const auto serve = [&](const std::function<void(int)>& body) { serve_on(maps, body); };
  const auto description = [](int port) {
    for (const json& m : get(port, "/api/maps").json_body)
      if (m["name"] == "big") return m["description"].get<std::string>();
    return std::string("(missing)");
  };
  const json big = points_map(2000, "first");
  serve([&](int port) {
    ASSERT_EQ(put(port, "/api/maps/big", big).status, 201);
    EXPECT_EQ(description(port), "first");
  });
  // Compact: the file is about the size of the compact body (the server adds the fields it
  // writes out: format, name, bounds, ...), not several times it.
  const fs::path f = maps / "big.json";
  const auto file = fs::file_size(f);
  const auto body = big.dump().size();
  EXPECT_LT(static_cast<double>(file), 1.2 * static_cast<double>(body)) << file << " bytes for a " << body << "-byte body";
  ASSERT_TRUE(fs::exists(maps / ".index.json"));
  // Same size, same time, other content: the index (kept on disk) is trusted.
  struct stat st {};
  ASSERT_EQ(::stat(f.c_str(), &st), 0);
  std::string text;
  {
    std::ifstream in(f);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto at = text.find("\"first\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 7, "\"other\"");
  std::ofstream(f, std::ios::trunc) << text;
  const timespec times[2] = {st.st_atim, st.st_mtim};
  ASSERT_EQ(::utimensat(AT_FDCWD, f.c_str(), times, 0), 0);
  serve([&](int port) {
    EXPECT_EQ(description(port), "first") << "listed from the index after a restart, not parsed";
    // A newer time: parsed again.
    const timespec newer[2] = {st.st_atim, {st.st_mtim.tv_sec + 10, st.st_mtim.tv_nsec}};
    ASSERT_EQ(::utimensat(AT_FDCWD, f.c_str(), newer, 0), 0);
    EXPECT_EQ(description(port), "other");
  });
  fs::remove_all(maps);
}

}  // namespace hexplan::test

namespace hexplan::test {

// Ended runs are kept on disk with the user's maps: after a restart a link to one still
// opens (its summary and plan, the picture), its id is never handed out again, and the
// controls answer as for any ended run.
TEST(HttpEdges, EndedRunsSurviveARestart) {
  const fs::path maps = fs::temp_directory_path() / ("hexplan-runs-" + std::to_string(::getpid()));
  fs::remove_all(maps);
  const auto serve = [&](const std::function<void(int)>& body) { serve_on(maps, body); };
  std::string id;
  json before;
  serve([&](int port) {
    id = create_run(port, {{"map", small_map()}, {"method", "free-gait"}, {"seed", 4}});
    before = wait_run_end(port, id);
  });
  ASSERT_EQ(before["status"], "finished");
  EXPECT_TRUE(fs::exists(maps / ".runs" / (id + ".json")));
  serve([&](int port) {
    const Reply r = get(port, "/api/runs/" + id);
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.json_body["status"], "finished");
    EXPECT_EQ(r.json_body["plan"], before["plan"]) << "the same plan, as it was";
    EXPECT_EQ(r.json_body["result"], before["result"]);
    EXPECT_TRUE(get(port, "/api/runs/" + id + "?tree=1").json_body["tree"].is_null());
    EXPECT_EQ(del(port, "/api/runs/" + id).json_body["status"], "finished");
    EXPECT_EQ(post(port, "/api/runs/" + id + "/step", json::object()).status, 409);
#ifdef HEXPLAN_TEST_RENDER
    const Reply png = get(port, "/api/runs/" + id + "/image.png?view=gait&w=200&h=100");
    EXPECT_EQ(png.status, 200) << png.body;
    EXPECT_EQ(png.body.substr(1, 3), "PNG");
#endif
    const std::string next = create_run(port, {{"map", small_map()}, {"method", "free-gait"}});
    EXPECT_NE(next, id);
    wait_run_end(port, next);
    EXPECT_EQ(get(port, "/api/runs/r0000000000000000").status, 404);
    EXPECT_EQ(get(port, "/api/runs/..%2f..%2fetc").status, 404);
  });
  fs::remove_all(maps);
}

// A run saved by an older server holds a plan without the planner's gait chart: it is
// answered with the gait and swing_profile the plan's states give, as a new run's is.
TEST(HttpEdges, ARunSavedWithoutItsGaitChartIsAnsweredWithIt) {
  const fs::path maps = fs::temp_directory_path() / ("hexplan-oldruns-" + std::to_string(::getpid()));
  fs::remove_all(maps);
  std::string id;
  json before;
  serve_on(maps, [&](int port) {
    id = create_run(port, {{"map", small_map()}, {"method", "free-gait"}, {"seed", 4}});
    before = wait_run_end(port, id);
  });
  ASSERT_TRUE(before["plan"].contains("gait"));
  const fs::path file = maps / ".runs" / (id + ".json");
  json saved = io::parse_json(io::read_file(file));
  saved["plan"].erase("gait");
  saved["plan"].erase("swing_profile");
  io::write_file_atomic(file, saved.dump());
  serve_on(maps, [&](int port) {
    const Reply r = get(port, "/api/runs/" + id);
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.json_body["plan"]["gait"], before["plan"]["gait"]);
    EXPECT_EQ(r.json_body["plan"]["swing_profile"], before["plan"]["swing_profile"]);
    EXPECT_EQ(r.json_body["plan"]["gait"].size(), before["plan"]["states"].size() - 1);
  });
  fs::remove_all(maps);
}

}  // namespace hexplan::test

namespace hexplan::test {

// Item 4: a map whose regions and holes would take more than about a second to resolve is
// 422, naming the limit, at once (before, one such request held its handler for minutes).
// 300 holes each covering the region of 1000 x 200 grid points: 300 x 200,000 = 6e7 tests.
TEST(HttpEdges, AMapPastTheTerrainComplexityLimitIs422) {
  TestServer server;
  json m = small_map();
  m["bounds"] = {{"xmin", -1}, {"xmax", 100}, {"ymin", -1}, {"ymax", 20}};
  m["regions"] = json::array({{{"shape", "rect"}, {"min", {0, 0}}, {"max", {99.9, 19.9}}}});
  m["holes"] = json::array();
  for (int k = 0; k < 300; ++k) m["holes"].push_back({{"shape", "rect"}, {"min", {0, 0}}, {"max", {99.9, 19.9}}});
  const Reply r = post(server.port(), "/api/runs", {{"map", m}, {"method", "tripod"}});
  EXPECT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.field(), "map");
  EXPECT_NE(r.body.find("50000000 shape tests"), std::string::npos) << r.body;
  EXPECT_EQ(get(server.port(), "/api/health").json_body["runs"], 0);
}

}  // namespace hexplan::test

namespace hexplan::test {

// Item 2: ?tree=1 is written from the tree's records piece by piece, and is exactly the
// column format of `hexplan plan --tree` (io::tree_to_json of the same, deterministic run).
TEST(HttpBigReads, TheStreamedTreeIsTheColumnFormat) {
  TestServer server;
  const json params = {{"n_samp", 60}};
  const std::string id = create_run(server.port(), {{"map", small_map()}, {"method", "sliding-mcts"}, {"params", params}, {"seed", 5}});
  wait_run_end(server.port(), id);
  const Reply r = get(server.port(), "/api/runs/" + id + "?tree=1");
  ASSERT_EQ(r.status, 200);
  ASSERT_TRUE(r.json_body.is_object()) << r.body.substr(0, 200);
  PlanRequest rq;
  rq.map = io::map_from_json(small_map(), "map");
  rq.robot = io::load_robot("elspider");
  rq.method = Method::SlidingMcts;
  rq.params = io::params_from_json(params, preset_params(kDefaultPreset));  // the server's default preset
  rq.params.time_limit_s = 300;
  rq.seed = 5;
  PlanRun local(rq);
  local.run_to_end();
  const json expected = io::tree_to_json(local.tree_records());
  ASSERT_GT(expected["id"].size(), 10u);
  EXPECT_EQ(r.json_body["tree"], expected);
  EXPECT_EQ(r.json_body["status"], "finished");
  EXPECT_TRUE(r.json_body["plan"].is_object());
}

// Item 2: tree-sized reads in progress are counted against Limits::big_read_bytes; past it
// the next one is 503 busy with Retry-After at once, and the health check is unaffected.
TEST(HttpBigReads, ReadsPastTheBudgetAre503AtOnce) {
  http::Limits limits;
  limits.big_read_bytes = 1;  // one read at a time (a single read is always allowed)
  std::atomic<int> port{0};
  std::promise<void> second_done;
  auto second = second_done.get_future().share();
  std::atomic<int> refused_status{0};
  std::string retry_after;
  limits.test_hook = [&](const std::string& id, const char* point) {
    if (std::string(point) != "tree_read" || refused_status) return;
    // While this read holds its share: another tree read and a stream's snapshot.
    const Reply r = get(port, "/api/runs/" + id + "?tree=1");
    refused_status = r.status;
    retry_after = r.header("Retry-After");
    SseReader stream(port, "/api/runs/" + id + "/events");
    EXPECT_EQ(stream.status(), 503);
    EXPECT_NE(stream.body().find("\"busy\""), std::string::npos) << stream.body();
    EXPECT_EQ(get(port, "/api/health").status, 200);
    second_done.set_value();
  };
  TestServer server(limits);
  port = server.port();
  const std::string id = create_run(server.port(), {{"map", small_map()}, {"method", "fast-mcts-random"}});
  wait_run_end(server.port(), id);
  const Reply first = get(server.port(), "/api/runs/" + id + "?tree=1");
  ASSERT_EQ(second.wait_for(10s), std::future_status::ready);
  EXPECT_EQ(first.status, 200);
  EXPECT_TRUE(first.json_body["tree"].is_object());
  EXPECT_EQ(refused_status, 503);
  EXPECT_EQ(retry_after, "2");
  EXPECT_EQ(get(server.port(), "/api/runs/" + id + "?tree=1").status, 200) << "the budget is free again";
}

#ifdef HEXPLAN_TEST_RENDER
// Item 2: the renderer takes at most max_renders pictures at once; the next is 503 at
// once (before, 48 big pictures queued on the GL lock and held every worker thread).
TEST(HttpBigReads, PicturesPastTheRenderSlotsAre503AtOnce) {
  http::Limits limits;
  limits.max_renders = 1;
  std::atomic<int> port{0};
  std::atomic<int> refused{0}, health{0};
  std::atomic<bool> done{false};
  limits.test_hook = [&](const std::string& id, const char* point) {
    if (std::string(point) != "render" || done.exchange(true)) return;
    refused = get(port, "/api/runs/" + id + "/image.png?view=top&w=64&h=64").status;
    health = get(port, "/api/health").status;
  };
  TestServer server(limits);
  port = server.port();
  const std::string id = create_run(server.port(), {{"map", small_map()}, {"method", "free-gait"}});
  wait_run_end(server.port(), id);
  const Reply r = get(server.port(), "/api/runs/" + id + "/image.png?view=top&w=64&h=64");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(refused, 503);
  EXPECT_EQ(health, 200);
}
#endif

}  // namespace hexplan::test
