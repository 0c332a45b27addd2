#pragma once
// The one way to build a plan request (issue 21 item 8): `POST /api/runs` and `hexplan plan`
// both go through build_run_request, so the same request gets the same plan or the same
// error from either. The request is given as the API's JSON body (docs/api.md "POST
// /api/runs"); the command line translates its options to it (plan_commands.cpp: --method,
// --seed, --broken, --fault, --preset and --set become method, seed, broken_legs, faults
// and params) and the errors name the API's fields (e.g. "params.n_samp").
//
// Decided here: the method (a known name), the robot (the server's is elspider; the CLI's
// --robot), the params (the default preset, or params.preset, with the given values over
// it; then the caller's caps), the legs broken at the start and later (broken_legs,
// faults), the "at least three usable legs" rule, the seed (default 1) and the mode.
#include "io/codec_util.h"
#include "plan/planner.h"

#include <functional>
#include <string>

namespace hexplan::io {

// Valid fields that make no sense together (fewer than three usable legs): 422 in the API,
// exit code 2 on the command line, as every InputError.
class UnprocessableRequest : public InputError {
public:
  using InputError::InputError;
};

// What a front end allows beyond the parameter registry's ranges (0: no cap). The server's
// come from its Limits; the command line has none.
struct RequestCaps {
  int max_nodes = 0;        // params.max_nodes at most this
  double max_time_s = 0;    // s; params.time_limit_s at most this, and 0 (none) becomes it
  int max_threads = 0;      // params.threads at most this
};

struct BuiltRequest {
  PlanRequest request;
  bool step_mode = false;  // "mode": "step"
};

// Builds the request from `body`'s members method (required), params, broken_legs, faults,
// seed and mode; the map comes from `resolve_map` (called once, after the method is
// checked). Other members are the caller's to check. Throws InputError naming the field,
// UnprocessableRequest for the leg rule.
BuiltRequest build_run_request(const json& body, const std::function<MapSpec()>& resolve_map, const RequestCaps& caps,
                               const std::string& robot = "elspider");

// The parts, for requests that take some of their fields elsewhere (the API's "continue").
Method method_from_json(const json& j, const std::string& field = "method");
Params request_params(const json& given, const RequestCaps& caps, const std::string& field = "params");
std::uint64_t seed_from_json(const json& j, const std::string& field = "seed");
bool step_mode_from_json(const json& j, const std::string& field = "mode");
// UnprocessableRequest naming `field` unless at least three legs stay usable under `faults`.
void check_usable_legs(const FaultSchedule& faults, const std::string& field);

}  // namespace hexplan::io
