// Maps (list, get, save and reload, refusals, random fields) and the static files of web/.
#include "http_test_util.h"

#include "io/files.h"

namespace hexplan::test {

namespace fs = std::filesystem;

namespace {
std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

TEST(HttpMaps, ListsBuiltInMapsFirst) {
  TestServer server;
  const json list = get(server.port(), "/api/maps").json_body;
  const auto names = io::builtin_map_names();
  ASSERT_EQ(list.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(list[i]["name"], names[i]);
    EXPECT_EQ(list[i]["builtin"], true);
  }
  const json flat = get(server.port(), "/api/maps/flat").json_body;
  EXPECT_EQ(flat["format"], "hexplan.map/1");
  EXPECT_EQ(flat["name"], "flat");
  EXPECT_EQ(io::map_to_json(io::load_map("flat")), flat);
  EXPECT_EQ(get(server.port(), "/api/maps/atlantis").status, 404);
  EXPECT_EQ(get(server.port(), "/api/maps/bad.name").status, 400);
}

TEST(HttpMaps, SaveReloadReplaceAndPlanOnAUserMap) {
  TestServer server;
  const int p = server.port();
  json map = small_map();
  map["description"] = "a test field";
  Reply r = put(p, "/api/maps/my-field_1", map);
  ASSERT_EQ(r.status, 201) << r.body;
  EXPECT_EQ(r.json_body, json({{"name", "my-field_1"}, {"builtin", false}}));
  EXPECT_EQ(files_in(server.maps_dir()), (std::vector<std::string>{".index.json", "my-field_1.json"}))
      << "the map and the list's index; no temporary file left";
  // Reloaded as saved: the map's JSON, with its name set to the one it was saved under.
  json expected = io::map_to_json(io::map_from_json(map, "map"));
  expected["name"] = "my-field_1";
  EXPECT_EQ(get(p, "/api/maps/my-field_1").json_body, expected);
  EXPECT_EQ(io::parse_json(io::read_file(server.maps_dir() / "my-field_1.json")), expected) << "the file holds the whole map";
  const json list = get(p, "/api/maps").json_body;
  EXPECT_EQ(list.back()["name"], "my-field_1");
  EXPECT_EQ(list.back()["builtin"], false);
  EXPECT_EQ(list.back()["description"], "a test field");
  // Replace: 200, the new content.
  map["goal"]["x"] = 1.0;
  r = put(p, "/api/maps/my-field_1", map);
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(get(p, "/api/maps/my-field_1").json_body["goal"]["x"], 1.0);
  // A run on it by name.
  const std::string id = create_run(p, {{"map", "my-field_1"}, {"method", "free-gait"}});
  const json run = wait_run_end(p, id);
  EXPECT_EQ(run["map"], "my-field_1");
  EXPECT_EQ(run["plan"]["map"]["goal"]["x"], 1.0);
}

TEST(HttpMaps, NeverOverABuiltInNeverOutsideTheFolder) {
  TestServer server;
  const int p = server.port();
  const std::string before = io::read_file(io::builtin_maps_dir() / "flat.json");
  Reply r = put(p, "/api/maps/flat", small_map());
  EXPECT_EQ(r.status, 409);
  EXPECT_EQ(r.code(), "conflict");
  EXPECT_EQ(io::read_file(io::builtin_maps_dir() / "flat.json"), before);
  for (const char* name : {"..", "%2e%2e", "a.b", ".hidden", "-dash", "name%00x", "%C3%A9t%C3%A9",
                           "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa"}) {
    r = put(p, std::string("/api/maps/") + name, small_map());
    EXPECT_EQ(r.status, 400) << name << ": " << r.body;
    EXPECT_EQ(r.field(), "name") << name;
  }
  // "%2F" decodes to '/', which no route takes.
  r = put(p, "/api/maps/..%2F..%2Fescape", small_map());
  EXPECT_EQ(r.status, 404);
  EXPECT_TRUE(files_in(server.maps_dir()).empty());
  EXPECT_FALSE(fs::exists(server.temp_dir() / "escape.json"));
  // A bad map is not saved, and the error names the field.
  json bad = small_map();
  bad["bounds"]["xmin"] = "left";
  r = put(p, "/api/maps/bad", bad);
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(r.field(), "map.bounds.xmin");
  EXPECT_TRUE(files_in(server.maps_dir()).empty());
}

TEST(HttpMaps, TheUserMapCountIsCapped) {
  http::Limits limits;
  limits.max_user_maps = 2;
  TestServer server(limits);
  EXPECT_EQ(put(server.port(), "/api/maps/a", small_map()).status, 201);
  EXPECT_EQ(put(server.port(), "/api/maps/b", small_map()).status, 201);
  const Reply r = put(server.port(), "/api/maps/c", small_map());
  EXPECT_EQ(r.status, 422);
  EXPECT_EQ(r.code(), "unprocessable");
  EXPECT_EQ(put(server.port(), "/api/maps/b", small_map()).status, 200) << "replacing is always allowed";
}

TEST(HttpMaps, RandomFieldsAsTheCommandLineMakesThem) {
  TestServer server;
  const Reply r = post(server.port(), "/api/maps/random", {{"count", 50}, {"seed", 7}});
  ASSERT_EQ(r.status, 200) << r.body;
  MapSpec m;
  m.name = "random-50-seed7";
  m.description = "Paper random field (§IV-A): 50 footholds uniform at random, seed 7.";
  m.random = RandomField{50, 7};
  expand_random(m);
  EXPECT_EQ(r.json_body, io::map_to_json(m));
  EXPECT_EQ(r.json_body["points"].size(), 50u);
  EXPECT_EQ(post(server.port(), "/api/maps/random", {{"count", 50}, {"seed", 7}, {"name", "mine"}}).json_body["name"], "mine");
  EXPECT_EQ(post(server.port(), "/api/maps/random", {{"count", 100001}}).field(), "count");
  EXPECT_EQ(post(server.port(), "/api/maps/random", {{"count", -1}}).field(), "count");
  EXPECT_EQ(post(server.port(), "/api/maps/random", {{"seed", -3}}).field(), "seed");
  EXPECT_EQ(post(server.port(), "/api/maps/random", {{"density", 3}}).field(), "density");
}

TEST(HttpStatic, ServesWebFilesWithTheirTypesAndNothingElse) {
  TestServer server;
  const int p = server.port();
  Reply r = get(p, "/");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.header("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(r.body.find("<title>hexplan</title>"), std::string::npos);
  EXPECT_EQ(get(p, "/index.html").body, r.body);
  EXPECT_EQ(get(p, "/app.js").header("Content-Type"), "text/javascript; charset=utf-8");
  EXPECT_EQ(get(p, "/style.css").header("Content-Type"), "text/css; charset=utf-8");
  EXPECT_EQ(get(p, "/sub/icon.svg").header("Content-Type"), "image/svg+xml");
  EXPECT_EQ(get(p, "/app.js").header("X-Content-Type-Options"), "nosniff");
  for (const char* path : {"/sub", "/sub/", "/missing.js", "/.secret", "/link.txt", "/sub/../app.js", "/%2e%2e/outside.txt"}) {
    r = get(p, path);
    EXPECT_EQ(r.status, 404) << path;
    EXPECT_EQ(r.code(), "not_found") << path;
    EXPECT_EQ(r.body.find("outside the web folder"), std::string::npos) << path;
  }
  const RawReply raw = raw_request(p, "GET /../outside.txt HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(raw.status(), 404);
  EXPECT_EQ(raw.bytes.find("outside the web folder"), std::string::npos);
  const RawReply head = raw_request(p, "HEAD / HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(head.status(), 200);
  EXPECT_EQ(head.bytes.find("<title>"), std::string::npos) << "HEAD has no body";
  EXPECT_EQ(send_text(p, "POST", "/index.html", "{}", "application/json").status, 404);
}

}  // namespace hexplan::test
