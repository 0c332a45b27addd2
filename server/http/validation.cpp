#include "http/validation.h"

#include "http/connection.h"
#include "io/files.h"
#include "io/run_request.h"
#include "robot/robot.h"
#include "terrain/terrain.h"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace hexplan::http {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// "application/json" with an optional "; charset=utf-8".
bool is_json_type(const std::string& value) {
  const std::string v = lower(value);
  const auto semi = v.find(';');
  if (trim(v.substr(0, semi)) != "application/json") return false;
  if (semi == std::string::npos) return true;
  const std::string param = trim(v.substr(semi + 1));
  return param.empty() || param == "charset=utf-8" || param == "charset=\"utf-8\"";
}

bool loopback_host(const std::string& host_header) {
  std::string h = lower(trim(host_header));
  if (!h.empty() && h[0] == '[') {
    const auto close = h.find(']');
    if (close == std::string::npos) return false;
    h = h.substr(1, close - 1);
  } else {
    h = h.substr(0, h.find(':'));
  }
  return h == "127.0.0.1" || h == "localhost" || h == "::1" || h == "0.0.0.0";
}

httplib::Server::HandlerResponse refuse(httplib::Response& res, bool body_unread, int status, const char* code,
                                        const std::string& message) {
  send_error(res, status, code, message);
  if (body_unread) close_after_response(res);
  return httplib::Server::HandlerResponse::Handled;
}

}  // namespace

httplib::Server::HandlerResponse guard_request(const httplib::Request& req, httplib::Response& res,
                                               const Limits& limits, bool check_host) {
  using HR = httplib::Server::HandlerResponse;
  const bool chunked = req.has_header("Transfer-Encoding");
  const std::size_t length_headers = req.get_header_value_count("Content-Length");
  const std::string length_text = req.get_header_value("Content-Length");
  const bool body_unread = chunked || (length_headers > 0 && length_text != "0");

  // RFC 9112 §5.1: no whitespace between a field name and its colon, and a server must
  // reject a request with it (400). httplib would keep "Transfer-Encoding " as another
  // header's name, so a chunked body would be read as no body, and its bytes as the next
  // request. The framing cannot be trusted: the connection closes.
  for (const auto& [name, value] : req.headers)
    if (name.find_first_of(" \t") != std::string::npos)
      return refuse(res, true, 400, "bad_request",
                    "the header \"" + name + "\" has whitespace in its name (before the colon), which is not allowed");
  if (chunked)
    return refuse(res, true, 415, "unsupported_media_type",
                  "Transfer-Encoding: request bodies must be sent with a Content-Length, not chunked");
  if (req.has_header("Content-Encoding") && lower(trim(req.get_header_value("Content-Encoding"))) != "identity")
    return refuse(res, true, 415, "unsupported_media_type", "Content-Encoding: compressed request bodies are not accepted");
  if (length_headers > 1) return refuse(res, true, 400, "bad_request", "Content-Length: given more than once");

  std::uint64_t length = 0;
  if (length_headers == 1) {
    if (length_text.empty() || length_text.size() > 18 ||
        !std::all_of(length_text.begin(), length_text.end(), [](unsigned char c) { return std::isdigit(c); }))
      return refuse(res, true, 400, "bad_request", "Content-Length: must be a whole number of bytes");
    length = std::stoull(length_text);
  }
  const bool takes_body = req.method == "POST" || req.method == "PUT" || req.method == "PATCH";
  if (takes_body && length_headers == 0)
    return refuse(res, true, 411, "length_required", "Content-Length: required on " + req.method + " (send {} for no fields)");
  if (!takes_body && length > 0) return refuse(res, true, 400, "bad_request", req.method + " requests take no body");
  if (length > limits.max_body_bytes)
    return refuse(res, true, 413, "payload_too_large",
                  "body: larger than " + std::to_string(limits.max_body_bytes) + " bytes (1 MiB)");
  if (length > 0 && !is_json_type(req.get_header_value("Content-Type")))
    return refuse(res, true, 415, "unsupported_media_type",
                  "Content-Type: must be application/json, got \"" + req.get_header_value("Content-Type") + "\"");

  if (req.has_header("Range")) {
    if (req.method != "GET" && req.method != "HEAD")
      return refuse(res, body_unread, 416, "range_not_satisfiable", "Range: only GET requests take a range");
    if (req.path.rfind("/api/", 0) == 0)
      return refuse(res, body_unread, 416, "range_not_satisfiable", "Range: API responses are not served in parts");
  }
  if (check_host && req.has_header("Host") && !loopback_host(req.get_header_value("Host")))
    return refuse(res, body_unread, 403, "forbidden_host",
                  "Host: this server answers only to loopback names (127.0.0.1, localhost, [::1])");
  // A browser names the page that made a request in Origin. The API answers only its own
  // pages (Origin = this server, as the Host header names it) or clients that send no
  // Origin (curl, scripts): a page of another site cannot drive runs, even with no body
  // (no Content-Type to trigger a preflight), nor start large reads.
  if (req.has_header("Origin") && (req.path.rfind("/api/", 0) == 0 || req.path == "/api")) {
    const std::string origin = lower(trim(req.get_header_value("Origin")));
    const std::string own = "http://" + lower(trim(req.get_header_value("Host")));
    if (req.get_header_value_count("Origin") > 1 || !req.has_header("Host") || origin != own)
      return refuse(res, body_unread, 403, "forbidden_origin",
                    "Origin: \"" + req.get_header_value("Origin") + "\" is not this server's page (" + own +
                        "); the API answers its own front end and clients that send no Origin");
  }
  return HR::Unhandled;
}

