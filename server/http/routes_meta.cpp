// GET /api/health (with the server's limits), /api/methods, /api/params, /api/legsets;
// the maps: list, get, save, random.
#include "http/server.h"
#include "http/validation.h"
#include "io/codec_util.h"
#include "io/files.h"
#include "gait/stance.h"
#include "geometry/polygon.h"
#include "terrain/map_spec.h"

#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace hexplan::http {

namespace {

// The limits a client plans by (docs/api.md "GET /api/health"): the values this server was
// started with, so a page never copies them. Durations in seconds.
json limits_json(const Limits& l) {
  return {{"max_active_runs", l.max_active_runs},
          {"max_time_s", l.max_time_s},
          {"max_nodes", l.max_nodes},
          {"max_run_threads", l.max_run_threads},
          {"max_step_iterations", l.max_step_iterations},
          {"max_streams", l.max_streams},
          {"max_body_bytes", l.max_body_bytes},
          {"max_json_depth", l.max_json_depth},
          {"max_finished_runs", l.max_finished_runs},
          {"finished_ttl_s", l.finished_ttl.count()},
          {"idle_ttl_s", l.idle_ttl.count()},
          {"max_user_maps", l.max_user_maps},
          {"max_saved_runs", l.max_saved_runs},
          // the map format's limits, the constants the map validation uses (io/codec_util.h,
          // io/map_codec.cpp; terrain/map_spec.h): the map editor checks a map by them
          {"map_coordinate_limit_m", io::kCoordinateLimit},
          {"map_max_shapes", io::kMaxShapes},
          {"map_max_polygon_vertices", io::kMaxPolygonVertices},
          {"map_max_points", kMaxMapPoints},
          {"map_max_random_count", io::kMaxRandomCount}};
}

// ---- GET /api/legsets: what a set of broken legs allows (docs/api.md) ------------------

json leg_numbers(LegMask legs) {
  json out = json::array();
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(legs, i)) out.push_back(i + 1);
  return out;
}
json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// One set of broken legs, for the server's robot at `bm_min`: whether the robot can stand
// with them up from the start (docs/model.md §6.6: the usable legs at their nominal
// footholds hold the COG at least bm_min inside, as the start state's widest support state
// must), and whether it can walk (§7.4: the planner's check_stance, which the support-state
// feasibility of every run uses).
json legset_json(const Robot& robot, LegMask broken, double bm_min) {
  const LegMask working = static_cast<LegMask>(kAllLegs & ~broken);
  json stand;
  {
    std::vector<Vec2> feet;
    for (int i = 0; i < kLegs; ++i)
      if (has_leg(working, i)) feet.push_back(robot.nominal_foothold(i, Vec2::Zero(), 0.0));
    const int n = static_cast<int>(feet.size());
    const double m = n >= 3 ? hull_margin(feet.data(), n, Vec2::Zero()) : -std::numeric_limits<double>::infinity();
    stand = {{"possible", n >= 3 && m >= bm_min}, {"usable", leg_numbers(working)}, {"margin", finite_or_null(m)}};
  }
  const StanceCheck c = check_stance(robot, working, bm_min);
  json walk = {{"possible", c.possible}, {"leg", nullptr}, {"holders", json::array()}, {"margin", nullptr}, {"reason", c.reason}};
  if (!c.possible && c.leg >= 0) {
    walk["leg"] = c.leg + 1;
    walk["holders"] = leg_numbers(static_cast<LegMask>(working & ~leg_bit(c.leg)));
    walk["margin"] = finite_or_null(c.best_margin);
  }
  return {{"broken", leg_numbers(broken)}, {"working", leg_numbers(working)}, {"stand", stand}, {"walk", walk}};
}

// "1,3" -> the mask of legs 1 and 3 (each 1-6, once).
LegMask parse_leg_set(const std::string& v) {
  LegMask m = 0;
  std::size_t i = 0;
  const char* why = "must be leg numbers 1-6, comma-separated, each once (e.g. 1,4)";
  if (v.empty() || v.size() > 11) throw bad_request(why, "broken");
  while (i < v.size()) {
    if (v[i] < '1' || v[i] > '6') throw bad_request(why, "broken");
    const LegMask bit = leg_bit(v[i] - '1');
    if (m & bit) throw bad_request(why, "broken");
    m = static_cast<LegMask>(m | bit);
    ++i;
    if (i < v.size() && (v[i] != ',' || i + 1 == v.size())) throw bad_request(why, "broken");
    if (i < v.size()) ++i;
  }
  return m;
}

