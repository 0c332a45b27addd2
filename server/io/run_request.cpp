#include "io/run_request.h"

#include "io/fault_codec.h"
#include "io/files.h"
#include "io/params_codec.h"

#include <cmath>

namespace hexplan::io {

namespace {

// A whole number in [lo, hi] (an integer, or a float with no fraction), as every front end
// reads counts and seeds.
std::int64_t whole(const json& j, const std::string& field, std::int64_t lo, std::int64_t hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (j.is_number_integer()) {
    if (j.is_number_unsigned() && j.get<std::uint64_t>() > static_cast<std::uint64_t>(hi))
      throw InputError(field, "must be in " + range);
    const std::int64_t i = j.get<std::int64_t>();
    if (i < lo || i > hi) throw InputError(field, "must be in " + range + ", got " + std::to_string(i));
    return i;
  }
  if (!j.is_number_float()) throw InputError(field, "must be a whole number");
  const double v = j.get<double>();
  if (!std::isfinite(v) || v != std::floor(v)) throw InputError(field, "must be a whole number");
  if (v < static_cast<double>(lo) || v > static_cast<double>(hi)) throw InputError(field, "must be in " + range);
  return static_cast<std::int64_t>(v);
}

}  // namespace

Method method_from_json(const json& j, const std::string& field) {
  if (!j.is_string()) throw InputError(field, "must be a string");
  const auto method = method_from_name(j.get<std::string>());
  if (method) return *method;
  std::string names;
  for (const MethodInfo& m : method_registry()) names += (names.empty() ? "" : ", ") + std::string(m.name);
  throw InputError(field, "unknown method \"" + j.get<std::string>() + "\" (one of: " + names + ")");
}

Params request_params(const json& given, const RequestCaps& caps, const std::string& field) {
  Params p = params_from_json(given, preset_params(kDefaultPreset), field);
  if (caps.max_nodes > 0 && p.max_nodes > caps.max_nodes)
    throw InputError(field + ".max_nodes", "the server allows at most " + std::to_string(caps.max_nodes) + " nodes per run");
  if (caps.max_time_s > 0) {
    if (p.time_limit_s > caps.max_time_s)
      throw InputError(field + ".time_limit_s", "the server allows at most " +
                                                    std::to_string(static_cast<int>(caps.max_time_s)) + " s of planning per run");
    if (p.time_limit_s <= 0) p.time_limit_s = caps.max_time_s;
  }
  if (caps.max_threads > 0 && p.threads > caps.max_threads)
    throw InputError(field + ".threads", "the server runs each search on " + std::to_string(caps.max_threads) +
                                             " thread (runs share the machine; an iteration stays one sample)");
  return p;
}

std::uint64_t seed_from_json(const json& j, const std::string& field) {
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  return static_cast<std::uint64_t>(whole(j, field, 0, std::int64_t{1} << 53));
}

bool step_mode_from_json(const json& j, const std::string& field) {
  if (!j.is_string() || (j.get<std::string>() != "run" && j.get<std::string>() != "step"))
    throw InputError(field, "must be \"run\" or \"step\"");
  return j.get<std::string>() == "step";
}

void check_usable_legs(const FaultSchedule& faults, const std::string& field) {
  int usable = 0;
  for (int i = 0; i < kLegs; ++i) usable += has_leg(faults.ever(), i) ? 0 : 1;
  if (usable == 0) throw UnprocessableRequest(field, "all six legs are broken: the robot cannot stand or walk");
  if (usable < 3)
    throw UnprocessableRequest(field, "only " + std::to_string(usable) +
                                          " legs are usable: a hexapod needs at least three to stand");
}

BuiltRequest build_run_request(const json& body, const std::function<MapSpec()>& resolve_map, const RequestCaps& caps,
                               const std::string& robot) {
  if (!body.is_object()) throw InputError("body", "must be a JSON object");
  BuiltRequest out;
  PlanRequest& rq = out.request;
  auto it = body.find("method");
  if (it == body.end()) throw InputError("method", "is required (see GET /api/methods)");
  rq.method = method_from_json(*it);
  rq.map = resolve_map();
  rq.robot = load_robot(robot);
  it = body.find("params");
  rq.params = request_params(it != body.end() ? *it : json::object(), caps);
  it = body.find("broken_legs");
  if (it != body.end()) rq.broken = broken_from_json(*it, "broken_legs");
  it = body.find("faults");  // [{"leg": 3, "step": 12}]: legs that break mid-walk (docs/model.md §7.3)
  if (it != body.end()) {
    rq.faults = faults_from_json(*it, "faults", FaultSchedule::from_mask(rq.broken));
    rq.broken = rq.faults.at(0);  // the legs broken at the start, also in rq.faults
  }
  check_usable_legs(rq.schedule(), "broken_legs");
  it = body.find("seed");
  if (it != body.end()) rq.seed = seed_from_json(*it);
  it = body.find("mode");
  if (it != body.end()) out.step_mode = step_mode_from_json(*it);
  return out;
}

}  // namespace hexplan::io
