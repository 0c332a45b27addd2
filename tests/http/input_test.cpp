// Bad input, each with its specific answer: the request framing (size, chunked,
// compressed, ranges, content type, Host), malformed and deep JSON, every field of a run
// request, step counts, and internal errors that must never leak their text.
#include "http_test_util.h"

#include "http/errors.h"

namespace hexplan::test {

namespace {

// A raw request; the tests that check the server closes on its own do not ask it to.
std::string request(const std::string& head_lines, const std::string& body = "") {
  return head_lines + "Host: 127.0.0.1\r\n\r\n" + body;
}
std::string request_close(const std::string& head_lines) { return request(head_lines + "Connection: close\r\n"); }

json run_with(const json& extra) {
  json body = {{"map", small_map()}, {"method", "free-gait"}};
  for (auto it = extra.begin(); it != extra.end(); ++it) body[it.key()] = it.value();
  return body;
}

// A run request that must fail with `status`, error code `code` and error field `field`.
void expect_refused(int port, const json& body, int status, const std::string& code, const std::string& field) {
  const Reply r = post(port, "/api/runs", body);
  EXPECT_EQ(r.status, status) << body.dump() << " -> " << r.body;
  EXPECT_EQ(r.code(), code) << r.body;
  EXPECT_EQ(r.field(), field) << r.body;
  if (!field.empty()) {
    const std::string message = r.json_body["error"].value("message", "");
    EXPECT_EQ(message.rfind(field, 0), 0u) << "the message names the field first: " << message;
  }
}

}  // namespace

TEST(HttpInput, BodyOverOneMebibyteIs413AndTheConnectionCloses) {
  TestServer server;
  const RawReply r = raw_request(server.port(), request("POST /api/runs HTTP/1.1\r\nContent-Type: application/json\r\n"
                                                        "Content-Length: 1048577\r\n"));
  EXPECT_EQ(r.status(), 413);
  EXPECT_NE(r.bytes.find("payload_too_large"), std::string::npos);
  EXPECT_TRUE(r.closed);
  // Through a real client with the whole body: also 413.
  const Reply big = send_text(server.port(), "POST", "/api/runs", std::string(1100000, ' '), "application/json");
  if (big.status != 0) {
    EXPECT_EQ(big.status, 413);  // the client may see the close first
  }
  // Exactly at the limit is read (and then judged as JSON: all spaces is not JSON).
  const Reply limit = send_text(server.port(), "POST", "/api/runs", std::string(1048576, ' '), "application/json");
  EXPECT_EQ(limit.status, 400);
  EXPECT_EQ(limit.code(), "bad_request");
}

TEST(HttpInput, ChunkedBodiesAre415AndCannotSmuggleARequest) {
  TestServer server;
  const std::string smuggled = "GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  const RawReply r = raw_request(server.port(), request("POST /api/runs HTTP/1.1\r\nContent-Type: application/json\r\n"
                                                        "Transfer-Encoding: chunked\r\n",
                                                        "2\r\n{}\r\n0\r\n\r\n" + smuggled));
  EXPECT_EQ(r.status(), 415);
  EXPECT_NE(r.bytes.find("unsupported_media_type"), std::string::npos);
  EXPECT_EQ(r.responses(), 1) << "the bytes after the refused head are never read as a request";
  EXPECT_TRUE(r.closed);
  // Both framings at once: still refused.
  const RawReply both = raw_request(server.port(), request("POST /api/runs HTTP/1.1\r\nContent-Type: application/json\r\n"
                                                           "Content-Length: 2\r\nTransfer-Encoding: chunked\r\n", "{}"));
  EXPECT_EQ(both.status(), 415);
  EXPECT_TRUE(both.closed);
}

