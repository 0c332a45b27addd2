// Every working leg can swing again (docs/model.md §7.5): the constraint on a constructed
// stance with hand-computed margins, the geometry it rests on, and the walk it keeps out of
// the rear-leg trap on a grid that is not the 0.1 m one.
#include "io/files.h"
#include "plan/planner.h"
#include "plan/validate.h"
#include "terrain/families.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace hexplan;

namespace {

constexpr LegMask L(int n) { return leg_bit(n - 1); }

TEST(SwingReach, HullMarginAtLeastAgreesWithTheMarginOfTheHull) {
  // The square of side 2 about the origin, with a point inside that is no hull vertex: the
  // origin's margin is 1 (each side 1 m away); (0.5, 0) is 0.5 from the side x = 1.
  const Vec2 sq[5] = {Vec2(1, 1), Vec2(-1, 1), Vec2(0.2, 0.1), Vec2(-1, -1), Vec2(1, -1)};
  EXPECT_TRUE(hull_margin_at_least(sq, 5, Vec2::Zero(), 0.999));
  EXPECT_FALSE(hull_margin_at_least(sq, 5, Vec2::Zero(), 1.001));
  EXPECT_TRUE(hull_margin_at_least(sq, 5, Vec2(0.5, 0), 0.499));
  EXPECT_FALSE(hull_margin_at_least(sq, 5, Vec2(0.5, 0), 0.501));
  EXPECT_FALSE(hull_margin_at_least(sq, 5, Vec2(3, 0), 0.05));  // outside
  const Vec2 line[3] = {Vec2(-1, 0), Vec2(0, 0), Vec2(1, 0)};
  EXPECT_FALSE(hull_margin_at_least(line, 3, Vec2(0, 0), 0.01));  // collinear: no region
  const Vec2 same[3] = {Vec2(1, 1), Vec2(1, 1), Vec2(1, 1)};
  EXPECT_FALSE(hull_margin_at_least(same, 3, Vec2(1, 1), 0.01));
}

// L3 broken and up, body at the origin, the goal along +x. Feet (checked in the Elspider's
// sectors: coxa ends 0.58 m out at the hip bearings, radius 0.2-0.86 m, +-45 deg):
//   L1 (1.2, 0.5)   from its coxa end (0.502, 0.29): 0.729 m at 16.7 deg (hip 30)
//   L2 (0.4, 1.1)   from (0, 0.58): 0.656 m at 52.4 deg (hip 90)
//   L4 (-1.3, -0.3) from (-0.502, -0.29): 0.798 m at -179.3 deg (hip -150)
//   L5 (0.1, -1.1)  from (0, -0.58): 0.530 m at -79.1 deg (hip -90)
//   L6 (1.2, -0.5)  mirror of L1
// L4 cannot be lifted now: L1 L2 L5 L6 all stand at x >= 0.1, so the COG at x = 0 lies
// outside their polygon. Re-placing L2 at Q = (-0.4, 1.0) (0.580 m at 133.6 deg from its
// coxa end: inside) fixes that. Q's polygons, margins of the COG (distance to the nearest edge):
//   without L4: L5 L6 L1 Q, nearest edge Q-L5: |cross((-0.5, 2.1), (-0.1, 1.1))| / |(-0.5, 2.1)|
//               = 0.34 / 2.1587 = 0.1575 m
//   without L1: Q L4 L5 L6, nearest edge L6-Q: 1.0 / 2.193 = 0.456 m
//   without L2: L1 L4 L5 L6, nearest edge L1-L4: 0.29 / 2.6249 = 0.1105 m (also: L2 can be
//               lifted now, the re-placement is feasible)
//   without L5: L1 Q L4 L6, nearest edge L4-L6: 1.01 / 2.508 = 0.403 m
//   without L6: L1 Q L4 L5, nearest edge L5-L1: 1.37 / 1.9416 = 0.706 m
// all >= BM_min 0.05: with L2 on Q every working leg can be lifted.
struct RearTrap {
  MapSpec map;
  Terrain terrain;
  Robot robot;
  HexState x;
  explicit RearTrap(bool with_q)
      : map(make_map(with_q)), terrain(map, {}), robot(io::load_robot("elspider")) {
    const Vec2 pos[kLegs] = {Vec2(1.2, 0.5), Vec2(0.4, 1.1), Vec2::Zero(), Vec2(-1.3, -0.3), Vec2(0.1, -1.1),
                             Vec2(1.2, -0.5)};
    x.broken = L(3);
    for (int i = 0; i < kLegs; ++i) x.foot[i] = i == 2 ? kNoFoothold : terrain.find(pos[i], 1e-9);
  }
  static MapSpec make_map(bool with_q) {
    MapSpec m;
    m.name = "rear-trap";
    m.start = Vec2::Zero();
    m.goal = Vec2(8, 0);
    m.points = {Vec2(1.2, 0.5), Vec2(0.4, 1.1), Vec2(-1.3, -0.3), Vec2(0.1, -1.1), Vec2(1.2, -0.5)};
    if (with_q) m.points.push_back(Vec2(-0.4, 1.0));
    return m;
  }
};

TEST(SwingReach, ARearLegThatOnlyAReplacedMiddleLegLetsLiftNeedsThatReplacementToBeOffered) {
  const RearTrap c(true);
  const TransitionModel model(c.robot, c.terrain, preset_params("extended"), L(3));
  ASSERT_TRUE(model.swing_reach_applies(c.x));
  for (int i : {0, 1, 3, 4, 5}) ASSERT_NE(c.x.foot[i], kNoFoothold) << "L" << i + 1;
  const Vec2 without_l4[4] = {Vec2(1.2, 0.5), Vec2(0.4, 1.1), Vec2(0.1, -1.1), Vec2(1.2, -0.5)};
  // The edge L2-L5 crosses y = 0 at x = 0.25: the COG is cross((-0.3, -2.2), (-0.4, -1.1)) /
  // |(-0.3, -2.2)| = -0.55 / 2.2204 m outside it.
  EXPECT_NEAR(hull_margin(without_l4, 4, Vec2::Zero()), -0.55 / std::hypot(0.3, 2.2), 1e-9);
  const Vec2 without_l2[4] = {Vec2(1.2, 0.5), Vec2(-1.3, -0.3), Vec2(0.1, -1.1), Vec2(1.2, -0.5)};
  EXPECT_NEAR(hull_margin(without_l2, 4, Vec2::Zero()), 0.29 / std::hypot(2.5, 0.8), 1e-9);
  const Vec2 q_without_l4[4] = {Vec2(1.2, 0.5), Vec2(-0.4, 1.0), Vec2(0.1, -1.1), Vec2(1.2, -0.5)};
  EXPECT_NEAR(hull_margin(q_without_l4, 4, Vec2::Zero()), 0.34 / std::hypot(0.5, 2.1), 1e-9);
  EXPECT_FALSE(model.every_leg_liftable(c.x));
  const FootholdId q = c.terrain.find(Vec2(-0.4, 1.0), 1e-9);
  EXPECT_TRUE(model.every_leg_liftable(c.x, 1, q));
  EXPECT_TRUE(model.every_leg_can_swing(c.x));
  // Reached by a re-placement, the state offers none (§7.2): L4 can then never swing.
  HexState replaced = c.x;
  replaced.replaced = true;
  EXPECT_FALSE(model.every_leg_can_swing(replaced));
  // The re-placement towards the next lift is the one that restores it: L2 to Q.
  std::vector<HexState> next;
  model.successors(c.x, next);
  bool l2_to_q = false;
  for (const HexState& y : next) {
    EXPECT_TRUE(model.every_leg_can_swing(y)) << "a successor from which some working leg cannot swing again";
    l2_to_q = l2_to_q || (y.step == 0 && y.foot[1] == q && y.foot[0] == c.x.foot[0] && y.foot[3] == c.x.foot[3]);
  }
  EXPECT_TRUE(l2_to_q);
}

TEST(SwingReach, WithoutTheFootholdThatLetsTheRearLegLiftTheStanceIsATrap) {
  const RearTrap c(false);
  const TransitionModel model(c.robot, c.terrain, preset_params("extended"), L(3));
  EXPECT_FALSE(model.every_leg_liftable(c.x));
  EXPECT_FALSE(model.every_leg_can_swing(c.x));
  // The paper preset has no re-placements and no sway: the constraint is off there.
  const TransitionModel paper(c.robot, c.terrain, preset_params("paper"), L(3));
  EXPECT_FALSE(paper.swing_reach_applies(c.x));
}

// The four-foot walk (§7.5): L1 and L4 broken and up, body at the origin, the goal along +x.
// Feet, from their coxa ends (0.58 m out at the hip bearings; sectors 0.2-0.86 m, +-45 deg):
//   L2 (0, 1.2)    from (0, 0.58): 0.62 m at 90 deg
//   L5 (0, -1.2)   from (0, -0.58): 0.62 m at -90 deg
//   L6 (1.0, -0.2) from (0.502, -0.29): 0.506 m at 10.2 deg (hip -30, up to 15)
//   L3 either mid-sector at (-0.9, 0.5) (0.450 m at 152.2 deg from (-0.502, 0.29)) or at
//      the rear limit: on the outer arc at 165 deg, less 1 micrometre.
// Lifting L3 needs the COG BM_min inside L2 L5 L6, whose edge L2-L5 is the line x = 0: the
// COG stands on it (margin 0). A sway along +x by l puts it l inside that edge; the other
// edges are then (1.2 - l) / sqrt(2) (L5-L6) and (1.2 - 1.4 l) / 1.7205 (L6-L2) away. How
// far the body can move along +x: L6 leaves its sector's 15 deg edge at 1 - 0.58 cos 30 deg -
// 0.09 / tan 15 deg = 0.162 m (L3 mid-sector: 0.436 m, L2 and L5 0.596 m), where the margin is
// min(0.162, 0.734, 0.566) = 0.162 >= 0.05: L3 can be lifted after one sway. At the rear
// limit, every heading with a forward part (and -90 deg) takes L3 out of its sector at once
// (its radial (-0.966, 0.259) has a positive part along -u); +90 deg keeps the COG on
// x = 0. So L3 cannot be lifted after any sway. Stepping L2 back to Q = (-0.5, 1.2)
// (0.797 m at 128.9 deg: inside) fixes it with no sway: the edge Q-L5 is
// |cross((0.5, -2.4), (0.5, -1.2))| / 2.4515 = 0.2447 m from the COG, the others 0.849 and
// 0.536 m. L2 can be lifted now: the line L3-L6 passes y = 0.1055 at x = 0, 0.1009 m from
// the COG, the other edges of L3 L5 L6 farther. P = (0.3, 1.2) (0.689 m at 64.2 deg) scores
// more by §7.2's rule, 0.7 KM + 0.3 SM' = 0.7 * 0.896 + 0.3 * -0.149 = 0.582 against Q's
// 0.7 * 0.096 + 0.3 * 0.2447 = 0.141 and 0.417 for L2 where it stands, but leaves L3 stuck.
struct FourFeet {
  MapSpec map;
  Terrain terrain;
  Robot robot;
  HexState x;
  static Vec2 l3_at(bool rear) {
    const double a = 165 * M_PI / 180, r = 0.86 - 1e-6;
    return rear ? Vec2(0.58 * std::cos(150 * M_PI / 180) + r * std::cos(a), 0.58 * std::sin(150 * M_PI / 180) + r * std::sin(a))
                : Vec2(-0.9, 0.5);
  }
  explicit FourFeet(bool rear) : map(make_map(rear)), terrain(map, {}), robot(io::load_robot("elspider")) {
    const Vec2 pos[kLegs] = {Vec2::Zero(), Vec2(0, 1.2), l3_at(rear), Vec2::Zero(), Vec2(0, -1.2), Vec2(1.0, -0.2)};
    x.broken = L(1) | L(4);
    for (int i = 0; i < kLegs; ++i) x.foot[i] = i == 0 || i == 3 ? kNoFoothold : terrain.find(pos[i], 1e-9);
  }
  static MapSpec make_map(bool rear) {
    MapSpec m;
    m.name = "four-feet";
    m.start = Vec2::Zero();
    m.goal = Vec2(8, 0);
    m.points = {Vec2(0, 1.2), l3_at(rear), Vec2(0, -1.2), Vec2(1.0, -0.2), Vec2(-0.5, 1.2), Vec2(0.3, 1.2)};
    return m;
  }
};

TEST(SwingReach, WithFourFeetARearLegIsLiftedAfterASwayUnlessItStandsAtItsRearLimit) {
  const Params params = preset_params("extended");
  for (bool rear : {false, true}) {
    SCOPED_TRACE(rear ? "L3 at its rear limit" : "L3 mid-sector");
    const FourFeet c(rear);
    const TransitionModel model(c.robot, c.terrain, params, L(1) | L(4));
    for (int i : {1, 2, 4, 5}) ASSERT_NE(c.x.foot[i], kNoFoothold) << "L" << i + 1;
    ASSERT_TRUE(model.swing_reach_applies(c.x));
    EXPECT_NEAR(model.kinematic_margin(c.x, 5), 1.0 - 0.58 * std::cos(M_PI / 6) - 0.09 / std::tan(15 * M_PI / 180), 1e-9);
    const Vec2 without_l3[3] = {Vec2(0, 1.2), Vec2(0, -1.2), Vec2(1.0, -0.2)};
    EXPECT_NEAR(hull_margin(without_l3, 3, Vec2::Zero()), 0.0, 1e-12);  // on the edge x = 0
    EXPECT_EQ(model.lift_reachable(c.x, 2), !rear);
    const FootholdId q = c.terrain.find(Vec2(-0.5, 1.2), 1e-9);
    EXPECT_TRUE(model.lift_reachable(c.x, 2, 1, q));  // L2 on Q: now
    const Vec2 q_without_l3[3] = {Vec2(-0.5, 1.2), Vec2(0, -1.2), Vec2(1.0, -0.2)};
    EXPECT_NEAR(hull_margin(q_without_l3, 3, Vec2::Zero()), 0.6 / std::hypot(0.5, 2.4), 1e-9);
  }
}

TEST(SwingReach, WithFourFeetTheReplacementTowardsTheNextLiftStepsAMiddleLegBackForARearLegStuck) {
  const FourFeet c(true);
  const TransitionModel model(c.robot, c.terrain, preset_params("extended"), L(1) | L(4));
  const FootholdId q = c.terrain.find(Vec2(-0.5, 1.2), 1e-9), p = c.terrain.find(Vec2(0.3, 1.2), 1e-9);
  ASSERT_NE(q, kNoFoothold);
  ASSERT_NE(p, kNoFoothold);
  std::vector<HexState> next;
  model.successors(c.x, next);
  bool l2_to_q = false, l2_to_p = false;
  for (const HexState& y : next) {
    if (y.step != 0 || y.foot[2] != c.x.foot[2] || y.foot[4] != c.x.foot[4] || y.foot[5] != c.x.foot[5]) continue;
    l2_to_q = l2_to_q || y.foot[1] == q;
    l2_to_p = l2_to_p || y.foot[1] == p;
  }
  EXPECT_TRUE(l2_to_q) << "L2 is stepped back to Q, after which L3 can be lifted";
  EXPECT_FALSE(l2_to_p) << "the better-scoring P leaves L3 stuck";
}

// A walk on a 0.071 m grid (the `flat` family's seed 1001), where without §7.5 a broken L3
// stopped the free gait at 2.14 m and Sliding-MCTS at 5.48 m: with each leg broken in turn
// the free gait, and with L3 or L4 Sliding-MCTS, reach the goal, every state after the first that can
// swing every leg can too, every successor listed from such a state can, and the plan is valid.
TEST(SwingReach, EachLegBrokenInTurnWalksToTheGoalOnAFinerGrid) {
  const MapSpec map = make_family_map("flat", 1001);
  ASSERT_NEAR(map.resolution, 0.071, 1e-12);
  for (Method method : {Method::FreeGait, Method::SlidingMcts})
    for (int leg = 1; leg <= kLegs; ++leg) {
      if (method == Method::SlidingMcts && leg != 3 && leg != 4) continue;  // its trap: the rear legs (time)
      SCOPED_TRACE(std::string(method_info(method).name) + " L" + std::to_string(leg));
      PlanRequest rq;
      rq.map = map;
      rq.robot = io::load_robot("elspider");
      rq.params = preset_params("extended");
      rq.method = method;
      rq.broken = L(leg);
      PlanRun run(rq);
      run.run_to_end();
      const TransitionModel& model = run.model();
      EXPECT_TRUE(run.plan().result.reached_goal) << run.plan().result.reason;
      bool held = false;
      std::vector<HexState> next;
      for (const HexState& x : run.committed()) {
        const bool can = model.every_leg_can_swing(x);
        EXPECT_TRUE(can || !held) << "state " << x.index << " entered from one that could swing every leg";
        held = held || can;
        if (!can || (x.index % 5) != 0) continue;  // (every fifth state: the successors cost a landing each)
        model.successors(x, next);
        for (const HexState& y : next) EXPECT_TRUE(model.every_leg_can_swing(y)) << "from state " << x.index;
      }
      EXPECT_TRUE(held);
      const std::vector<Violation> v = check_plan(run.plan());
      EXPECT_TRUE(v.empty()) << (v.empty() ? "" : v[0].message);
    }
}

}  // namespace
