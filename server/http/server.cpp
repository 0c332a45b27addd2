#include "http/server.h"

#include "http/errors.h"
#include "http/validation.h"
#include "io/files.h"

#include <regex>

namespace hexplan::http {

namespace {

// The API's routes and their methods, for 405 answers (httplib itself only knows 404).
struct RouteMethods {
  std::regex pattern;
  const char* allow;
};
const std::vector<RouteMethods>& api_routes() {
  static const std::vector<RouteMethods> routes = {
      {std::regex("/api/health"), "GET"},
      {std::regex("/api/methods"), "GET"},
      {std::regex("/api/params"), "GET"},
      {std::regex("/api/legsets"), "GET"},
      {std::regex("/api/maps"), "GET"},
      {std::regex("/api/maps/random"), "GET, PUT, POST"},
      {std::regex("/api/maps/[^/]+"), "GET, PUT, DELETE"},
      {std::regex("/api/runs"), "GET, POST"},
      {std::regex("/api/runs/[^/]+"), "GET, DELETE"},
      {std::regex("/api/runs/[^/]+/(step|pause|resume)"), "POST"},
      {std::regex("/api/runs/[^/]+/(events|image\\.png)"), "GET"},
  };
  return routes;
}

}  // namespace

void answer_no_route(const httplib::Request& req, httplib::Response& res) {
  for (const RouteMethods& r : api_routes())
    if (std::regex_match(req.path, r.pattern)) {
      res.set_header("Allow", r.allow);
      send_error(res, 405, "method_not_allowed", req.method + " " + req.path + ": allowed: " + r.allow);
      return;
    }
  send_error(res, 404, "not_found", "no such route: " + req.method + " " + req.path);
}

Server::Server(ServerConfig config)
    : config_(std::move(config)),
      maps_(config_.maps_dir, config_.limits),
      saved_runs_(config_.maps_dir / ".runs", config_.limits),
      runs_(config_.limits, &saved_runs_),
      streams_(config_.limits.max_streams),
      reads_(config_.limits.big_read_bytes),
      ctx_{config_, config_.limits, http_, maps_, runs_, streams_, reads_, renders_} {
  if (config_.web_dir.empty()) config_.web_dir = io::data_root() / "web";
  const Limits& lim = config_.limits;
  http_.set_worker_threads(lim.max_threads);
  http_.set_connection_limit(lim.max_connections);
  http_.set_payload_max_length(lim.max_body_bytes);
  http_.set_head_byte_limit(lim.max_head_bytes);
  http_.set_request_byte_limit(lim.max_body_bytes + lim.max_head_bytes);
  http_.set_request_deadline(lim.request_deadline);
  http_.set_linger(lim.linger_bytes, lim.linger_time);
  http_.set_socket_options(exclusive_socket_options);
  http_.set_read_timeout(lim.read_timeout);
  http_.set_write_timeout(2, 0);
  http_.set_idle_timeouts(lim.keep_alive_timeout, lim.read_timeout);
  http_.set_keep_alive_max_count(100);
  http_.set_tcp_nodelay(true);
  http_.set_default_headers({{"X-Content-Type-Options", "nosniff"}, {"Referrer-Policy", "no-referrer"}});

  const bool loopback = config_.host == "127.0.0.1" || config_.host == "localhost" || config_.host == "::1";
  http_.set_pre_routing_handler([&lim, loopback](const httplib::Request& req, httplib::Response& res) {
    try {
      return guard_request(req, res, lim, loopback);
    } catch (...) {
      send_error(res, 500, "internal", "internal server error");
      close_after_response(res);
      return httplib::Server::HandlerResponse::Handled;
    }
  });
  // The same guard, asked by the connection loop at a request's head: a body it refuses
  // unread is not waited for.
  http_.set_body_refusal_check([&lim, loopback](const httplib::Request& req) {
    httplib::Response res;
    return guard_request(req, res, lim, loopback) == httplib::Server::HandlerResponse::Handled;
  });
  http_.set_exception_handler(exception_to_500);
  // Errors httplib produces itself (no route, 413, 400 on a bad request line) get JSON
  // bodies; a body our routes wrote stays.
  http_.set_error_handler(httplib::Server::HandlerWithResponse([this, &lim, loopback](const httplib::Request& req,
                                                                                       httplib::Response& res) {
    try {
      if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
      if (res.status == 416) {
        // httplib answers 416 to any Range it cannot parse (`items=0-5`, `bytes=5-1`) before
        // the request is checked or routed. docs/api.md: a Range that is not a byte range
        // (or not a valid one) is ignored. So the request goes on as routed: the checks of
        // every request, then the static route, which serves the whole file (API routes
        // and other methods are 416 by the checks; several ranges 416 by the route).
        res.status = 200;
        if (guard_request(req, res, lim, loopback) == httplib::Server::HandlerResponse::Handled)
          return httplib::Server::HandlerResponse::Handled;
        guarded([this](const httplib::Request& q, httplib::Response& r) { serve_static(ctx_, q, r); })(req, res);
        return httplib::Server::HandlerResponse::Handled;
      }
      // An error httplib found while reading the request (bad request line or headers,
      // oversized body): what follows on the connection cannot be trusted to be framed.
      if (res.status != 404) close_after_response(res);
      if (res.status == 404) {
        answer_no_route(req, res);
      } else if (res.status == 413) {
        send_error(res, 413, "payload_too_large", "body: larger than 1 MiB");
      } else if (res.status == 414) {
        send_error(res, 414, "bad_request", "the request line is longer than 8 KiB");
      } else if (res.status == 416) {
        send_error(res, 416, "range_not_satisfiable", "Range: not satisfiable");
      } else if (res.status >= 500) {
        send_error(res, res.status, "internal", "internal server error");
      } else {
        send_error(res, res.status, "bad_request", "the request could not be read");
      }
    } catch (...) {
    }
    return httplib::Server::HandlerResponse::Handled;
  }));

  add_meta_routes(ctx_);
  add_run_routes(ctx_);
  add_node_routes(ctx_);
  add_static_routes(ctx_);
}

Server::~Server() { stop(); }

int Server::bind() {
  if (config_.port == 0) port_ = http_.bind_to_any_port(config_.host);
  else port_ = http_.bind_to_port(config_.host, config_.port) ? config_.port : -1;
  if (port_ <= 0)
    throw std::runtime_error("cannot listen on " + config_.host + ":" + std::to_string(config_.port) +
                             " (in use, or not an address of this machine)");
  http_.widen_backlog(config_.limits.listen_backlog);
  return port_;
}

void Server::run() {
  if (!stopped_) http_.listen_after_bind();
}

void Server::stop() {
  if (stopped_.exchange(true)) return;
  http_.begin_stop();  // idle connections and stream loops end within one batch interval
  runs_.shutdown();    // cancels runs (ends step requests) and wakes their streams
  http_.stop();        // closes the listener; run() returns once the handlers are done
}

std::string Server::url() const {
  const bool v6 = config_.host.find(':') != std::string::npos;
  return "http://" + (v6 ? "[" + config_.host + "]" : config_.host) + ":" + std::to_string(port_) + "/";
}

}  // namespace hexplan::http