TEST(HttpInput, CompressedBodiesAre415) {
  TestServer server;
  const RawReply r = raw_request(server.port(), request("POST /api/runs HTTP/1.1\r\nContent-Type: application/json\r\n"
                                                        "Content-Encoding: gzip\r\nContent-Length: 4\r\n", "\x1f\x8b\x08\x00"));
  EXPECT_EQ(r.status(), 415);
  EXPECT_NE(r.bytes.find("Content-Encoding"), std::string::npos);
  EXPECT_TRUE(r.closed);
}

TEST(HttpInput, MultiRangeAndApiRangesAre416) {
  TestServer server;
  RawReply r = raw_request(server.port(), request_close("GET /app.js HTTP/1.1\r\nRange: bytes=0-1,3-4\r\n"));
  EXPECT_EQ(r.status(), 416);
  EXPECT_NE(r.bytes.find("range_not_satisfiable"), std::string::npos);
  EXPECT_EQ(r.bytes.find("multipart"), std::string::npos) << "the error itself is not cut into parts";
  r = raw_request(server.port(), request_close("GET /api/health HTTP/1.1\r\nRange: bytes=0-3\r\n"));
  EXPECT_EQ(r.status(), 416);
  EXPECT_NE(r.bytes.find("\"code\":\"range_not_satisfiable\""), std::string::npos) << "the whole JSON error";
  // One range of a static file is served.
  r = raw_request(server.port(), request_close("GET /app.js HTTP/1.1\r\nRange: bytes=0-5\r\n"));
  EXPECT_EQ(r.status(), 206);
  EXPECT_NE(r.bytes.find("\r\n\r\nexport"), std::string::npos);
}

TEST(HttpInput, WrongContentTypeIs415) {
  TestServer server;
  for (const char* type : {"text/plain", "application/x-www-form-urlencoded", "application/json; charset=latin1"}) {
    const Reply r = send_text(server.port(), "POST", "/api/runs", run_with({}).dump(), type);
    EXPECT_EQ(r.status, 415) << type;
    EXPECT_EQ(r.code(), "unsupported_media_type") << type;
  }
  EXPECT_EQ(send_text(server.port(), "POST", "/api/runs", run_with({}).dump(), "application/json; charset=utf-8").status, 201);
  const Reply r = send_text(server.port(), "PUT", "/api/maps/x", small_map().dump(), "text/plain");
  EXPECT_EQ(r.status, 415);
}

