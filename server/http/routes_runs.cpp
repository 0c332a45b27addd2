// The runs: create, list, get, cancel, step, pause, resume, the event stream, the image.
#include "http/server.h"
#include "http/validation.h"

#include "render/renderer.h"

namespace hexplan::http {

namespace {

// A boolean query parameter ("1"/"true"/"0"/"false"; absent: false).
bool flag(const httplib::Request& req, const char* name) {
  if (!req.has_param(name)) return false;
  const std::string v = req.get_param_value(name);
  if (v == "1" || v == "true") return true;
  if (v == "0" || v == "false") return false;
  throw bad_request("must be 1, true, 0 or false", name);
}

int int_param(const httplib::Request& req, const char* name, int fallback, int lo, int hi) {
  if (!req.has_param(name)) return fallback;
  const std::string v = req.get_param_value(name);
  if (v.empty() || v.size() > 9 || v.find_first_not_of("0123456789") != std::string::npos)
    throw bad_request("must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", name);
  const int n = std::stoi(v);
  if (n < lo || n > hi)
    throw bad_request("must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", name);
  return n;
}

// Pause and resume take no fields: an empty body or {}.
void expect_no_fields(const httplib::Request& req, const Limits& limits) {
  const json body = parse_body(req, limits, true);
  expect_object(body, "");
  only_fields(body, "", {});
}

}  // namespace

void add_run_routes(Context& ctx) {
  HardenedServer& http = ctx.http;

  http.Post("/api/runs", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    RunSpec spec = parse_run_spec(parse_body(req, ctx.limits), ctx.maps, ctx.limits);
    if (!spec.continue_run.empty()) {  // replan from state k of an ended run
      std::shared_ptr<Run> old;
      try {
        old = ctx.runs.get(spec.continue_run);
      } catch (const ApiError& e) {
        throw ApiError(404, "not_found", std::string("continue.run: ") + e.what(), "continue.run");
      }
      Plan plan;
      if (!old->final_plan(plan, nullptr))
        throw ApiError(409, "conflict", "continue.run: run " + spec.continue_run + " has not ended (cancel it or wait)",
                       "continue.run");
      continue_plan(spec, plan, old->summary().value("map", std::string("inline")));
    }
    const bool step = spec.step_mode;
    const auto run = ctx.runs.create(std::move(spec));
    res.set_header("Location", "/api/runs/" + run->id());
    send_json(res, 201, {{"id", run->id()}, {"status", run_status_name(run->status())}, {"mode", step ? "step" : "run"}});
  }));
  http.Get("/api/runs", guarded([&ctx](const httplib::Request&, httplib::Response& res) {
    send_json(res, 200, ctx.runs.list());
  }));
  http.Get(R"(/api/runs/([^/]+))", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    const bool tree = flag(req, "tree");
    const auto run = ctx.runs.get(req.matches[1]);
    run->touch();
    send_json(res, 200, run->summary(true, tree));
  }));
  http.Delete(R"(/api/runs/([^/]+))", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    const auto run = ctx.runs.get(req.matches[1]);
    run->cancel();
    // 202 when an unusually long iteration is still going: the run ends at its end.
    const bool ended = run->ended();
    send_json(res, ended ? 200 : 202, {{"id", run->id()}, {"status", run_status_name(run->status())}});
  }));
  http.Post(R"(/api/runs/([^/]+)/step)", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    const auto run = ctx.runs.get(req.matches[1]);
    const int n = parse_step_iterations(parse_body(req, ctx.limits, true), ctx.limits);
    send_json(res, 200, run->step(n));
  }));
  http.Post(R"(/api/runs/([^/]+)/pause)", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    const auto run = ctx.runs.get(req.matches[1]);
    expect_no_fields(req, ctx.limits);
    run->pause();
    send_json(res, 200, run->summary());
  }));
  http.Post(R"(/api/runs/([^/]+)/resume)", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    const auto run = ctx.runs.get(req.matches[1]);
    expect_no_fields(req, ctx.limits);
    run->resume();
    send_json(res, 200, run->summary());
  }));
  http.Get(R"(/api/runs/([^/]+)/events)", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    serve_events(req, res, ctx.runs.get(req.matches[1]), ctx.streams, ctx.http, ctx.limits);
  }));

  http.Get(R"(/api/runs/([^/]+)/image\.png)", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    const auto run = ctx.runs.get(req.matches[1]);
    const render::View view = render::parse_view(req.has_param("view") ? req.get_param_value("view") : "top");
    const auto size = render::default_size(view);
    const int w = int_param(req, "w", size.first, render::kMinImageSide, render::kMaxImageSide);
    const int h = int_param(req, "h", size.second, render::kMinImageSide, render::kMaxImageSide);
    Plan plan;
    std::vector<TreeNodeRecord> tree;
    if (!run->final_plan(plan, &tree)) throw conflict("run " + run->id() + " has no finished plan yet");
    const int last = static_cast<int>(plan.states.size()) - 1;
    const int step = req.has_param("step") ? int_param(req, "step", last, 0, last) : -1;
    if (view == render::View::Tree && tree.empty())
      throw conflict("run " + run->id() + " holds no search tree (a gait, or the tree was released)");
    const std::string png = render::loaded::plan_png(plan, tree.empty() ? nullptr : &tree, view, step, w, h);
    res.status = 200;
    res.set_header("Cache-Control", "no-store");
    res.set_content(png, "image/png");
  }));
}

}  // namespace hexplan::http
