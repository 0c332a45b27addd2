// The findings of the hostile-client probe of issue 21 (items 1, 4, 5, 6), each answered
// as docs/api.md says: large arrays of objects read in one pass, stored runs checked as
// they are read, a full disk, crash leftovers, nulls and duplicate keys, maps no run can
// use, ignored ranges, and a header name with a space before its colon.
#include "http_test_util.h"

#include "http/errors.h"
#include "http/map_store.h"
#include "io/files.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <future>

namespace hexplan::test {

namespace fs = std::filesystem;

namespace {

// n empty objects in an array: "[{},{},...]".
std::string empty_objects(std::size_t n) {
  std::string text = "[";
  text.reserve(3 * n + 2);
  for (std::size_t i = 0; i < n; ++i) text += i ? ",{}" : "{}";
  return text + "]";
}

json run_with(const json& extra) {
  json body = {{"map", small_map()}, {"method", "free-gait"}};
  for (auto it = extra.begin(); it != extra.end(); ++it) body[it.key()] = it.value();
  return body;
}

// A map whose regions and holes need more shape tests than the terrain limit allows:
// 300 holes each covering the region of 1000 x 200 grid points (6e7 tests).
json map_past_the_shape_limit() {
  json m = small_map();
  m["bounds"] = {{"xmin", -1}, {"xmax", 100}, {"ymin", -1}, {"ymax", 20}};
  m["regions"] = json::array({{{"shape", "rect"}, {"min", {0, 0}}, {"max", {99.9, 19.9}}}});
  m["holes"] = json::array();
  for (int k = 0; k < 300; ++k) m["holes"].push_back({{"shape", "rect"}, {"min", {0, 0}}, {"max", {99.9, 19.9}}});
  return m;
}

std::string message_of(const Reply& r) { return r.json_body.is_object() ? r.json_body["error"].value("message", "") : ""; }

}  // namespace

// Item 1: 10^6 empty objects (3 MB, under a raised body limit) in every body that takes
// arrays of objects. nlohmann's callback parser took O(n^2) for them (the probe's 340k:
// 17.5 s of CPU; 10^6: several minutes, past this test's time limit); the one-pass reader
// is linear (JsonParse.AMillionEmptyObjectsAreReadInOnePass counts its work).
TEST(HttpProbe, AMillionEmptyObjectsAreRefusedAsAnyBadBody) {
  http::Limits limits;
  limits.max_body_bytes = 4u << 20;
  TestServer server(limits);
  const int p = server.port();
  const std::string objects = empty_objects(1000000);
  // Each body is answered as the same body with a few objects is (past any count limit).
  struct Case {
    std::string method, path, before, after;
  } cases[] = {
      {"POST", "/api/runs", "", ""},
      {"PUT", "/api/maps/many", R"({"format": "hexplan.map/1", "name": "many", "regions": )", "}"},
      {"POST", "/api/maps/random", "", ""},
      {"POST", "/api/runs", R"({"map": "flat", "method": "tripod", "faults": )", "}"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.method + " " + c.path + " " + c.before);
    const Reply few = send_text(p, c.method, c.path, c.before + empty_objects(1001) + c.after, "application/json");
    ASSERT_GE(few.status, 400) << few.body;
    const Reply many = send_text(p, c.method, c.path, c.before + objects + c.after, "application/json");
    EXPECT_EQ(many.status, few.status) << many.body;
    EXPECT_EQ(many.code(), few.code());
    EXPECT_EQ(many.field(), few.field());
    EXPECT_EQ(message_of(many), message_of(few));
  }
  EXPECT_EQ(get(p, "/api/health").json_body["runs"], 0);
  EXPECT_EQ(get(p, "/api/maps/many").status, 404);
}

// Item 5: duplicate keys are ambiguous (nlohmann kept the last): 400 naming the key.
TEST(HttpProbe, ADuplicateKeyIsRefusedNamingIt) {
  TestServer server;
  const int p = server.port();
  Reply r = send_text(p, "POST", "/api/runs",
                      R"({"map": "flat", "method": "tripod", "params": {"n_samp": 3, "n_samp": 4}})", "application/json");
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(r.code(), "invalid_field");
  EXPECT_EQ(r.field(), "params.n_samp");
  EXPECT_EQ(message_of(r).rfind("params.n_samp: ", 0), 0u) << r.body;
  r = send_text(p, "POST", "/api/runs", R"({"map": "flat", "method": "tripod", "method": "wave"})", "application/json");
  EXPECT_EQ(r.field(), "method") << r.body;
  r = send_text(p, "PUT", "/api/maps/dup", R"({"format": "hexplan.map/1", "points": [[0, 0]], "points": [[1, 1]]})",
                "application/json");
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(r.field(), "points");
  EXPECT_EQ(get(p, "/api/maps/dup").status, 404) << "not saved";
  EXPECT_EQ(get(p, "/api/health").json_body["runs"], 0);
}

// Item 5: params, broken_legs and faults given as null are not "absent".
TEST(HttpProbe, NullForAnOptionalMemberIsRefused) {
  TestServer server;
  for (const char* key : {"params", "broken_legs", "faults"}) {
    const Reply r = post(server.port(), "/api/runs", run_with({{key, nullptr}}));
    EXPECT_EQ(r.status, 400) << key << ": " << r.body;
    EXPECT_EQ(r.code(), "invalid_field") << key;
    EXPECT_EQ(r.field(), key);
    EXPECT_NE(message_of(r).find("not null"), std::string::npos) << r.body;
  }
  EXPECT_EQ(get(server.port(), "/api/health").json_body["runs"], 0);
}

// Item 5: a map every run would refuse (422) is refused at the PUT, with the run's message.
TEST(HttpProbe, AMapNoRunCanUseIsRefusedAtThePut) {
  TestServer server;
  const int p = server.port();
  const json m = map_past_the_shape_limit();
  const Reply run = post(p, "/api/runs", {{"map", m}, {"method", "tripod"}});
  ASSERT_EQ(run.status, 422) << run.body;
  const Reply saved = put(p, "/api/maps/holes", m);
  EXPECT_EQ(saved.status, 422) << saved.body;
  EXPECT_EQ(saved.code(), "unprocessable");
  EXPECT_EQ(saved.field(), run.field());
  EXPECT_EQ(message_of(saved), message_of(run));
  EXPECT_EQ(get(p, "/api/maps/holes").status, 404) << "not saved";
  EXPECT_FALSE(fs::exists(server.maps_dir() / "holes.json"));
  EXPECT_EQ(put(p, "/api/maps/fine", small_map()).status, 201) << "a map that resolves is saved";
}

// Item 5: docs/api.md: a Range that is not a byte range (or not a valid one) is ignored
// (200, the whole file). httplib refused them 416 before routing.
TEST(HttpProbe, ARangeThatIsNotAByteRangeIsIgnored) {
  TestServer server;
  const int p = server.port();
  std::ifstream in(server.web_dir() / "index.html", std::ios::binary);
  const std::string whole((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* range : {"items=0-5", "bytes=5-1", "bytes=x-3", "bytes"}) {
    const Reply r = get(p, "/index.html", {{"Range", range}});
    EXPECT_EQ(r.status, 200) << range << ": " << r.body;
    EXPECT_EQ(r.body, whole) << range;
  }
  // What docs/api.md answers 416 still is: several ranges, a start past the end, any Range
  // on the API; and the checks of every request still apply (a foreign Host).
  EXPECT_EQ(get(p, "/index.html", {{"Range", "bytes=0-1,5-1"}}).status, 416);
  EXPECT_EQ(get(p, "/index.html", {{"Range", "bytes=100000-"}}).status, 416);
  EXPECT_EQ(get(p, "/index.html", {{"Range", "bytes=0-3"}}).body, whole.substr(0, 4));
  const Reply api = get(p, "/api/health", {{"Range", "items=0-5"}});
  EXPECT_EQ(api.status, 416);
  EXPECT_NE(api.body.find("API responses are not served in parts"), std::string::npos) << api.body;
  const RawReply foreign = raw_request(p, "GET /index.html HTTP/1.1\r\nHost: evil.example\r\nRange: items=0-5\r\n"
                                          "Connection: close\r\n\r\n");
  EXPECT_EQ(foreign.status(), 403) << foreign.bytes;
  EXPECT_EQ(get(p, "/no-such-file.js", {{"Range", "items=0-5"}}).status, 404);
}

// Item 5: "Transfer-Encoding : chunked" (a space before the colon) was not seen as
// Transfer-Encoding, so the chunks were left on the connection as the next request.
TEST(HttpProbe, AHeaderNameWithASpaceIsRefusedAndCannotSmuggle) {
  TestServer server;
  const std::string smuggled = "GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  const std::string chunk = "0\r\n\r\n" + smuggled;
  const RawReply r = raw_request(server.port(), "POST /api/runs HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                                                "Content-Type: application/json\r\nTransfer-Encoding : chunked\r\n\r\n" +
                                                    chunk);
  EXPECT_EQ(r.status(), 400) << r.bytes;
  EXPECT_NE(r.bytes.find("Transfer-Encoding "), std::string::npos) << "names the header: " << r.bytes;
  EXPECT_EQ(r.responses(), 1) << "nothing after it is read as a request: " << r.bytes;
  EXPECT_TRUE(r.closed);
}

// Item 5: temporary files of saves a crash interrupted are removed at start; those of a
// live process's write in progress are not.
TEST(HttpProbe, TemporaryFilesACrashLeftAreRemovedAtStart) {
  const fs::path maps = fs::temp_directory_path() / ("hexplan-tmps-" + std::to_string(::getpid()));
  fs::remove_all(maps);
  fs::create_directories(maps / ".runs");
  // A pid that is gone: a child that has exited and been reaped.
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ASSERT_EQ(::waitpid(child, nullptr, 0), child);
  const std::string gone = std::to_string(child);
  const std::string live = std::to_string(::getppid());  // another process, alive
  const auto touch = [](const fs::path& p) { std::ofstream(p) << "{\"partial\""; };
  touch(maps / (".big.json.tmp." + gone + ".0"));
  touch(maps / (".index.json.tmp." + gone + ".7"));
  touch(maps / (".mine.json.tmp." + std::to_string(::getpid()) + ".2"));  // this process has written nothing
  touch(maps / ".runs" / (".r0123456789abcdef.json.tmp." + gone + ".3"));
  touch(maps / (".other.json.tmp." + live + ".1"));  // a live writer's, fresh
  touch(maps / "note.tmp.1.2");                      // not a temporary name of ours
  {
    http::ServerConfig cfg;
    cfg.port = 0;
    cfg.maps_dir = maps;
    cfg.web_dir = maps;
    http::Server server(cfg);
  }
  EXPECT_FALSE(fs::exists(maps / (".big.json.tmp." + gone + ".0")));
  EXPECT_FALSE(fs::exists(maps / (".index.json.tmp." + gone + ".7")));
  EXPECT_FALSE(fs::exists(maps / (".mine.json.tmp." + std::to_string(::getpid()) + ".2")));
  EXPECT_FALSE(fs::exists(maps / ".runs" / (".r0123456789abcdef.json.tmp." + gone + ".3")));
  EXPECT_TRUE(fs::exists(maps / (".other.json.tmp." + live + ".1")));
  EXPECT_TRUE(fs::exists(maps / "note.tmp.1.2"));
  fs::remove_all(maps);
}

// Item 5: a full disk is 507 disk_full naming the file, not 500 internal (which is for bugs).
TEST(HttpProbe, AFullDiskIsDiskFullNotInternal) {
  for (const int err : {ENOSPC, EDQUOT}) {
    try {
      http::throw_write_error("/maps/a.json", err);
    } catch (const http::ApiError& e) {
      EXPECT_EQ(e.status(), 507);
      EXPECT_EQ(e.code(), "disk_full");
      EXPECT_NE(e.message().find("/maps/a.json"), std::string::npos) << e.message();
    }
  }
  try {
    http::throw_write_error("/maps/a.json", EACCES);
    ADD_FAILURE() << "no exception";
  } catch (const http::ApiError& e) {
    ADD_FAILURE() << "EACCES is not the client's nor the disk's: " << e.message();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(std::strerror(EACCES)), std::string::npos) << e.what();
  }
  // (A real full file system would need a mount, which a test cannot count on having; the
  // write path passes its errno here, server/http/map_store.cpp.)
}

// Item 4: a run file under .runs/ that is not a run the server wrote (edited by hand, a
// disk fault) is the server's data, not the request: every route that reads it answers
// 500 corrupt_run naming the file, never 400 for the client nor 500 internal.
TEST(HttpProbe, ACorruptSavedRunIs500CorruptRunNamingTheFile) {
  TestServer server;
  const int p = server.port();
  const fs::path runs = server.maps_dir() / ".runs";
  fs::create_directories(runs);
  struct Case {
    std::string id;
    json file;
    std::string why;  // the field the message names
  };
  const Case cases[] = {
      {"r00000000000000a1",
       {{"id", "r00000000000000a1"}, {"status", 5}, {"method", "tripod"}, {"map", "flat"}, {"plan", {{"states", "x"}}}},
       "status"},
      {"r00000000000000a2",
       {{"id", "r00000000000000a2"}, {"status", "finished"}, {"method", "tripod"}, {"map", "flat"}, {"plan", {{"states", "x"}}}},
       "plan"},
      {"r00000000000000a3", {{"id", "r00000000000000a3"}, {"status", "running"}, {"method", "tripod"}, {"map", "flat"}, {"plan", nullptr}},
       "status"},
      {"r00000000000000a4", {{"id", "r00000000000000a4"}, {"status", "finished"}, {"map", 3}, {"method", "tripod"}, {"plan", nullptr}},
       "map"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.id);
    const fs::path file = runs / (c.id + ".json");
    io::write_file_atomic(file, c.file.dump());
    const auto expect_corrupt = [&](const Reply& r, const std::string& what) {
      EXPECT_EQ(r.status, 500) << what << ": " << r.body;
      EXPECT_EQ(r.code(), "corrupt_run") << what << ": " << r.body;
      EXPECT_NE(message_of(r).find(file.string()), std::string::npos) << what << " names the file: " << r.body;
      EXPECT_NE(message_of(r).find(c.why), std::string::npos) << what << " names the field: " << r.body;
    };
    expect_corrupt(get(p, "/api/runs/" + c.id), "GET");
    expect_corrupt(get(p, "/api/runs/" + c.id + "?tree=1"), "GET ?tree=1");
    expect_corrupt(get(p, "/api/runs/" + c.id + "/image.png"), "image.png");
    expect_corrupt(post(p, "/api/runs", {{"continue", {{"run", c.id}, {"step", 0}}}}), "continue");
    expect_corrupt(post(p, "/api/runs/" + c.id + "/pause", json::object()), "pause");
    expect_corrupt(post(p, "/api/runs/" + c.id + "/resume", json::object()), "resume");
    expect_corrupt(post(p, "/api/runs/" + c.id + "/step", json::object()), "step");
    expect_corrupt(del(p, "/api/runs/" + c.id), "DELETE");
    EXPECT_TRUE(fs::exists(file)) << "left for the user to look at";
  }
  EXPECT_EQ(get(p, "/api/health").json_body["runs"], 0) << "no run was made of them";
}

// Item 6: the worker may pause the run after pause() gave up waiting and before the answer
// is taken. The answer follows the state it reports: 200 "paused", never 202
// "pause_pending" with status "paused" (the flaky HttpHardening test saw that).
TEST(HttpProbe, APauseThatEndsAfterTheWaitAnswersWhatItReports) {
  http::Limits limits;
  limits.control_wait = 0ms;  // every pause of a running run outlasts the wait
  std::atomic<int> port{0};
  std::atomic<bool> waited{false};
  limits.test_hook = [&](const std::string& id, const char* point) {
    if (std::string(point) != "pause_waited") return;
    // The pause request has given up waiting: let the run pause before its answer.
    waited = wait_until([&] { return get(port, "/api/runs/" + id).json_body["status"] == "paused"; }, 20s);
  };
  TestServer server(limits);
  port = server.port();
  const std::string id = create_run(server.port(), {{"map", "flat"}, {"method", "sliding-mcts"}, {"params", {{"n_samp", 5000}}}});
  ASSERT_TRUE(wait_until([&] { return get(server.port(), "/api/runs/" + id).json_body["progress"]["iterations"] > 0; }, 10s));
  const Reply r = post(server.port(), "/api/runs/" + id + "/pause", json::object());
  ASSERT_TRUE(waited) << "the run paused at its iteration's end";
  EXPECT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json_body["status"], "paused");
  EXPECT_FALSE(r.json_body.contains("pause_pending")) << r.body;
  EXPECT_EQ(get(server.port(), "/api/runs/" + id).json_body["status"], "paused");
}

}  // namespace hexplan::test
