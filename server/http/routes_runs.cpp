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

// A run known only from disk (not held by this process): its saved summary with plan,
// checked as it is read (RunStore::load: 500 corrupt_run naming the file otherwise).
std::optional<json> saved_run(Context& ctx, const std::string& id) {
  if (ctx.runs.has(id)) return std::nullopt;
  return ctx.runs.saved(id);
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
      // The run in memory, else the one kept on disk (an ended run outlives the process
      // that made it, so a "continued run" link still opens after a restart).
      const std::string& id = spec.continue_run;
      Plan plan;
      std::string map_name;
      if (auto saved = saved_run(ctx, id)) {
        if (!(*saved)["plan"].is_object())
          throw ApiError(409, "conflict", "continue.run: run " + id + " has no plan (it failed)", "continue.run");
        plan = io::plan_from_json((*saved)["plan"]);
        map_name = saved->value("map", std::string("inline"));
      } else {
        std::shared_ptr<Run> old;
        try {
          old = ctx.runs.get(id);
        } catch (const ApiError& e) {
          throw ApiError(404, "not_found",
                         "continue.run: no run \"" + id + "\" in memory or on disk (the newest " +
                             std::to_string(ctx.limits.max_saved_runs) + " ended runs are kept)",
                         "continue.run");
        }
        if (!old->final_plan(plan, nullptr))
          throw ApiError(409, "conflict", "continue.run: run " + id + " has not ended (cancel it or wait)",
                         "continue.run");
        map_name = old->summary().value("map", std::string("inline"));
      }
      continue_plan(spec, plan, map_name);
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
    const std::string id = req.matches[1];
    if (auto saved = saved_run(ctx, id)) {
      if (tree) (*saved)["tree"] = nullptr;  // the tree is not kept on disk
      return send_json(res, 200, *saved);
    }
    const auto run = ctx.runs.get(id);
    run->touch();
    if (!tree) return send_json(res, 200, run->summary(true, false));
    // The tree is streamed from a copy of its records, counted against the read budget.
    auto ticket = ctx.reads.try_acquire(tree_read_bytes(run->tree_size()));
    if (!ticket) throw busy_error(res, "the tree of run " + id, ctx.limits);
    const auto nodes = run->tree_copy();
    if (nodes) ticket->grow_to(tree_read_bytes(nodes->size()));
    std::string head = dump_json(run->summary(true, false));
    head.pop_back();  // the closing brace: "tree" follows
    head += ",\"tree\":";
    if (!nodes) return res.set_content(head + "null}", "application/json");
    res.status = 200;
    res.set_header("Cache-Control", "no-store");
    auto writer = std::make_shared<TreeColumnsWriter>(nodes);
    auto stage = std::make_shared<int>(0);  // 0: head, 1: columns, 2: done
    // The budget is given back as the last byte goes out (before the client can see the
    // end), not when httplib drops the provider.
    auto held = std::make_shared<std::shared_ptr<ReadBudget::Ticket>>(std::move(ticket));
    res.set_chunked_content_provider("application/json", [&ctx, id, held, writer, stage, head](size_t, httplib::DataSink& sink) {
      if (*stage == 0) {
        *stage = 1;
        if (ctx.limits.test_hook) ctx.limits.test_hook(id, "tree_read");  // the ticket is held
        return sink.write(head.data(), head.size());
      }
      std::string piece;
      if (*stage == 1 && writer->next(piece)) return sink.write(piece.data(), piece.size());
      if (*stage == 1) {
        *stage = 2;
        writer->release();  // the records first: the ticket's end returns their memory
        held->reset();
        if (!sink.write("}", 1)) return false;
      }
      sink.done();
      return true;
    });
  }));
  http.Delete(R"(/api/runs/([^/]+))", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    if (auto saved = saved_run(ctx, req.matches[1]))  // ended: cancel changes nothing
      return send_json(res, 200, {{"id", (*saved)["id"]}, {"status", (*saved)["status"]}});
    const auto run = ctx.runs.get(req.matches[1]);
    run->cancel();
    // 202 when an unusually long iteration is still going: the run ends cancelled at its end.
    const RunStatus status = run->status();
    const bool ended = status != RunStatus::Running && status != RunStatus::Paused;
    json body = {{"id", run->id()}, {"status", run_status_name(status)}};
    if (!ended) body["cancel_pending"] = true;
    send_json(res, ended ? 200 : 202, body);
  }));
  http.Post(R"(/api/runs/([^/]+)/step)", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    if (auto saved = saved_run(ctx, req.matches[1]))
      throw conflict("run " + req.matches[1].str() + " has ended (" + saved->value("status", "") + ")");
    const auto run = ctx.runs.get(req.matches[1]);
    const int n = parse_step_iterations(parse_body(req, ctx.limits, true), ctx.limits);
    send_json(res, 200, run->step(n));
  }));
  http.Post(R"(/api/runs/([^/]+)/pause)", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    if (auto saved = saved_run(ctx, req.matches[1]))
      throw conflict("run " + req.matches[1].str() + " has ended (" + saved->value("status", "") + ")");
    const auto run = ctx.runs.get(req.matches[1]);
    expect_no_fields(req, ctx.limits);
    // Waits (Limits::control_wait) for the iteration in progress to end.
    run->pause();
    if (ctx.limits.test_hook) ctx.limits.test_hook(run->id(), "pause_waited");
    // The answer follows the one snapshot of the run it carries: the worker may pause the
    // run (or end it) after pause() gave up waiting and before the summary is taken, and a
    // 202 "pause_pending" whose status says "paused" would contradict itself. Paused: 200;
    // still running: 202, the run pauses at that iteration's end; ended meanwhile: 409.
    json body = run->summary();
    const std::string status = body.value("status", "");
    if (status != "paused" && status != "running") throw conflict("run " + run->id() + " has ended (" + status + ")");
    const bool paused = status == "paused";
    if (!paused) body["pause_pending"] = true;
    send_json(res, paused ? 200 : 202, body);
  }));
  http.Post(R"(/api/runs/([^/]+)/resume)", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    if (auto saved = saved_run(ctx, req.matches[1]))
      throw conflict("run " + req.matches[1].str() + " has ended (" + saved->value("status", "") + ")");
    const auto run = ctx.runs.get(req.matches[1]);
    expect_no_fields(req, ctx.limits);
    run->resume();
    send_json(res, 200, run->summary());
  }));
  http.Get(R"(/api/runs/([^/]+)/events)", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    serve_events(req, res, ctx.runs.get(req.matches[1]), ctx.streams, ctx.reads, ctx.http, ctx.limits);
  }));

  http.Get(R"(/api/runs/([^/]+)/image\.png)", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
    const std::string id = req.matches[1];
    const auto saved = saved_run(ctx, id);
    const auto run = saved ? nullptr : ctx.runs.get(id);
    const render::View view = render::parse_view(req.has_param("view") ? req.get_param_value("view") : "top");
    const auto size = render::default_size(view);
    const int w = int_param(req, "w", size.first, render::kMinImageSide, render::kMaxImageSide);
    const int h = int_param(req, "h", size.second, render::kMinImageSide, render::kMaxImageSide);
    // A bounded renderer: at most max_renders pictures at once (one GL context serves
    // them in turn); the next is refused at once rather than holding a worker thread.
    struct RenderSlot {
      std::atomic<int>& n;
      ~RenderSlot() { --n; }
    };
    if (++ctx.renders > ctx.limits.max_renders) {
      --ctx.renders;
      res.set_header("Retry-After", "2");
      throw ApiError(503, "busy", "the renderer is already drawing " + std::to_string(ctx.limits.max_renders) +
                                      " pictures; retry shortly");
    }
    const RenderSlot slot{ctx.renders};
    // Only the tree view draws (and copies) the tree. What the picture will hold, measured
    // (memory.h), is counted against the read budget; one that alone passes
    // max_picture_bytes is refused, so a picture never holds more than that.
    const bool draws_tree = view == render::View::Tree && !saved;
    const std::uint64_t tree_nodes = draws_tree ? run->tree_size() : 0;
    const std::size_t bytes = picture_bytes(ctx.limits, tree_nodes, w, h);
    if (bytes > ctx.limits.max_picture_bytes)
      throw unprocessable("w", "a " + std::to_string(w) + "x" + std::to_string(h) + " picture" +
                                   (draws_tree ? " of this " + std::to_string(tree_nodes) + "-node tree" : std::string()) +
                                   " needs about " + std::to_string(bytes >> 20) + " MiB to draw; the server draws at most " +
                                   std::to_string(ctx.limits.max_picture_bytes >> 20) +
                                   " MiB at once (ask for a smaller picture)");
    auto ticket = ctx.reads.try_acquire(bytes);
    if (!ticket) throw busy_error(res, "a picture of run " + id, ctx.limits);
    if (ctx.limits.test_hook) ctx.limits.test_hook(id, "render");  // the render slot is held
    Plan plan;
    std::vector<TreeNodeRecord> tree;
    if (saved) {
      if (!(*saved)["plan"].is_object()) throw conflict("run " + id + " has no plan (it failed)");
      plan = io::plan_from_json((*saved)["plan"]);  // the tree is not kept on disk
    } else if (!run->final_plan(plan, draws_tree ? &tree : nullptr)) {
      throw conflict("run " + id + " has no finished plan yet");
    }
    const int last = static_cast<int>(plan.states.size()) - 1;
    const int step = req.has_param("step") ? int_param(req, "step", last, 0, last) : -1;
    if (view == render::View::Tree && tree.empty())
      throw conflict("run " + id + " holds no search tree (a gait, or the tree was released)");
    const std::string png = render::loaded::plan_png(plan, tree.empty() ? nullptr : &tree, view, step, w, h);
    res.status = 200;
    res.set_header("Cache-Control", "no-store");
    res.set_content(png, "image/png");
  }));
}

}  // namespace hexplan::http
