#include "io/robot_codec.h"


namespace hexplan::io {

using namespace field;

RobotGeometry robot_from_json(const json& j, const std::string& field) {
  // Every dimension is required: a robot file or a plan's robot that lacks one is an error
  // naming it, never the Elspider's value in its place.
  expect_object(j, field);
  known_fields(j, field, {"name", "description", "body_radius", "body_height", "coxa", "thigh", "shank", "foot_radius",
                          "hip_bearing_deg", "workspace_r_min", "workspace_r_max", "workspace_half_angle_deg",
                          "nominal_reach", "swing_clearance"});
  RobotGeometry g;
  g.name = string(require(j, field, "name"), at(field, "name"), 100);
  if (auto it = j.find("description"); it != j.end()) (void)string(*it, at(field, "description"), 2000);
  auto dim = [&](const char* key, double lo, double hi) { return number(require(j, field, key), at(field, key), lo, hi); };
  g.body_radius = dim("body_radius", 0.01, 10);
  g.body_height = dim("body_height", 0.01, 10);
  g.coxa = dim("coxa", 0.0, 10);
  g.thigh = dim("thigh", 0.01, 10);
  g.shank = dim("shank", 0.01, 10);
  g.foot_radius = dim("foot_radius", 0.0, 1);
  g.workspace_r_min = dim("workspace_r_min", 0.0, 10);
  g.workspace_r_max = dim("workspace_r_max", 0.01, 10);
  g.workspace_half_angle_deg = dim("workspace_half_angle_deg", 1, 90);
  g.nominal_reach = dim("nominal_reach", 0.0, 10);
  g.swing_clearance = dim("swing_clearance", 0.0, 10);
  {
    const json& h = require(j, field, "hip_bearing_deg");
    const std::string f = at(field, "hip_bearing_deg");
    if (!h.is_array() || h.size() != kLegs) throw InputError(f, "must be an array of six angles (degrees)");
    for (int i = 0; i < kLegs; ++i) g.hip_bearing_deg[i] = number(h[static_cast<std::size_t>(i)], at(f, static_cast<std::size_t>(i)), -360, 360);
  }
  if (!(g.workspace_r_min < g.workspace_r_max)) throw InputError(at(field, "workspace_r_max"), "must exceed workspace_r_min");
  if (g.nominal_reach < g.workspace_r_min || g.nominal_reach > g.workspace_r_max)
    throw InputError(at(field, "nominal_reach"), "must lie within [workspace_r_min, workspace_r_max]");
  return g;
}

json robot_to_json(const RobotGeometry& g) {
  return {{"name", g.name},
          {"body_radius", g.body_radius},
          {"body_height", g.body_height},
          {"coxa", g.coxa},
          {"thigh", g.thigh},
          {"shank", g.shank},
          {"foot_radius", g.foot_radius},
          {"hip_bearing_deg", g.hip_bearing_deg},
          {"workspace_r_min", g.workspace_r_min},
          {"workspace_r_max", g.workspace_r_max},
          {"workspace_half_angle_deg", g.workspace_half_angle_deg},
          {"nominal_reach", g.nominal_reach},
          {"swing_clearance", g.swing_clearance}};
}

}  // namespace hexplan::io
