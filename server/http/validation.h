#pragma once
// Checks on what clients send: the request itself (before its body is read: framing,
// encodings, content type, size, ranges, Host) and the JSON bodies of each route (every
// field: type, finite, range, known names). Each failure is an ApiError naming the field.
#include "http/errors.h"
#include "http/limits.h"
#include "http/map_store.h"
#include "plan/planner.h"

#include <set>

namespace hexplan::http {

// The pre-routing check of every request. Returns Handled (with the error written and the
// connection marked to close when the body was left unread) or Unhandled.
//  - a header name with whitespace in it (`Transfer-Encoding : chunked`): 400, closed;
//  - Transfer-Encoding (chunked) and Content-Encoding other than identity: 415;
//  - POST/PUT without Content-Length: 411; Content-Length above the limit: 413; a body on
//    any other method: 400; several or malformed Content-Length headers: 400;
//  - a non-empty body that is not application/json: 415;
//  - a Range header on a non-GET request, or on /api/: 416 (static files judge their own);
//  - when `check_host`, a Host that is not a loopback name: 403 (DNS-rebinding guard);
//  - on /api/, an Origin that is not this server (http:// + Host): 403 forbidden_origin.
httplib::Server::HandlerResponse guard_request(const httplib::Request& req, httplib::Response& res,
                                               const Limits& limits, bool check_host);

// The JSON body of a request: an empty body is `{}` when allow_empty, else 400. Parsed with
// the depth limit; a parse error names where it happened (e.g. "params.n_samp").
json parse_body(const httplib::Request& req, const Limits& limits, bool allow_empty = false);

// Field helpers over a JSON object (`field` is the object's own name, "" for the body).
void expect_object(const json& j, const std::string& field);
void only_fields(const json& obj, const std::string& field, const std::set<std::string>& allowed);
std::int64_t whole_number(const json& j, const std::string& field, std::int64_t lo, std::int64_t hi);
std::uint64_t seed_value(const json& j, const std::string& field);
std::string field_name(const std::string& parent, const std::string& key);

// POST /api/runs.
struct RunSpec {
  PlanRequest request;
  std::string map_name;  // a built-in or saved name, or the inline map's name ("inline" if none)
  bool step_mode = false;
  // "continue": {"run": id, "step": k} (docs/api.md "Replan from a step"): the run goes on
  // from state k of that ended run's plan; resolved by continue_plan().
  std::string continue_run;
  int continue_step = -1;
  FaultSchedule added_faults;  // with continue: the request's faults, each at step >= k
  bool seed_given = false, method_given = false, params_given = false;
};
// The params of a new run from the request's "params" object (docs/api.md): the preset's
// defaults with the given values over them, checked against the server's caps (400 naming
// params.<name>); time_limit_s 0 becomes the server's cap.
Params run_params(const json& given, const Limits& limits);
RunSpec parse_run_spec(const json& body, const MapStore& maps, const Limits& limits);
// With spec.continue_run: takes map, robot (and params, method, seed unless given) from the
// ended run's plan, its states 0..k as the prefix, and its faults up to step k plus the
// added ones. 400 naming continue.step / faults when they do not fit the plan.
void continue_plan(RunSpec& spec, const Plan& old, const std::string& old_map_name);

// POST /api/runs/{id}/step: the iteration count (default 1).
int parse_step_iterations(const json& body, const Limits& limits);

// PUT /api/maps/{name}: 422 naming `field` when the map cannot be resolved into terrain
// (too many footholds, regions and holes past the shape-test limit), with the message a
// run on it would get: every run on such a map is refused, so it is not saved.
void check_map_resolves(const MapSpec& map, const std::string& field = "map");

// POST /api/maps/random: {count, seed, name?} -> the expanded map.
MapSpec parse_random_map(const json& body);

}  // namespace hexplan::http
