// GET /api/health (with the server's limits), /api/methods, /api/params; the maps: list, get, save, random.
#include "http/server.h"
#include "http/validation.h"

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
          {"max_saved_runs", l.max_saved_runs}};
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
