// GET /api/health's `limits`: the values the server was started with (not copies of the
// defaults), and the ones a client plans by are the ones the server enforces.
#include "http_test_util.h"
#include "io/codec_util.h"
#include "terrain/map_spec.h"

#include <cmath>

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
                     {"max_saved_runs", 13},
                     // the map format's limits are the format's, not the server's settings
                     {"map_coordinate_limit_m", io::kCoordinateLimit},
                     {"map_max_shapes", io::kMaxShapes},
                     {"map_max_polygon_vertices", io::kMaxPolygonVertices},
                     {"map_max_points", kMaxMapPoints},
                     {"map_max_random_count", io::kMaxRandomCount}};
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

// The map format's limits a client reads (the map editor checks a map by them before it
// saves) are the ones PUT /api/maps/{name} enforces: a map at each limit is saved, one just
// past it is refused (400 invalid_field) naming the field. Derived from the served numbers alone.
TEST(HttpLimitsApi, TheServedMapLimitsAreTheEnforcedOnes) {
  http::Limits l;
  l.max_body_bytes = 16u << 20;  // room for a map of map_max_points + 1 listed points
  TestServer server(l);
  const json limits = get(server.port(), "/api/health").json_body["limits"];
  for (const char* k : {"map_coordinate_limit_m", "map_max_shapes", "map_max_polygon_vertices", "map_max_points", "map_max_random_count"})
    ASSERT_TRUE(limits.contains(k) && limits[k].is_number()) << k << ": " << limits.dump();
  const double coord = limits["map_coordinate_limit_m"].get<double>();
  const std::size_t shapes = limits["map_max_shapes"].get<std::size_t>();
  const std::size_t vertices = limits["map_max_polygon_vertices"].get<std::size_t>();
  const std::size_t points = limits["map_max_points"].get<std::size_t>();
  const int random_count = limits["map_max_random_count"].get<int>();
  auto saves = [&](const json& m, const std::string& name) {
    const Reply r = put(server.port(), "/api/maps/" + name, m);
    EXPECT_TRUE(r.status == 200 || r.status == 201) << name << ": " << r.status << " " << r.body.substr(0, 300);
  };
  auto refused = [&](const json& m, const std::string& name, const std::string& field) {
    const Reply r = put(server.port(), "/api/maps/" + name, m);
    EXPECT_EQ(r.status, 400) << name << ": " << r.body.substr(0, 300);
    EXPECT_EQ(r.code(), "invalid_field") << name;
    EXPECT_EQ(r.field().rfind(field, 0), 0u) << name << ": field " << r.field() << ", want " << field;
  };
  // coordinates: bounds at +-coord are taken, a bound just past it is not
  json m = small_map();
  m["bounds"] = {{"xmin", -coord}, {"xmax", coord}, {"ymin", -coord}, {"ymax", coord}};
  m["regions"] = json::array({{{"shape", "rect"}, {"min", {-1.5, -1.5}}, {"max", {3, 1.5}}}});
  saves(m, "at-coord");
  m["bounds"]["xmax"] = coord + 1;
  refused(m, "past-coord", "map.bounds");
  // shapes: `shapes` holes are taken, one more is not
  m = small_map();
  json holes = json::array();
  for (std::size_t i = 0; i < shapes; ++i) holes.push_back({{"shape", "circle"}, {"center", {2.5, 1.0}}, {"radius", 0.01}});
  m["holes"] = holes;
  saves(m, "at-shapes");
  m["holes"].push_back({{"shape", "circle"}, {"center", {2.5, 1.0}}, {"radius", 0.01}});
  refused(m, "past-shapes", "map.holes");
  // polygon vertices: a region polygon of `vertices` vertices (a circle's outline) is
  // taken, one of vertices + 1 is not
  auto ring = [](std::size_t n) {
    json v = json::array();
    for (std::size_t i = 0; i < n; ++i) {
      const double a = 2 * M_PI * static_cast<double>(i) / static_cast<double>(n);
      v.push_back({0.5 + 0.4 * std::cos(a), 0.4 * std::sin(a)});
    }
    return v;
  };
  m = small_map();
  m["regions"].push_back({{"shape", "polygon"}, {"vertices", ring(vertices)}});
  saves(m, "at-vertices");
  m["regions"][1]["vertices"] = ring(vertices + 1);
  refused(m, "past-vertices", "map.regions[1].vertices");
  // listed points: a list of `points` passes the format's check of map.points, one more
  // does not (no regions: the points alone; the map with the start pad may then still
  // resolve to one more foothold than the terrain holds, refused naming the map, not its
  // points)
  m = small_map();
  m["regions"] = json::array();
  m["bounds"] = {{"xmin", -1}, {"xmax", 1000}, {"ymin", -1}, {"ymax", 1000}};
  json pts = json::array();
  for (std::size_t i = 0; i < points; ++i) pts.push_back({static_cast<double>(i % 1000) * 0.5, static_cast<double>(i / 1000) * 0.5});
  m["points"] = pts;
  const Reply at_points = put(server.port(), "/api/maps/at-points", m);
  EXPECT_FALSE(at_points.status == 400 && at_points.field().rfind("map.points", 0) == 0) << at_points.body.substr(0, 300);
  m["points"].push_back({999.5, 999.5});
  refused(m, "past-points", "map.points");
  // the random field: count at the limit is taken, one more is not
  const Reply at_random = post(server.port(), "/api/maps/random", {{"count", random_count}, {"seed", 1}});
  EXPECT_EQ(at_random.status, 200) << at_random.body.substr(0, 300);
  const Reply past_random = post(server.port(), "/api/maps/random", {{"count", random_count + 1}, {"seed", 1}});
  EXPECT_EQ(past_random.status, 400) << past_random.body.substr(0, 300);
  EXPECT_EQ(past_random.field(), "count") << past_random.body.substr(0, 300);
}

}  // namespace hexplan::test
