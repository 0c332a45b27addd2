#include "plan/fault_proof.h"

#include "gait/support_state.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace hexplan {

namespace {

// max over the sector's points x of u.x, u a unit vector: attained at one of its four corners
// or, when u's bearing lies within the sector's angle, at the outer arc's point along u (the
// inner arc bulges inwards and has no other extreme point).
double sector_support(const AnnularSector& s, const Vec2& u) {
  double best = -std::numeric_limits<double>::infinity();
  for (double side : {-1.0, 1.0}) {
    const double b = s.heading + side * s.half_angle;
    const Vec2 dir(std::cos(b), std::sin(b));
    best = std::max({best, u.dot(s.apex + s.r_min * dir), u.dot(s.apex + s.r_max * dir)});
  }
  const double off = std::remainder(std::atan2(u.y(), u.x()) - s.heading, 2 * M_PI);
  if (std::abs(off) <= s.half_angle) best = std::max(best, u.dot(s.apex) + s.r_max);
  return best;
}

}  // namespace

double stance_margin_bound(const Robot& robot, LegMask legs, int directions) {
  if (leg_count(legs) < 3) return -std::numeric_limits<double>::infinity();
  double bound = std::numeric_limits<double>::infinity();
  for (int k = 0; k < directions; ++k) {
    const double a = 2 * M_PI * k / directions;
    const Vec2 u(std::cos(a), std::sin(a));
    double h = -std::numeric_limits<double>::infinity();  // the hull's support function along u
    for (int leg = 0; leg < kLegs; ++leg)
      if (has_leg(legs, leg)) h = std::max(h, sector_support(robot.workspace(leg, Vec2::Zero(), 0.0), u));
    bound = std::min(bound, h);
  }
  return bound;
}

double workspace_diameter(const Robot& robot) {
  double d = 0;
  for (int leg = 0; leg < kLegs; ++leg) {
    const AnnularSector s = robot.workspace(leg, Vec2::Zero(), 0.0);
    const double r0 = s.r_min, r1 = s.r_max, h = s.half_angle;
    // A sector's farthest pair of points lies among its corners and arc points: the outer
    // corners (or opposite outer arc points once the angle passes 180 deg), an inner corner
    // and the far outer corner, or the two ends of a bounding ray.
    const double chord = h >= M_PI / 2 ? 2 * r1 : 2 * r1 * std::sin(h);
    const double cross_corners = std::sqrt(r0 * r0 + r1 * r1 - 2 * r0 * r1 * std::cos(std::min(2 * h, M_PI)));
    d = std::max({d, chord, cross_corners, r1 - r0});
  }
  return d;
}

FaultProof prove_goal_unreachable(const Robot& robot, const Plan& plan, LegMask broken, int fault_step,
                                  const StanceCheck& stance, double bm_min) {
  FaultProof p;
  if (plan.result.reached_goal) return p;
  char buf[640];
  if (plan.result.steps == 0 && plan.result.stop == StopReason::CannotStand) {
    p.proven = true;
    p.kind = "cannot-stand";
    p.text = "cannot stand at the start (no support state is feasible, docs/model.md §6.6): " + plan.result.reason;
    return p;
  }
  if (broken == 0 || stance.possible) return p;
  const LegMask working = static_cast<LegMask>(kAllLegs & ~broken);
  const LegMask holders = stance.leg >= 0 ? static_cast<LegMask>(working & ~leg_bit(stance.leg)) : working;
  p.leg = stance.leg;
  p.best_margin = stance.best_margin;
  // With fewer than four working legs every swing leaves fewer than three on the ground.
  p.bound = stance.leg >= 0 ? stance_margin_bound(robot, holders) : -std::numeric_limits<double>::infinity();
  if (!(p.bound < bm_min)) return p;  // the grid's verdict is not confirmed: no proof
  if (fault_step < 0 || static_cast<std::size_t>(fault_step) >= plan.states.size()) return p;  // the fault never struck
  const Vec2 to_goal = plan.map.goal - plan.map.start;
  const double goal_distance = to_goal.norm();
  const double advance = (plan.states[static_cast<std::size_t>(fault_step)].body - plan.map.start).dot(to_goal) / goal_distance;
  const double reach = 2 * workspace_diameter(robot);
  if (!(goal_distance - advance > reach + 1e-6)) return p;  // near enough that no swing may be needed
  p.proven = true;
  p.kind = "stance";
  if (stance.leg >= 0)
    std::snprintf(buf, sizeof buf,
                  "L%d can never swing once the broken legs are up: %s hold the COG at best %.3f m (check_stance grid) "
                  "and at most %.3f m (their workspaces' hull), under BM_min %.3f m (docs/model.md §7.4); from step %d "
                  "the goal is %.3f m ahead, more than the %.3f m (2 workspace diameters) the body can then walk",
                  stance.leg + 1, leg_list(holders).c_str(), p.best_margin, p.bound, bm_min, fault_step,
                  goal_distance - advance, reach);
  else
    std::snprintf(buf, sizeof buf,
                  "%s: once the broken legs are up no working leg can swing (docs/model.md §6.1); from step %d the goal "
                  "is %.3f m ahead, more than the %.3f m (2 workspace diameters) the body can then walk",
                  stance.reason.c_str(), fault_step, goal_distance - advance, reach);
  p.text = buf;
  return p;
}

}  // namespace hexplan