double parse_bm_min(const httplib::Request& req) {
  // the parameter registry's range and default (the default preset's, as a run's)
  const ParamInfo* p = find_param("bm_min");
  if (!p) throw std::logic_error("bm_min is not in the parameter registry");
  std::ostringstream range;
  range << "must be a number in [" << p->min_value << ", " << p->max_value << "] (m)";
  const std::string why = range.str();
  if (!req.has_param("bm_min")) return p->default_value;
  const double lo = p->min_value, hi = p->max_value;
  const std::string v = req.get_param_value("bm_min");
  if (v.empty() || v.size() > 32) throw bad_request(why, "bm_min");
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (end != v.c_str() + v.size() || !std::isfinite(x) || x < lo || x > hi) throw bad_request(why, "bm_min");
  return x;
}

// Every set at one bm_min takes about a second of check_stance: kept, per bm_min (a few).
json all_legsets(const Robot& robot, double bm_min) {
  static std::mutex mu;
  static std::map<double, json> cache;
  std::lock_guard<std::mutex> lock(mu);
  if (auto it = cache.find(bm_min); it != cache.end()) return it->second;
  json sets = json::array();
  for (int m = 1; m <= kAllLegs; ++m) sets.push_back(legset_json(robot, static_cast<LegMask>(m), bm_min));
  if (cache.size() >= 16) cache.erase(cache.begin());
  return cache.emplace(bm_min, std::move(sets)).first->second;
}

const Robot& server_robot() {
  static const Robot robot(io::load_robot("elspider"));
  return robot;
}

}  // namespace

void add_meta_routes(Context& ctx) {
  HardenedServer& http = ctx.http;

  http.Get("/api/health", guarded([&ctx](const httplib::Request&, httplib::Response& res) {
    send_json(res, 200, {{"status", "ok"}, {"version", "0.1"}, {"runs", ctx.runs.active()}, {"streams", ctx.streams.open()},
                         {"limits", limits_json(ctx.limits)}});
  }));
  http.Get("/api/methods", guarded([](const httplib::Request&, httplib::Response& res) {
    send_json(res, 200, io::method_registry_json());
  }));
  http.Get("/api/params", guarded([](const httplib::Request&, httplib::Response& res) {
    send_json(res, 200, io::param_registry_json());
  }));

  // What sets of broken legs allow, for the server's robot: GET /api/legsets[?bm_min=M]
  // [&broken=1,3]: every non-empty set (63), or the one named (docs/api.md).
  http.Get("/api/legsets", guarded([](const httplib::Request& req, httplib::Response& res) {
    for (const auto& [name, value] : req.params)
      if (name != "bm_min" && name != "broken") throw bad_request("unknown query parameter (bm_min, broken)", name);
    const double bm_min = parse_bm_min(req);
    const Robot& robot = server_robot();
    json sets = req.has_param("broken") ? json::array({legset_json(robot, parse_leg_set(req.get_param_value("broken")), bm_min)})
                                        : all_legsets(robot, bm_min);
    send_json(res, 200, {{"robot", "elspider"}, {"bm_min", bm_min}, {"sets", std::move(sets)}});
  }));

  http.Get("/api/maps", guarded([&ctx](const httplib::Request&, httplib::Response& res) {
    send_json(res, 200, ctx.maps.list());
  }));
  http.Get(R"(/api/maps/([^/]+))", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    const std::string name = req.matches[1];
    const auto map = ctx.maps.find(name, "name");
    if (!map) throw not_found("no built-in or saved map \"" + name + "\" (see GET /api/maps)");
    send_json(res, 200, io::map_to_json(*map));
  }));
  http.Put(R"(/api/maps/([^/]+))", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    const std::string name = req.matches[1];
    check_map_name(name, "name");
    const MapSpec map = io::map_from_json(parse_body(req, ctx.limits), "map");
    check_map_resolves(map);
    const bool created = ctx.maps.save(name, map);
    send_json(res, created ? 201 : 200, {{"name", name}, {"builtin", false}});
  }));
  http.Delete(R"(/api/maps/([^/]+))", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    const std::string name = req.matches[1];
    ctx.maps.remove(name);
    send_json(res, 200, {{"name", name}, {"deleted", true}});
  }));
  http.Post("/api/maps/random", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    send_json(res, 200, io::map_to_json(parse_random_map(parse_body(req, ctx.limits, true))));
  }));
}

}  // namespace hexplan::http
