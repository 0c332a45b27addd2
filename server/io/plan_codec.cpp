#include "io/plan_codec.h"

#include "io/fault_codec.h"
#include "io/map_codec.h"
#include "io/params_codec.h"
#include "io/robot_codec.h"

#include <cmath>

namespace hexplan::io {

using namespace field;

json state_to_json(const StateRecord& s) {
  json feet = json::array();
  for (int i = 0; i < kLegs; ++i) feet.push_back(point_json(s.feet[i]));
  return {{"body", {s.body.x(), s.body.y(), s.yaw}},
          {"feet", feet},
          {"contact", leg_flags_json(s.contact)},
          {"fault", leg_flags_json(s.fault)},
          {"support", s.support ? leg_flags_json(*s.support) : json(nullptr)},
          {"step", s.step},
          {"margin", s.margin}};
}

json result_to_json(const PlanResult& r) {
  return {{"status", status_name(r.status)},
          {"stop", stop_code(r.stop)},
          {"reason", r.reason},
          {"reached_goal", r.reached_goal},
          {"advance", r.advance},
          {"steps", r.steps},
          {"avg_step_length", r.avg_step_length},
          {"mean_margin", r.mean_margin},
          {"planning_time_s", r.planning_time_s},
          {"time_per_step_ms", r.time_per_step_ms},
          {"nodes", r.nodes},
          {"rollouts", r.rollouts},
          {"iterations", r.iterations}};
}

json gait_row_to_json(const GaitRow& row) {
  json legs = json::array();
  for (LegPhase p : row) legs.push_back(leg_phase_name(p));
  return legs;
}

json swing_profile_to_json(const SwingProfile& p) {
  return {{"t", p.t}, {"along", p.along}, {"height", p.height}};
}

json plan_to_json(const Plan& plan) {
  json states = json::array();
  for (const StateRecord& s : plan.states) states.push_back(state_to_json(s));
  json gait = json::array();
  for (const GaitRow& row : gait_chart(plan)) gait.push_back(gait_row_to_json(row));
  return {{"format", "hexplan.plan/1"},
          {"method", method_info(plan.method).name},
          {"seed", plan.seed},
          {"params", params_to_json(plan.params)},
          {"robot", robot_to_json(plan.robot)},
          {"map", map_to_json(plan.map)},
          {"broken_legs", broken_to_json(plan.broken)},
          {"faults", faults_to_json(plan.faults)},
          {"result", result_to_json(plan.result)},
          {"states", states},
          {"gait", gait},
          {"swing_profile", swing_profile_to_json(swing_profile(plan.robot.swing_clearance))}};
}

namespace {

PlanResult result_from_json(const json& r, const std::string& f) {
  expect_object(r, f);
  PlanResult out;
  const std::string st = string(require(r, f, "status"), at(f, "status"), 40);
  bool known = false;
  for (PlanStatus cand : {PlanStatus::Goal, PlanStatus::Stuck, PlanStatus::Budget, PlanStatus::Cancelled, PlanStatus::Running})
    if (st == status_name(cand)) out.status = cand, known = true;
  if (!known)
    throw InputError(at(f, "status"), "must be \"goal\", \"stuck\", \"budget\", \"cancelled\" or \"running\", got \"" + st + "\"");
  // result.stop is absent in plans written before it existed (docs/api.md): those read as
  // "none"; a code that is present must be a known one.
  if (auto s = r.find("stop"); s != r.end()) {
    if (!s->is_string() || !stop_from_code(s->get<std::string>(), out.stop))
      throw InputError(at(f, "stop"), "must be a stop code such as \"reached_goal\" or \"time_limit\" (docs/api.md)");
  }
  out.reason = string(require(r, f, "reason"), at(f, "reason"), 2000);
  out.reached_goal = boolean(require(r, f, "reached_goal"), at(f, "reached_goal"));
  auto num = [&](const char* key, double lo, double hi) { return number(require(r, f, key), at(f, key), lo, hi); };
  out.advance = num("advance", -1e6, 1e6);
  out.steps = static_cast<int>(integer(require(r, f, "steps"), at(f, "steps"), 0, 1000000000));
  out.avg_step_length = num("avg_step_length", -1e6, 1e6);
  out.mean_margin = num("mean_margin", -1e6, 1e6);
  out.planning_time_s = num("planning_time_s", 0, 1e9);
  out.time_per_step_ms = num("time_per_step_ms", 0, 1e12);
  auto count = [&](const char* key) { return static_cast<std::uint64_t>(integer(require(r, f, key), at(f, key), 0, INT64_MAX)); };
  out.nodes = count("nodes");
  out.rollouts = count("rollouts");
  out.iterations = count("iterations");
  return out;
}

StateRecord state_from_json(const json& s, const std::string& f) {
  expect_object(s, f);
  StateRecord r;
  const json& body = require(s, f, "body");
  if (!body.is_array() || body.size() != 3) throw InputError(at(f, "body"), "must be [x, y, yaw]");
  r.body = {number(body[0], at(f, "body") + "[0]"), number(body[1], at(f, "body") + "[1]")};
  r.yaw = number(body[2], at(f, "body") + "[2]", -2 * M_PI, 2 * M_PI);
  const json& feet = require(s, f, "feet");
  if (!feet.is_array() || feet.size() != kLegs) throw InputError(at(f, "feet"), "must hold six points (L1..L6)");
  for (int i = 0; i < kLegs; ++i) r.feet[i] = point(feet[static_cast<std::size_t>(i)], at(at(f, "feet"), static_cast<std::size_t>(i)));
  r.contact = leg_flags(require(s, f, "contact"), at(f, "contact"));
  r.fault = leg_flags(require(s, f, "fault"), at(f, "fault"));
  if (const json& sup = require(s, f, "support"); !sup.is_null()) r.support = leg_flags(sup, at(f, "support"));
  r.step = number(require(s, f, "step"), at(f, "step"), 0, kCoordinateLimit);
  r.margin = number(require(s, f, "margin"), at(f, "margin"), -kCoordinateLimit, kCoordinateLimit);
  return r;
}

}  // namespace

Plan plan_from_json(const json& j) {
  expect_object(j, "plan");
  Plan p;
  if (auto it = j.find("format"); it != j.end() && string(*it, "format") != "hexplan.plan/1")
    throw InputError("format", "must be \"hexplan.plan/1\"");
  const std::string method = string(require(j, "", "method"), "method");
  const auto m = method_from_name(method);
  if (!m) throw InputError("method", "unknown method \"" + method + "\"");
  p.method = *m;
  p.seed = static_cast<std::uint64_t>(integer(require(j, "", "seed"), "seed", 0, INT64_MAX));
  // A plan is checked and drawn with its own robot and parameters, never assumed ones.
  p.params = params_from_json(require(j, "", "params"), {}, "params");
  p.robot = robot_from_json(require(j, "", "robot"), "robot");
  p.map = map_from_json(require(j, "", "map"), "map");
  expand_random(p.map);
  p.broken = broken_from_json(require(j, "", "broken_legs"), "broken_legs");
  if (auto it = j.find("faults"); it != j.end()) {
    p.faults = faults_from_json(*it, "faults");
    if ((p.faults.at(0) | p.broken) != p.faults.at(0))
      throw InputError("broken_legs", "lists a leg that faults does not break at step 0");
  } else {
    p.faults = FaultSchedule::from_mask(p.broken);  // older files: broken_legs are the faults, at step 0
  }
  p.broken = p.faults.at(0);
  p.result = result_from_json(require(j, "", "result"), "result");
  const json& states = require(j, "", "states");
  if (!states.is_array()) throw InputError("states", "must be an array");
  for (std::size_t k = 0; k < states.size(); ++k) p.states.push_back(state_from_json(states[k], at("states", k)));
  // The derived fields: what the states give, or an error (a hand-edited chart must not be
  // shown as if the planner had made it).
  if (auto it = j.find("gait"); it != j.end()) {
    const std::vector<GaitRow> rows = gait_chart(p);
    if (!it->is_array() || it->size() != rows.size())
      throw InputError("gait", "must hold one row per transition (" + std::to_string(rows.size()) + ")");
    for (std::size_t k = 0; k < rows.size(); ++k)
      if ((*it)[k] != gait_row_to_json(rows[k]))
        throw InputError(at("gait", k), "does not match states[" + std::to_string(k + 1) +
                                            "] (it is derived from the states: " + gait_row_to_json(rows[k]).dump() + ")");
  }
  if (auto it = j.find("swing_profile"); it != j.end() && *it != swing_profile_to_json(swing_profile(p.robot.swing_clearance)))
    throw InputError("swing_profile", "does not match the robot's swing_clearance (it is derived from it)");
  return p;
}

}  // namespace hexplan::io