std::string field_name(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

json parse_body(const httplib::Request& req, const Limits& limits, bool allow_empty) {
  if (req.body.empty()) {
    if (allow_empty) return json::object();
    throw bad_request("the request needs a JSON body", "body");
  }
  // One linear pass (io::read_json) with the depth limit; a parse error names the field
  // where it happened.
  json out;
  io::JsonReadError err;
  if (io::read_json(req.body, limits.max_json_depth, out, err)) return out;
  const std::string where = err.where.empty() ? std::string("body") : err.where;
  switch (err.kind) {
    case io::JsonReadError::Kind::TooDeep:
      throw bad_request("is nested deeper than " + std::to_string(limits.max_json_depth) + " levels", "body");
    case io::JsonReadError::Kind::NumberOverflow:
      throw invalid_field(where, "must be a finite number (number overflow)");
    case io::JsonReadError::Kind::DuplicateKey:
      throw invalid_field(where, "is given more than once (each key may appear once in an object)");
    case io::JsonReadError::Kind::Syntax:
      break;
  }
  throw bad_request("is not valid JSON (" + err.detail + ")", where);
}

void expect_object(const json& j, const std::string& field) {
  if (!j.is_object()) throw invalid_field(field.empty() ? "body" : field, "must be a JSON object");
}

void only_fields(const json& obj, const std::string& field, const std::set<std::string>& allowed) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (allowed.count(it.key())) continue;
    std::string list;
    for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw invalid_field(field_name(field, it.key()), "is not a known field (known: " + list + ")");
  }
}

