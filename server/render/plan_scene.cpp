#include "render/plan_scene.h"

#include "io/json_codec.h"
#include "robot/robot.h"

#include <algorithm>
#include <cmath>

namespace hexplan::render {

std::string plan_title(const Plan& plan) {
  std::string t = plan.map.name + " \u00b7 " + method_info(plan.method).title + " \u00b7 seed " + std::to_string(plan.seed);
  if (plan.faults.ever()) t += " \u00b7 broken " + plan.faults.describe();
  return t;
}

int resolve_step(const Plan& plan, int step) {
  const int n = static_cast<int>(plan.states.size());
  if (n == 0) throw io::InputError("states", "the plan has no states to draw");
  if (step == -1) return n - 1;
  if (step < 0 || step >= n)
    throw io::InputError("step", "must be in 0.." + std::to_string(n - 1) + " (the plan has " + std::to_string(n) +
                                     " states), or -1 for the last; got " + std::to_string(step));
  return step;
}

Terrain plan_terrain(const Plan& plan) {
  const Robot robot(plan.robot);
  std::vector<Vec2> pad;
  for (int leg = 0; leg < kLegs; ++leg) pad.push_back(robot.nominal_foothold(leg, plan.map.start, plan.map.start_yaw));
  return Terrain(plan.map, pad);
}

std::vector<Vec2> shape_outline(const Shape& s, int segments) {
  std::vector<Vec2> out;
  switch (s.kind) {
    case Shape::Kind::Rect:
      out = {s.min, Vec2(s.max.x(), s.min.y()), s.max, Vec2(s.min.x(), s.max.y())};
      break;
    case Shape::Kind::Polygon: {
      out = s.vertices;
      double area = 0;
      for (std::size_t i = 0; i < out.size(); ++i) area += cross(out[i], out[(i + 1) % out.size()]);
      if (area < 0) std::reverse(out.begin(), out.end());
      break;
    }
    case Shape::Kind::Circle:
      for (int i = 0; i < segments; ++i) {
        const double a = 2 * M_PI * i / segments;
        out.push_back(s.center + s.radius * Vec2(std::cos(a), std::sin(a)));
      }
      break;
  }
  return out;
}

std::vector<Vec2> feet_of(const StateRecord& s, LegMask legs) {
  std::vector<Vec2> out;
  for (int leg = 0; leg < kLegs; ++leg)
    if (has_leg(legs, leg)) out.push_back(s.feet[static_cast<std::size_t>(leg)]);
  return out;
}

LegPaint leg_paint(const Plan& plan, int step) {
  const StateRecord& s = plan.states[static_cast<std::size_t>(step)];
  const LegMask up = static_cast<LegMask>(s.fault | (kAllLegs & ~s.contact));
  LegPaint p;
  // broken from the start, or broken by `step` and up (a leg broken mid-walk still carries
  // load until it is lifted)
  p.broken = static_cast<LegMask>(plan.broken | plan.faults.at(0) | (plan.faults.at(step) & up));
  p.held = static_cast<LegMask>(up & ~p.broken);
  return p;
}

}  // namespace hexplan::render
