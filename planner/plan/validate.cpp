#include "plan/validate.h"

#include "terrain/terrain.h"

#include <cmath>
#include <sstream>

namespace hexplan {

namespace {
std::string fmt_point(const Vec2& p) {
  std::ostringstream s;
  s.precision(4);
  s << std::fixed << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}
std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << std::fixed << v;
  return s.str();
}
}  // namespace

std::vector<Violation> check_plan(const Plan& plan) {
  std::vector<Violation> out;
  auto fail = [&](int step, int leg, std::string msg) { out.push_back({step, leg, std::move(msg)}); };
  constexpr double tol = kCheckTolerance;
  if (plan.states.empty()) {
    fail(0, -1, "the plan has no states");
    return out;
  }
  const Robot robot(plan.robot);
  const double yaw = plan.map.start_yaw;
  std::vector<Vec2> pad;
  for (int i = 0; i < kLegs; ++i) pad.push_back(robot.nominal_foothold(i, plan.map.start, yaw));
  const Terrain terrain(plan.map, pad);
  const double bm_min = plan.params.bm_min;
  const bool periodic = plan.method == Method::Tripod || plan.method == Method::Wave;
  std::vector<FootholdId> ids;
  const bool standing = plan.params.fault_standing != 0;
  FaultSchedule faults = plan.faults;  // plan.broken: broken at step 0 (older plan values)
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(plan.broken, i) && faults.step[i] == FaultSchedule::kNever) faults.step[i] = 0;
  const LegMask at_start = faults.at(0);
  // The heading set of the body motion (§7.1), as the model builds it.
  std::vector<double> headings{0.0};
  if (!periodic)
    for (int k = 1; k * plan.params.sway_step_deg <= plan.params.sway_max_deg + 1e-9 && headings.size() + 2 <= 16; ++k) {
      headings.push_back(k * plan.params.sway_step_deg * M_PI / 180.0);
      headings.push_back(-k * plan.params.sway_step_deg * M_PI / 180.0);
    }

  auto ground_margin = [&](const StateRecord& s, LegMask legs, const Vec2& at) {
    std::array<Vec2, kLegs> pts;
    int n = 0;
    for (int i = 0; i < kLegs; ++i)
      if (has_leg(legs, i)) pts[n++] = s.feet[i];
    return stability_margin(convex_hull(pts.data(), n), at);
  };

  // Per-state checks (every state, the start included).
  for (std::size_t k = 0; k < plan.states.size(); ++k) {
    const int step = static_cast<int>(k);
    const StateRecord& s = plan.states[k];
    if (std::abs(s.yaw - yaw) > tol) fail(step, -1, "the body yaw changed (the model is planar)");
    for (int i = 0; i < kLegs; ++i) {
      const bool down = has_leg(s.contact, i);
      if (k == 0 && has_leg(at_start, i) && down && !standing)
        fail(step, i, "leg broken at the start is on the ground (§7.3: up from the start without fault_standing)");
      if (has_leg(s.fault, i) == down) fail(step, i, down ? "leg is on the ground but marked faulty" : "leg is up but not marked faulty");
      if (down) {
        if (terrain.find(s.feet[i], tol) == kNoFoothold)
          fail(step, i, "foot stands at " + fmt_point(s.feet[i]) + ", which is not a terrain foothold");
        for (int j = 0; j < i; ++j)
          if (has_leg(s.contact, j) && (s.feet[j] - s.feet[i]).norm() < tol)
            fail(step, i, "foot shares its foothold with L" + std::to_string(j + 1));
        if (!robot.workspace(i, s.body, yaw).contains(s.feet[i], tol))
          fail(step, i, "foot at " + fmt_point(s.feet[i]) + " is outside its workspace sector");
      } else {
        const Vec2 nominal = robot.nominal_foothold(i, s.body, yaw);
        if ((s.feet[i] - nominal).norm() > tol)
          fail(step, i, "leg is up but its virtual foothold is not its nominal position " + fmt_point(nominal));
      }
    }
    if (k == 0) {
      for (int i = 0; i < kLegs; ++i) {
        if (has_leg(at_start, i) && !standing) continue;
        if (!has_leg(s.contact, i)) fail(0, i, "leg is not on the ground at the start");
        else if ((s.feet[i] - pad[i]).norm() > tol) fail(0, i, "foot is not at its nominal start foothold");
      }
      if ((s.body - plan.map.start).norm() > tol) fail(0, -1, "the body does not start at the map's start");
      if (s.support) fail(0, -1, "states[0] has a support state (it must be null)");
    }
    const double sm = ground_margin(s, s.contact, s.body);
    if (std::abs(sm - s.margin) > 1e-5)
      fail(step, -1, "margin " + fmt(s.margin) + " m differs from the stability margin " + fmt(sm) + " m");
  }

  // Per-transition checks.
  for (std::size_t k = 1; k < plan.states.size(); ++k) {
    const int step = static_cast<int>(k);
    const StateRecord& a = plan.states[k - 1];
    const StateRecord& b = plan.states[k];
    if (!b.support) {
      fail(step, -1, "the transition has no support state");
      continue;
    }
    const LegMask s = *b.support;
    if (leg_count(s) < 3) fail(step, -1, "fewer than three support legs (" + leg_list(s) + ")");
    const Vec2 d = b.body - a.body;
    const Vec2 goal_dir = plan.map.goal - a.body;
    const Vec2 md = goal_dir.norm() > 1e-12 ? Vec2(goal_dir.normalized()) : Vec2(std::cos(yaw), std::sin(yaw));
    bool on_heading = false;  // a straight segment along one heading of the set (§6.2, §7.1)
    for (double h : headings) {
      const Vec2 u(std::cos(h) * md.x() - std::sin(h) * md.y(), std::sin(h) * md.x() + std::cos(h) * md.y());
      on_heading = on_heading || (std::abs(cross(u, d)) <= tol && u.dot(d) >= -tol);
    }
    if (!on_heading)
      fail(step, -1, headings.size() > 1 ? "the body does not move along a heading of the sway set around the goal direction (§7.1)"
                                         : "the body does not move along the motion direction towards the goal (§6.2)");
    // Broken legs (§7.3): a leg broken before the transition is a support leg or is lifted
    // for good; while broken legs stand on the ground the body does not move relative to
    // them: a transition lifts every one of them, or holds them all with the body still.
    const LegMask broken_a = faults.at(step - 1);
    const LegMask down_a = static_cast<LegMask>(broken_a & a.contact);
    for (int i = 0; i < kLegs; ++i)
      if (has_leg(broken_a, i) && has_leg(b.contact, i) && !has_leg(s, i))
        fail(step, i, "broken leg lands after its fault step (§7.3)");
    if (down_a && (s & down_a)) {
      if ((s & down_a) != down_a)
        fail(step, -1, "the transition lifts only some of the broken legs still down (" + leg_list(down_a) + ", §7.3)");
      if (d.norm() > tol)
        fail(step, -1, "the body moves " + fmt(d.norm()) + " m while broken legs " + leg_list(static_cast<LegMask>(s & down_a)) +
                           " carry it as support legs (§7.3: a broken leg on the ground keeps the body still)");
    }
    if (std::abs(d.norm() - b.step) > tol)
      fail(step, -1, "step " + fmt(b.step) + " m differs from the body displacement " + fmt(d.norm()) + " m");
    for (int i = 0; i < kLegs; ++i) {
      if (!has_leg(s, i)) continue;
      if (!has_leg(a.contact, i)) fail(step, i, "support leg was not on the ground before the transition");
      if (!has_leg(b.contact, i)) fail(step, i, "support leg is not on the ground after the transition");
      if ((a.feet[i] - b.feet[i]).norm() > tol) fail(step, i, "support foot moved during the transition");
      const AnnularSector ws = robot.workspace(i, a.body, yaw);
      if (!ws.contains(a.feet[i], tol) || ws.exit_distance(a.feet[i], d.norm() > 0 ? Vec2(-d.normalized()) : Vec2(-md), tol) < d.norm() - tol)
        fail(step, i, "support foot leaves its workspace during the body motion");
    }
    for (const auto& [pose, when] : {std::pair<Vec2, const char*>{a.body, "before"}, {b.body, "after"}}) {
      const double sm = ground_margin(a, s, pose);
      if (sm < bm_min - tol)
        fail(step, -1, std::string("COG stability margin ") + fmt(sm) + " m in the support polygon is below BM_min " +
                           fmt(bm_min) + " m " + when + " the motion");
    }
    // A leg held up without being broken needs an empty (or fully occupied) workspace.
    for (int i = 0; i < kLegs; ++i) {
      if (has_leg(b.contact, i) || has_leg(broken_a, i)) continue;
      ids.clear();
      terrain.query(robot.workspace(i, b.body, yaw), ids);
      for (FootholdId id : ids) {
        const Vec2& p = terrain.foothold(id);
        bool occupied = false;
        for (int j = 0; j < kLegs; ++j) occupied = occupied || (has_leg(b.contact, j) && (b.feet[j] - p).norm() < tol);
        if (!occupied) {
          fail(step, i, "leg is held up although its workspace holds the free foothold " + fmt_point(p));
          break;
        }
      }
    }
    if (!periodic) {  // null actions are never taken by the expert or the MCTS methods
      const double eps = plan.params.progress_eps;
      bool null_action = d.norm() < eps;
      for (int i = 0; i < kLegs && null_action; ++i)
        null_action = has_leg(a.contact, i) == has_leg(b.contact, i) && (a.feet[i] - b.feet[i]).norm() < eps;
      if (null_action) fail(step, -1, "null action: nothing moved and no contact changed");
    }
  }
  return out;
}

}  // namespace hexplan