std::int64_t whole_number(const json& j, const std::string& field, std::int64_t lo, std::int64_t hi) {
  double v = 0;
  if (j.is_number_integer()) {
    if (j.is_number_unsigned() && j.get<std::uint64_t>() > static_cast<std::uint64_t>(hi))
      throw invalid_field(field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    const std::int64_t i = j.get<std::int64_t>();
    if (i < lo || i > hi)
      throw invalid_field(field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(i));
    return i;
  }
  if (!j.is_number_float()) throw invalid_field(field, "must be a whole number");
  v = j.get<double>();
  if (!std::isfinite(v) || v != std::floor(v)) throw invalid_field(field, "must be a whole number");
  if (v < static_cast<double>(lo) || v > static_cast<double>(hi))
    throw invalid_field(field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<std::int64_t>(v);
}

std::uint64_t seed_value(const json& j, const std::string& field) { return io::seed_from_json(j, field); }

namespace {
// The server's caps on a run's params (Limits), for the request builder.
io::RequestCaps run_caps(const Limits& limits) {
  io::RequestCaps caps;
  caps.max_nodes = limits.max_nodes;
  caps.max_time_s = limits.max_time_s;
  caps.max_threads = limits.max_run_threads;
  return caps;
}
}  // namespace

// A run's params: the preset's defaults (the extended model unless params.preset says
// otherwise), the given values over them, then the server's caps (io::request_params).
Params run_params(const json& given, const Limits& limits) { return io::request_params(given, run_caps(limits)); }

namespace {

// The members params, broken_legs and faults are optional, and given as null they are not
// "absent": the client meant something, and a mistake must not become the default.
void refuse_nulls(const json& body) {
  const std::pair<const char*, const char*> members[] = {
      {"params", "an object of parameters"},
      {"broken_legs", "an array of leg numbers 1-6"},
      {"faults", "an array of {\"leg\": 1-6, \"step\": k}"}};
  for (const auto& [key, what] : members) {
    auto it = body.find(key);
    if (it != body.end() && it->is_null())
      throw invalid_field(key, std::string("must be ") + what + ", not null (leave it out for the default)");
  }
}

}  // namespace

RunSpec parse_run_spec(const json& body, const MapStore& maps, const Limits& limits) {
  expect_object(body, "");
  only_fields(body, "", {"map", "method", "params", "broken_legs", "faults", "seed", "mode", "continue"});
  refuse_nulls(body);
  RunSpec spec;
  PlanRequest& rq = spec.request;

  auto it = body.find("continue");
  if (it != body.end()) {
    expect_object(*it, "continue");
    only_fields(*it, "continue", {"run", "step"});
    const auto run = it->find("run");
    if (run == it->end() || !run->is_string() || run->get<std::string>().empty())
      throw invalid_field("continue.run", "is required: the id of an ended run (e.g. \"r1\")");
    const auto step = it->find("step");
    if (step == it->end()) throw invalid_field("continue.step", "is required: the plan state to replan from");
    spec.continue_run = run->get<std::string>();
    spec.continue_step = static_cast<int>(whole_number(*step, "continue.step", 0, 10000));
    for (const char* f : {"map", "broken_legs"})
      if (body.contains(f))
        throw invalid_field(f, "comes from the continued run (continue.run); leave it out");
    // params given with continue are the new run's, read as for a run from the start
    // (over the preset's defaults); absent, the continued run's params are kept.
    it = body.find("params");
    spec.params_given = it != body.end();
    if (spec.params_given) rq.params = run_params(*it, limits);
    auto mode = body.find("mode");
    if (mode != body.end()) spec.step_mode = io::step_mode_from_json(*mode);
    it = body.find("faults");
    if (it != body.end()) spec.added_faults = io::faults_from_json(*it, "faults");
    it = body.find("seed");
    spec.seed_given = it != body.end();
    if (spec.seed_given) rq.seed = seed_value(*it, "seed");
  }
  spec.method_given = body.contains("method");

  it = body.find("method");
  if (it == body.end() && !spec.continue_run.empty()) return spec;  // the continued run's method
  if (!spec.continue_run.empty()) {
    rq.method = io::method_from_json(*it);
    return spec;
  }
  // A run from the start: the one request builder of the API and the CLI (io/run_request.h)
  // decides method, robot (the server's, elspider), params (with the server's caps),
  // broken_legs, faults, the leg rule, seed and mode; the map is found here.
  const auto resolve_map = [&]() -> MapSpec {
    const auto m = body.find("map");
    if (m == body.end()) throw invalid_field("map", "is required (a map name or a hexplan.map/1 object)");
    if (m->is_string()) {
      const std::string name = m->get<std::string>();
      auto found = maps.find(name, "map");
      if (!found) throw ApiError(404, "not_found", "map: no built-in or saved map \"" + name + "\" (see GET /api/maps)", "map");
      spec.map_name = name;
      return std::move(*found);
    }
    if (m->is_object()) {
      MapSpec inline_map = io::map_from_json(*m, "map");
      spec.map_name = inline_map.name.empty() ? "inline" : inline_map.name;
      return inline_map;
    }
    throw invalid_field("map", "must be a map name or a hexplan.map/1 object");
  };
  try {
    io::BuiltRequest built = io::build_run_request(body, resolve_map, run_caps(limits), "elspider");
    rq = std::move(built.request);
    spec.step_mode = built.step_mode;
  } catch (const io::UnprocessableRequest& e) {
    throw ApiError(422, "unprocessable", e.message(), e.field());
  }
  return spec;
}

void continue_plan(RunSpec& spec, const Plan& old, const std::string& old_map_name) {
  PlanRequest& rq = spec.request;
  const int k = spec.continue_step;
  const int last = static_cast<int>(old.states.size()) - 1;
  if (k > last)
    throw invalid_field("continue.step", "is " + std::to_string(k) + " but run " + spec.continue_run + "'s plan has states 0-" +
                                             std::to_string(last));
  rq.map = old.map;
  rq.robot = old.robot;
  if (!spec.params_given) rq.params = old.params;
  if (!spec.method_given) rq.method = old.method;
  if (!spec.seed_given) rq.seed = old.seed;
  rq.prefix.assign(old.states.begin(), old.states.begin() + k + 1);
  // The faults that struck by step k stay; the old run's later ones are dropped (the user
  // replans from here with the faults they choose).
  FaultSchedule f;
  for (int i = 0; i < kLegs; ++i)
    if (old.faults.step[i] != FaultSchedule::kNever && old.faults.step[i] <= k) f.step[i] = old.faults.step[i];
  for (int i = 0; i < kLegs; ++i) {
    const int s = spec.added_faults.step[i];
    if (s == FaultSchedule::kNever) continue;
    const std::string leg = "L" + std::to_string(i + 1);
    if (s < k)
      throw invalid_field("faults", leg + " breaks at step " + std::to_string(s) + ", before continue.step " +
                                        std::to_string(k) + " (the plan up to there is kept as it was)");
    if (f.step[i] != FaultSchedule::kNever)
      throw invalid_field("faults", leg + " is already broken at step " + std::to_string(f.step[i]) + " of run " +
                                        spec.continue_run);
    f.step[i] = s;
  }
  rq.faults = f;
  rq.broken = f.at(0);
  spec.map_name = old_map_name;
  try {
    io::check_usable_legs(f, "faults");  // the rule of every request (io/run_request.h)
  } catch (const io::UnprocessableRequest& e) {
    throw ApiError(422, "unprocessable", e.message(), e.field());
  }
}

int parse_step_iterations(const json& body, const Limits& limits) {
  expect_object(body, "");
  only_fields(body, "", {"iterations"});
  auto it = body.find("iterations");
  if (it == body.end()) return 1;
  return static_cast<int>(whole_number(*it, "iterations", 1, limits.max_step_iterations));
}

void check_map_resolves(const MapSpec& map, const std::string& field) {
  // As a run's PlanRun resolves it: the map with the start pad of the server's robot.
  const Robot robot(io::load_robot("elspider"));
  std::vector<Vec2> pad;
  for (int i = 0; i < kLegs; ++i) pad.push_back(robot.nominal_foothold(i, map.start, map.start_yaw));
  try {
    const Terrain terrain(map, pad);
  } catch (const std::invalid_argument& e) {
    throw unprocessable(field, e.what());
  }
}

MapSpec parse_random_map(const json& body) {
  expect_object(body, "");
  only_fields(body, "", {"count", "seed", "name"});
  int count = 300;
  std::uint64_t seed = 1;
  if (auto it = body.find("count"); it != body.end())
    count = static_cast<int>(whole_number(*it, "count", 0, io::kMaxRandomCount));
  if (auto it = body.find("seed"); it != body.end()) seed = seed_value(*it, "seed");
  MapSpec m;
  // As `hexplan map random` makes it.
  m.name = "random-" + std::to_string(count) + "-seed" + std::to_string(seed);
  if (auto it = body.find("name"); it != body.end()) {
    if (!it->is_string()) throw invalid_field("name", "must be a string");
    check_map_name(it->get<std::string>(), "name");
    m.name = it->get<std::string>();
  }
  m.description = "Paper random field (§IV-A): " + std::to_string(count) + " footholds uniform at random, seed " +
                  std::to_string(seed) + ".";
  m.random = RandomField{count, seed};
  expand_random(m);
  return m;
}

}  // namespace hexplan::http