TEST(HttpInput, FramingAndHostChecks) {
  TestServer server;
  RawReply r = raw_request(server.port(), request("POST /api/runs HTTP/1.1\r\nContent-Type: application/json\r\n"));
  EXPECT_EQ(r.status(), 411) << "a POST needs a Content-Length";
  EXPECT_TRUE(r.closed);
  r = raw_request(server.port(), request("POST /api/runs HTTP/1.1\r\nContent-Type: application/json\r\n"
                                         "Content-Length: 2\r\nContent-Length: 3\r\n", "{}"));
  EXPECT_EQ(r.status(), 400);
  EXPECT_TRUE(r.closed);
  r = raw_request(server.port(), request("GET /api/health HTTP/1.1\r\nContent-Length: 5\r\n", "hello"));
  EXPECT_EQ(r.status(), 400) << "a GET takes no body";
  EXPECT_TRUE(r.closed) << "its unread body is never parsed as a request";
  EXPECT_EQ(r.responses(), 1);
  r = raw_request(server.port(), "GET /api/health HTTP/1.1\r\nHost: attacker.example\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(r.status(), 403) << "DNS rebinding: only loopback names";
  EXPECT_NE(r.bytes.find("forbidden_host"), std::string::npos);
  r = raw_request(server.port(), "GET /api/health HTTP/1.1\r\nHost: localhost:1234\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(r.status(), 200);
  r = raw_request(server.port(), "NONSENSE\r\n\r\n");
  EXPECT_EQ(r.status(), 400);
  EXPECT_TRUE(r.closed);
  r = raw_request(server.port(), "GET /api/health?" + std::string(9000, 'a') + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  EXPECT_EQ(r.status(), 414);
  EXPECT_TRUE(r.closed);
  // Endless header lines: the request's byte budget ends it, the connection closes.
  std::string many = "GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\n";
  for (int i = 0; i < 150000; ++i) many += "X-A: b\r\n";
  r = raw_request(server.port(), many + "\r\n");
  EXPECT_TRUE(r.closed);
  EXPECT_NE(r.status(), 200);
  // Pipelined requests on one connection are each answered once.
  r = raw_request(server.port(), "GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\nGET /api/methods HTTP/1.1\r\n"
                                 "Host: 127.0.0.1\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(r.responses(), 2);
}

TEST(HttpInput, MalformedDeepAndEmptyJsonAre400) {
  TestServer server;
  Reply r = send_text(server.port(), "POST", "/api/runs", "{\"map\": \"flat\", ", "application/json");
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(r.code(), "bad_request");
  std::string deep;
  for (int i = 0; i < 33; ++i) deep += "{\"a\":";
  deep += "1";
  for (int i = 0; i < 33; ++i) deep += "}";
  r = send_text(server.port(), "POST", "/api/runs", deep, "application/json");
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(r.code(), "bad_request");
  EXPECT_NE(r.body.find("deeper than 32"), std::string::npos) << r.body;
  r = send_text(server.port(), "POST", "/api/runs", std::string(200000, '['), "application/json");
  EXPECT_EQ(r.status, 400) << "deep arrays stop at the limit, not at the stack";
  r = send_text(server.port(), "POST", "/api/runs", "", "application/json");
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(r.field(), "body");
  r = send_text(server.port(), "POST", "/api/runs", "[1, 2]", "application/json");
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(r.code(), "invalid_field");
  r = send_text(server.port(), "POST", "/api/runs", "{\"map\": \"\xff\xfe\"}", "application/json");
  EXPECT_EQ(r.status, 400) << "invalid UTF-8";
}

TEST(HttpInput, EveryRunFieldIsChecked) {
  TestServer server;
  const int p = server.port();
  // Non-finite numbers cannot be written in JSON but as an overflow: named all the same.
  Reply r = send_text(p, "POST", "/api/runs",
                      R"({"map": "flat", "method": "tripod", "params": {"bm_min": 1e999}})", "application/json");
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(r.field(), "params.bm_min");
  r = send_text(p, "POST", "/api/runs", R"({"map": {"points": [[0, 0], [1, -1e400]]}, "method": "tripod"})", "application/json");
  EXPECT_EQ(r.field(), "map.points[1][1]");
  expect_refused(p, run_with({{"colour", "red"}}), 400, "invalid_field", "colour");
  expect_refused(p, {{"map", small_map()}}, 400, "invalid_field", "method");
  expect_refused(p, {{"method", "tripod"}}, 400, "invalid_field", "map");
  expect_refused(p, run_with({{"method", "moonwalk"}}), 400, "invalid_field", "method");
  expect_refused(p, run_with({{"method", 3}}), 400, "invalid_field", "method");
  expect_refused(p, run_with({{"map", "no-such-map"}}), 404, "not_found", "map");
  expect_refused(p, run_with({{"map", "../etc/passwd"}}), 400, "invalid_field", "map");
  expect_refused(p, run_with({{"map", 42}}), 400, "invalid_field", "map");
  expect_refused(p, run_with({{"params", {{"n_samp", 0}}}}), 400, "invalid_field", "params.n_samp");
  expect_refused(p, run_with({{"params", {{"n_samp", 2.5}}}}), 400, "invalid_field", "params.n_samp");
  expect_refused(p, run_with({{"params", {{"n_samp", "many"}}}}), 400, "invalid_field", "params.n_samp");
  expect_refused(p, run_with({{"params", {{"bogus", 1}}}}), 400, "invalid_field", "params.bogus");
  expect_refused(p, run_with({{"params", {{"max_nodes", 3000000}}}}), 400, "invalid_field", "params.max_nodes");
  expect_refused(p, run_with({{"params", {{"time_limit_s", 301}}}}), 400, "invalid_field", "params.time_limit_s");
  expect_refused(p, run_with({{"params", 5}}), 400, "invalid_field", "params");
  expect_refused(p, run_with({{"params", {{"threads", 4}}}}), 400, "invalid_field", "params.threads");
  expect_refused(p, run_with({{"seed", -1}}), 400, "invalid_field", "seed");
  expect_refused(p, run_with({{"seed", 1.5}}), 400, "invalid_field", "seed");
  expect_refused(p, run_with({{"seed", "one"}}), 400, "invalid_field", "seed");
  expect_refused(p, run_with({{"mode", "walk"}}), 400, "invalid_field", "mode");
  // Maps: coordinates in a sane box, shapes checked.
  json map = small_map();
  map["goal"]["x"] = 5000;
  expect_refused(p, run_with({{"map", map}}), 400, "invalid_field", "map.goal.x");
  map = small_map();
  map["bounds"]["xmax"] = -5;
  expect_refused(p, run_with({{"map", map}}), 400, "invalid_field", "map.bounds.xmax");
  map = small_map();
  map["regions"][0]["shape"] = "star";
  expect_refused(p, run_with({{"map", map}}), 400, "invalid_field", "map.regions[0].shape");
  map = small_map();
  map["resolution"] = 0.0001;
  expect_refused(p, run_with({{"map", map}}), 400, "invalid_field", "map.resolution");
}

TEST(HttpInput, BrokenLegsAreChecked) {
  TestServer server;
  const int p = server.port();
  expect_refused(p, run_with({{"broken_legs", {0}}}), 400, "invalid_field", "broken_legs[0]");
  expect_refused(p, run_with({{"broken_legs", {7}}}), 400, "invalid_field", "broken_legs[0]");
  expect_refused(p, run_with({{"broken_legs", {2, 2}}}), 400, "invalid_field", "broken_legs[1]");
  expect_refused(p, run_with({{"broken_legs", {1.5}}}), 400, "invalid_field", "broken_legs[0]");
  expect_refused(p, run_with({{"broken_legs", "2,5"}}), 400, "invalid_field", "broken_legs");
  expect_refused(p, run_with({{"broken_legs", {1, 2, 3, 4, 5, 6, 1}}}), 400, "invalid_field", "broken_legs");
  // All six broken, or fewer than three usable: 422 with the reason.
  expect_refused(p, run_with({{"broken_legs", {1, 2, 3, 4, 5, 6}}}), 422, "unprocessable", "broken_legs");
  expect_refused(p, run_with({{"broken_legs", {1, 2, 3, 4, 5}}}), 422, "unprocessable", "broken_legs");
  expect_refused(p, run_with({{"broken_legs", {1, 3, 4, 6}}}), 422, "unprocessable", "broken_legs");
  const Reply six = post(p, "/api/runs", run_with({{"broken_legs", {1, 2, 3, 4, 5, 6}}}));
  EXPECT_NE(six.body.find("all six legs are broken"), std::string::npos) << six.body;
  const Reply four = post(p, "/api/runs", run_with({{"broken_legs", {1, 3, 4, 6}}}));
  EXPECT_NE(four.body.find("at least three"), std::string::npos) << four.body;
  // Three usable legs is a request the planner answers (here: it cannot stand).
  const std::string id = create_run(p, run_with({{"broken_legs", {1, 2, 3}}}));
  EXPECT_EQ(wait_run_end(p, id)["result"]["status"], "stuck");
}

TEST(HttpInput, StepPauseResumeBodiesAreChecked) {
  TestServer server;
  const int p = server.port();
  const std::string id = create_run(p, run_with({{"mode", "step"}}));
  Reply r = post(p, "/api/runs/" + id + "/step", {{"iterations", 0}});
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(r.field(), "iterations");
  r = post(p, "/api/runs/" + id + "/step", {{"iterations", 10001}});
  EXPECT_EQ(r.field(), "iterations");
  r = post(p, "/api/runs/" + id + "/step", {{"iterations", 3}, {"fast", true}});
  EXPECT_EQ(r.field(), "fast");
  r = post(p, "/api/runs/" + id + "/pause", {{"now", true}});
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(r.field(), "now");
  EXPECT_EQ(send_text(p, "POST", "/api/runs/" + id + "/pause", "", "application/json").status, 200) << "an empty body is {}";
}

TEST(HttpInput, RoutesAndMethods) {
  TestServer server;
  Reply r = get(server.port(), "/api/nothing");
  EXPECT_EQ(r.status, 404);
  EXPECT_EQ(r.code(), "not_found");
  r = del(server.port(), "/api/health");
  EXPECT_EQ(r.status, 405);
  EXPECT_EQ(r.code(), "method_not_allowed");
  EXPECT_EQ(r.header("Allow"), "GET");
  r = post(server.port(), "/api/runs/r1/events", json::object());
  EXPECT_EQ(r.status, 405);
  r = get(server.port(), "/api/runs/r1/step");
  EXPECT_EQ(r.status, 405);
}

TEST(HttpInput, ExceptionsBecomeJson500WithoutTheirText) {
  // The route wrapper and httplib's last-resort handler, driven directly.
  httplib::Request req;
  req.method = "GET";
  req.path = "/x";
  httplib::Response res;
  http::guarded([](const httplib::Request&, httplib::Response&) { throw std::runtime_error("secret detail"); })(req, res);
  EXPECT_EQ(res.status, 500);
  EXPECT_EQ(res.body.find("secret"), std::string::npos);
  EXPECT_NE(res.body.find("\"code\":\"internal\""), std::string::npos);
  httplib::Response res2;
  res2.set_header("EXCEPTION_WHAT", "secret detail");
  http::exception_to_500(req, res2, std::make_exception_ptr(std::logic_error("secret detail")));
  EXPECT_EQ(res2.status, 500);
  EXPECT_EQ(res2.body.find("secret"), std::string::npos);
  EXPECT_FALSE(res2.has_header("EXCEPTION_WHAT"));
  // And through a live server: a throwing route answers a JSON 500, the server goes on.
  http::HardenedServer svr;
  svr.set_exception_handler(http::exception_to_500);
  svr.Get("/boom", [](const httplib::Request&, httplib::Response&) { throw std::runtime_error("secret detail"); });
  const int port = svr.bind_to_any_port("127.0.0.1");
  std::thread t([&] { svr.listen_after_bind(); });
  ASSERT_TRUE(wait_until([&] { return svr.is_running(); }, 5s));
  const RawReply boom = raw_request(port, "GET /boom HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(boom.status(), 500);
  EXPECT_EQ(boom.bytes.find("secret"), std::string::npos);
  svr.begin_stop();
  svr.stop();
  t.join();
}

TEST(HttpInput, HealthStillAnswersAfterAllOfIt) {
  TestServer server;
  const int p = server.port();
  raw_request(p, request("POST /api/runs HTTP/1.1\r\nTransfer-Encoding: chunked\r\n", "ffffffff\r\n"), 200ms);
  raw_request(p, request("POST /api/runs HTTP/1.1\r\nContent-Length: 99999999\r\nContent-Type: application/json\r\n"), 200ms);
  raw_request(p, "GET / HTTP/1.1\r\n" + std::string(20000, 'X') + "\r\n\r\n", 200ms);
  raw_request(p, std::string(100000, '\n'), 200ms);
  send_text(p, "POST", "/api/runs", std::string(100000, '{'), "application/json");
  send_text(p, "POST", "/api/runs", "{\"map\": {\"points\": [[1e308, 1e308]]}, \"method\": \"tripod\"}", "application/json");
  post(p, "/api/runs", run_with({{"broken_legs", {1, 2, 3, 4, 5, 6}}}));
  post(p, "/api/maps/random", {{"count", 100001}});
  const Reply r = get(p, "/api/health");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.json_body["status"], "ok");
}

}  // namespace hexplan::test
