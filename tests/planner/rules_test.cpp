// Rules of the transition model and the stop rules on constructed maps, in the paper preset
// (Params{}), each against a value derived by hand from the Elspider's geometry
// (docs/model.md §2): hips on a circle of 0.40 m, coxa ends C_i at 0.58 m, nominal feet at
// 1.08 m on bearings 30, 90, 150, -150, -90, -30 deg; workspace a sector of radius
// 0.20-0.86 m about C_i, bearing within +-45 deg of the hip bearing.
#include "gait/transition.h"
#include "plan/planner.h"
#include "plan/validate.h"

#include <gtest/gtest.h>

#include "test_maps.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <set>

using namespace hexplan;

namespace {

const double kC30 = std::cos(M_PI / 6);  // cos 30 deg

const SupportOption* find_option(const std::vector<SupportOption>& opts, LegMask s) {
  for (const auto& o : opts)
    if (o.support == s) return &o;
  return nullptr;
}

// The feasible support state s at x (loop rule applied), if any.
std::optional<SupportOption> option_of(const TransitionModel& model, const HexState& x, LegMask s) {
  std::vector<SupportOption> opts;
  model.feasible_supports(x, opts);
  const SupportOption* o = find_option(opts, s);
  return o ? std::optional<SupportOption>(*o) : std::nullopt;
}

// Distance from the origin to the line through a and b (a separate, plain computation).
double line_distance(const Vec2& a, const Vec2& b) {
  return std::abs(a.x() * b.y() - b.x() * a.y()) / (b - a).norm();
}

constexpr LegMask kAllButL2 = kAllLegs & ~leg_bit(1);

}  // namespace

TEST(Rules, AntiLoopDropsTheReachingSupportStateUnlessItMovesTheBody) {
  // docs/model.md §6.1: the support state that reached Φ_k may be used again only if it
  // moves the body by at least progress_eps (0.01 m).
  // Start stance, then the body moved d = KM_1 - 0.005 forward with every foot kept. The
  // front feet L1, L6 keep KM = KM_1 - d = 0.005 m (moving the body by d along +x spends
  // d of the margin), where KM_1 = 0.5 (sqrt 3 - 1) at the nominal stance (model_test).
  // So MS of 111111 and of the tripod L2 L4 L6 is 0.005 m < 0.01 m.
  const Robot robot;
  MapSpec m;
  const Terrain terrain(m, test::start_pad(robot, m));
  const TransitionModel model(robot, terrain, Params{}, 0);
  const double km1 = 0.5 * (std::sqrt(3.0) - 1);
  HexState x = model.start_state();
  x.body = Vec2(km1 - 0.005, 0);
  std::vector<SupportOption> opts;

  x.support = kTripodA;  // reached by another state: both are allowed, MS 0.005
  model.feasible_supports(x, opts);
  ASSERT_NE(find_option(opts, kAllLegs), nullptr);
  ASSERT_NE(find_option(opts, kTripodB), nullptr);
  EXPECT_NEAR(find_option(opts, kAllLegs)->max_step, 0.005, 1e-12);
  EXPECT_NEAR(find_option(opts, kTripodB)->max_step, 0.005, 1e-12);

  x.support = kAllLegs;  // reached by 111111: it may not be used again for 0.005 m
  model.feasible_supports(x, opts);
  EXPECT_EQ(find_option(opts, kAllLegs), nullptr);
  EXPECT_NE(find_option(opts, kTripodB), nullptr);
  model.feasible_supports(x, opts, /*loop_rule=*/false);
  EXPECT_NE(find_option(opts, kAllLegs), nullptr);

  x.support = kTripodB;
  model.feasible_supports(x, opts);
  EXPECT_EQ(find_option(opts, kTripodB), nullptr);
  EXPECT_NE(find_option(opts, kAllLegs), nullptr);

  // At the nominal stance 111111 moves the body KM_1 = 0.366 m >= 0.01 m: allowed again.
  HexState y = model.start_state();
  y.support = kAllLegs;
  model.feasible_supports(y, opts);
  ASSERT_NE(find_option(opts, kAllLegs), nullptr);
  EXPECT_NEAR(find_option(opts, kAllLegs)->max_step, km1, 1e-12);
}

TEST(Rules, NullActionIsASmallBodyMoveWithNoFootMovedAndNoContactChanged) {
  // docs/model.md §6.5: body moves < progress_eps (0.01 m), no foot moves >= 0.01 m, no
  // contact changes.
  const Robot robot;
  MapSpec m;
  m.points.push_back(robot.nominal_foothold(1, Vec2(0.02, 0), 0));  // L2's nominal foot 2 cm ahead
  const Terrain terrain(m, test::start_pad(robot, m));
  const TransitionModel model(robot, terrain, Params{}, 0);
  const HexState x = model.start_state();
  HexState y = x;
  EXPECT_TRUE(model.is_null(x, y));  // nothing moves
  y.body = Vec2(0.009, 0);
  EXPECT_TRUE(model.is_null(x, y));  // 9 mm < 10 mm
  y.body = Vec2(0.011, 0);
  EXPECT_FALSE(model.is_null(x, y));  // 11 mm body move
  y = x;
  y.foot[1] = kNoFoothold;  // L2 lifted: its virtual foot is where it stood, but contact changed
  EXPECT_FALSE(model.is_null(x, y));
  y = x;
  y.foot[1] = terrain.find(robot.nominal_foothold(1, Vec2(0.02, 0), 0), 1e-9);
  ASSERT_NE(y.foot[1], kNoFoothold);
  EXPECT_FALSE(model.is_null(x, y));  // L2 foot moved 2 cm
  // The action space never holds one (§8.4): every successor of the start moves the body
  // or a foot by >= 0.01 m, or changes a contact.
  std::vector<HexState> succ;
  model.successors(x, succ);
  ASSERT_FALSE(succ.empty());
  for (const HexState& s : succ) EXPECT_FALSE(model.is_null(x, s));
}

TEST(Rules, FootholdScoreOrdersTheCandidatesOfASwingLeg) {
  // docs/model.md §6.3: score = 0.7 mean KM of the swing legs + 0.3 SM after landing.
  // Support state "all but L2" with l = 0 at the start stance; L2 may land on its pad point
  // P = (0, 1.08) or on Q = (0.1, 1.08).
  // KM along +x of a foot (a, b) relative to C_2 = (0, 0.58), with b >= 0.2 and the outer
  // circle beyond: the foot moves along -x until it meets the 135 deg ray at (-b, b), so
  // KM = a + b: P (0, 0.5) -> 0.5; Q (0.1, 0.5) -> 0.6 (Q is in the sector: radius 0.51,
  // bearing 78.7 deg).
  // SM: with P, the regular hexagon, every edge at 1.08 cos 30 = 0.935 m; with Q the edges
  // L1-L2 and L2-L3 move, min(0.935, dist(L1 Q), dist(L3 Q)).
  const Robot robot;
  MapSpec m;
  const Vec2 q(0.1, 1.08);
  m.points.push_back(q);
  const Terrain terrain(m, test::start_pad(robot, m));
  const TransitionModel model(robot, terrain, Params{}, 0);
  const HexState x = model.start_state();
  const std::optional<SupportOption> s = option_of(model, x, kAllButL2);
  ASSERT_TRUE(s);
  std::vector<HexState> out;
  ASSERT_TRUE(model.land(x, *s, 0.0, 8, out));
  ASSERT_EQ(out.size(), 2u);  // P and Q: the only points in L2's sector
  const Vec2 l1 = robot.nominal_body(0), l3 = robot.nominal_body(2);
  const double sm_p = 1.08 * kC30;
  const double sm_q = std::min({sm_p, line_distance(l1, q), line_distance(l3, q)});
  const double score_p = 0.7 * 0.5 + 0.3 * sm_p;
  const double score_q = 0.7 * 0.6 + 0.3 * sm_q;
  ASSERT_GT(score_q, score_p);  // 0.693 against 0.631
  EXPECT_EQ(terrain.foothold(out[0].foot[1]), q);
  EXPECT_EQ(out[1].foot[1], x.foot[1]);
  EXPECT_NEAR(out[0].margin, sm_q, 1e-12);
  EXPECT_NEAR(out[1].margin, sm_p, 1e-12);
  EXPECT_NEAR(model.foothold_score(out[0], leg_bit(1)), score_q, 1e-12);
  EXPECT_NEAR(model.foothold_score(out[1], leg_bit(1)), score_p, 1e-12);
  // footholds_per_action = 1 keeps only the best of the two.
  out.clear();
  ASSERT_TRUE(model.land(x, *s, 0.0, 1, out));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(terrain.foothold(out[0].foot[1]), q);
}

TEST(Rules, FootholdsPerActionAddsTheNextBestCombinationsToTheActionSpace) {
  // docs/model.md §8.4: footholds_per_action distinct combinations per (s, l). With the
  // map of the previous test, the action (all but L2, l) lands L2 on Q or on P at l = 0
  // (the other step lengths move the body; count them apart). With 2 per action the
  // successor list holds both landings of the (all but L2, l=MS/3) action where the paper
  // preset holds one.
  const Robot robot;
  MapSpec m;
  m.points.push_back(Vec2(0.1, 1.08));
  const Terrain terrain(m, test::start_pad(robot, m));
  Params one, two;
  two.footholds_per_action = 2;
  const TransitionModel m1(robot, terrain, one, 0), m2(robot, terrain, two, 0);
  const HexState x = m1.start_state();
  std::vector<HexState> s1, s2;
  m1.successors(x, s1);
  m2.successors(x, s2);
  auto count_with = [](const std::vector<HexState>& v, LegMask support) {
    int n = 0;
    for (const HexState& y : v) n += y.support == support;
    return n;
  };
  // All but L2: MS = KM_1 = 0.366 (the front feet bind, as for 111111), so three step
  // lengths; at each, L2's sector (moved by <= 0.366 m) holds both P and Q, so each step
  // length gives 1 landing with one per action and 2 with two.
  EXPECT_EQ(count_with(s1, kAllButL2), 3);
  EXPECT_EQ(count_with(s2, kAllButL2), 6);
}

TEST(Rules, AboveSixtyFourCombinationsEachSwingLegKeepsItsTopKByKinematicMargin) {
  // docs/model.md §6.3: when the product of the candidate counts exceeds 64, each swing leg
  // keeps its foothold_top_k (4) candidates of largest KM. On a 0.1 m grid each sector
  // (area (pi/2)(0.86^2 - 0.20^2)/2 ~ 0.55 m^2) holds about 55 points, so a tripod swing has
  // ~55^3 > 64 combinations. The check, by a separate enumeration in the test: every landed
  // swing foot's KM along MD (+x) is at least the 4th largest KM among the free grid points
  // in its sector at the new body pose.
  const Robot robot;
  const MapSpec m = test::flat_field(0.1);
  const Terrain terrain(m, test::start_pad(robot, m));
  const TransitionModel model(robot, terrain, Params{}, 0);
  const HexState x = model.start_state();
  const std::optional<SupportOption> s = option_of(model, x, kTripodA);
  ASSERT_TRUE(s);
  std::vector<HexState> out;
  ASSERT_TRUE(model.land(x, *s, s->max_step, 1, out));
  ASSERT_EQ(out.size(), 1u);
  const HexState& y = out[0];
  long product = 1;
  for (int leg : {1, 3, 5}) {
    const AnnularSector ws = robot.workspace(leg, y.body, 0);
    std::vector<double> kms;
    for (FootholdId id = 0; id < static_cast<FootholdId>(terrain.size()); ++id) {
      const Vec2& p = terrain.foothold(id);
      if (!ws.contains(p)) continue;
      bool taken = false;  // a support foot (L1, L3, L5) stands there
      for (int j : {0, 2, 4}) taken = taken || x.foot[j] == id;
      if (!taken) kms.push_back(ws.exit_distance(p, Vec2(-1, 0)));
    }
    ASSERT_GT(kms.size(), 4u);
    product *= static_cast<long>(kms.size());
    std::sort(kms.begin(), kms.end(), std::greater<double>());
    ASSERT_NE(y.foot[leg], kNoFoothold);
    const double chosen = ws.exit_distance(terrain.foothold(y.foot[leg]), Vec2(-1, 0));
    EXPECT_GE(chosen, kms[3] - 1e-12) << "leg L" << leg + 1;
  }
  EXPECT_GT(product, 64);
}

TEST(Rules, EnvironmentalFaultLegIsHeldUpAndLandsWhenAFootholdAppears) {
  // docs/model.md §4 and §6.3: a swing leg whose workspace holds no free foothold is held up
  // (an environmental fault leg) and lands again the next time it swings and finds one.
  // Body at (0.6, 0), L2 up, the other five feet at their nominal footholds for that body
  // (explicit points). L2's sector at that body has apex C_2 = (0.6, 0.58): the start pad
  // point (0, 1.08) is at (-0.6, 0.5) from it, bearing 140 deg > 135 deg: outside; every
  // other point is below the apex or far away. So with support "all but L2" and l = 0,
  // L2 finds nothing and stays up.
  const Robot robot;
  const Vec2 body(0.6, 0);
  auto build = [&](bool with_l2_point) {
    MapSpec m;
    for (int i = 0; i < kLegs; ++i)
      if (i != 1 || with_l2_point) m.points.push_back(robot.nominal_foothold(i, body, 0));
    return m;
  };
  for (bool with_point : {false, true}) {
    const MapSpec m = build(with_point);
    const Terrain terrain(m, test::start_pad(robot, m));
    const TransitionModel model(robot, terrain, Params{}, 0);
    HexState x = model.start_state();
    x.body = body;
    for (int i = 0; i < kLegs; ++i)
      x.foot[i] = i == 1 ? kNoFoothold : terrain.find(robot.nominal_foothold(i, body, 0), 1e-9);
    for (int i = 0; i < kLegs; ++i)
      if (i != 1) {
        ASSERT_NE(x.foot[i], kNoFoothold);
      }
    const std::optional<SupportOption> s = option_of(model, x, kAllButL2);
    ASSERT_TRUE(s);  // pentagon without L2: nearest edge L1-L3 at 0.54 m >= 0.05 m
    std::vector<HexState> out;
    if (!with_point) {
      ASSERT_TRUE(model.land(x, *s, 0.0, 1, out, /*fault_tolerant=*/true));
      ASSERT_EQ(out.size(), 1u);
      EXPECT_EQ(out[0].foot[1], kNoFoothold);  // held up
      // Its virtual foothold floats at the nominal position with the body.
      EXPECT_NEAR((model.foot_position(out[0], 1) - robot.nominal_foothold(1, body, 0)).norm(), 0, 1e-12);
      out.clear();
      EXPECT_FALSE(model.land(x, *s, 0.0, 1, out, /*fault_tolerant=*/false));  // periodic gaits
    } else {
      // The nominal point of L2 is there: it lands on it (distance 0 to the nominal).
      ASSERT_TRUE(model.land(x, *s, 0.0, 1, out));
      ASSERT_EQ(out.size(), 1u);
      ASSERT_NE(out[0].foot[1], kNoFoothold);
      EXPECT_NEAR((terrain.foothold(out[0].foot[1]) - robot.nominal_foothold(1, body, 0)).norm(), 0, 1e-12);
    }
  }
}

TEST(Rules, StepCapStopsARunWithStatusBudgetAfterExactlyThatManyTransitions) {
  // docs/model.md §8.1: step_cap committed transitions end a run with status budget. On flat
  // ground the tripod gait commits one transition per iteration and is far from the goal
  // after 3 (each step <= KM_1 = 0.366 m, 3 steps < 8 m).
  PlanRequest req;
  req.map = test::flat_field(0.1);
  req.method = Method::Tripod;
  req.params.step_cap = 3;
  PlanRun run(req);
  run.run_to_end();
  const Plan p = run.plan();
  EXPECT_EQ(p.result.status, PlanStatus::Budget);
  EXPECT_EQ(p.states.size(), 4u);  // start + 3 transitions
}

// --- The validator (docs/model.md §12) on hand-built plans ------------------------------
// A map with no points: the terrain is the start pad. states[0] is the start stance; one
// transition with the feet kept on their pad points and the body moved `dx` along +x (MD).
// SM of the full stance with the body at (dx, 0): the nearest hexagon edge is the front one,
// L1-L6 at x = 1.08 cos 30, so SM = 1.08 cos 30 - dx (for 0 <= dx).
namespace {

Plan one_transition_plan(Method method, LegMask support, double dx) {
  Plan plan;
  plan.method = method;
  const Robot robot;
  StateRecord s0;
  for (int i = 0; i < kLegs; ++i) s0.feet[i] = robot.nominal_foothold(i, Vec2::Zero(), 0);
  s0.contact = kAllLegs;
  s0.margin = 1.08 * kC30;
  plan.states.push_back(s0);
  StateRecord s1 = s0;
  s1.body = Vec2(dx, 0);
  s1.support = support;
  s1.step = dx;
  s1.margin = 1.08 * kC30 - dx;
  plan.states.push_back(s1);
  return plan;
}

std::string describe(const std::vector<Violation>& v) {
  std::string s;
  for (const auto& x : v) s += "step " + std::to_string(x.step) + " leg " + std::to_string(x.leg) + ": " + x.message + "\n";
  return s;
}

}  // namespace

TEST(Validator, AcceptsABodyShiftWithinEveryMargin) {
  // 111111 by 0.02 m: every KM (>= KM_1 = 0.366 m) and AA exceed it; SM 0.915 m >= 0.05 m.
  const auto v = check_plan(one_transition_plan(Method::FreeGait, kAllLegs, 0.02));
  EXPECT_TRUE(v.empty()) << describe(v);
}

TEST(Validator, FlagsAMarginBelowBmMin) {
  // Support L1 L2 L3 L4: L4 (-150 deg) and L1 (30 deg) are opposite feet, so the hull edge
  // L4-L1 is a diameter through the body centre: the COG's SM is 0 before the motion, and
  // after a 0.02 m move along +x it is -(0.02 sin 30) = -0.01 m (the edge's inward normal
  // is (-sin 30, cos 30)). Both are below BM_min = 0.05 m; the swing legs L5, L6 land back
  // on their own points, which stay in their sectors (KM_5 = 0.5, KM_6 = 0.366 > 0.02).
  const LegMask s = leg_bit(0) | leg_bit(1) | leg_bit(2) | leg_bit(3);
  const auto v = check_plan(one_transition_plan(Method::FreeGait, s, 0.02));
  ASSERT_EQ(v.size(), 2u) << describe(v);
  for (const auto& x : v) {
    EXPECT_EQ(x.step, 1);
    EXPECT_EQ(x.leg, -1);
    EXPECT_NE(x.message.find("below BM_min"), std::string::npos) << x.message;
  }
  EXPECT_NE(v[0].message.find("before the motion"), std::string::npos);
  EXPECT_NE(v[1].message.find("after the motion"), std::string::npos);
}

TEST(Validator, FlagsASupportFootThatLeavesItsWorkspace) {
  // 111111 by 0.38 m. KM along +x at the nominal stance (model_test derives them on the
  // sector geometry): KM_1 = KM_6 = 0.5 (sqrt 3 - 1) = 0.366 m (the upper ray at 75 deg),
  // KM_3 = KM_4 = sqrt(0.86^2 - 0.25^2) - 0.25 sqrt 3 = 0.390 m (the outer circle),
  // KM_2 = KM_5 = 0.5 m. So L1 and L6 leave their sectors and the others do not. The margin
  // 1.08 cos 30 - 0.38 = 0.555 m stays above BM_min. Expected: L1 and L6 flagged for leaving
  // the workspace during the motion and for standing outside it after; nothing else.
  const double km1 = 0.5 * (std::sqrt(3.0) - 1);
  const double km3 = std::sqrt(0.86 * 0.86 - 0.25 * 0.25) - 0.25 * std::sqrt(3.0);
  ASSERT_LT(km1, 0.38);
  ASSERT_GT(km3, 0.38);
  const auto v = check_plan(one_transition_plan(Method::FreeGait, kAllLegs, 0.38));
  std::set<int> during, after;
  for (const auto& x : v) {
    EXPECT_EQ(x.step, 1) << describe(v);
    if (x.message.find("leaves its workspace during the body motion") != std::string::npos) during.insert(x.leg);
    else if (x.message.find("outside its workspace sector") != std::string::npos) after.insert(x.leg);
    else ADD_FAILURE() << "unexpected: " << x.message;
  }
  EXPECT_EQ(during, (std::set<int>{0, 5})) << describe(v);
  EXPECT_EQ(after, (std::set<int>{0, 5})) << describe(v);
}

TEST(Validator, FlagsANullActionOfTheExpertButNotOfAPeriodicGait) {
  // 111111 by 0.005 m < progress_eps = 0.01 m, no foot moved, no contact changed: a null
  // action (§6.5), which only the expert and the MCTS methods must never take (§12).
  const auto v = check_plan(one_transition_plan(Method::FreeGait, kAllLegs, 0.005));
  ASSERT_EQ(v.size(), 1u) << describe(v);
  EXPECT_EQ(v[0].step, 1);
  EXPECT_NE(v[0].message.find("null action"), std::string::npos) << v[0].message;
  // The same move by 0.011 m is not null.
  EXPECT_TRUE(check_plan(one_transition_plan(Method::FreeGait, kAllLegs, 0.011)).empty());
  // A periodic gait may stand still: not checked.
  const auto w = check_plan(one_transition_plan(Method::Wave, kAllLegs, 0.005));
  EXPECT_TRUE(w.empty()) << describe(w);
}

// --- Periodic gaits (docs/model.md §8.3) and the node cap (§8.1) --------------------------
namespace {

// A flat 0.1 m grid around the start with the goal 8 m away along `goal`.
PlanRequest periodic_request(Method method, const Vec2& goal, int step_cap) {
  PlanRequest req;
  req.map.goal = goal;
  req.map.bounds = Bounds{-10, 10, -10, 10};
  Shape r;
  r.min = Vec2(std::min(0.0, goal.x()) - 3, std::min(0.0, goal.y()) - 3);
  r.max = Vec2(std::max(0.0, goal.x()) + 3, std::max(0.0, goal.y()) + 3);
  req.map.regions.push_back(r);
  req.map.resolution = 0.1;
  req.method = method;
  req.params.step_cap = step_cap;
  return req;
}

}  // namespace

TEST(PeriodicGaits, TripodStartsWithTheTripodOfTheLongerStep) {
  // §8.3: the tripod whose step is longer goes first. With the goal straight to the left
  // (+y), at the nominal stance (foot 0.50 m from C_i along the hip bearing, sector 0.20-0.86 m,
  // +-45 deg) the KM along +y, by the angle phi between +y and the hip bearing:
  //   phi = 0 (L2): the foot moves straight in to the inner radius: 0.50 - 0.20 = 0.30;
  //   phi = 180 (L5): straight out to the outer radius: 0.86 - 0.50 = 0.36;
  //   phi = 60 (L1, L3): it meets the -45 deg ray after 0.5 / (cos 60 + sin 60) = 0.366;
  //   phi = 120 (L4, L6): it meets the outer circle after t, t^2 + 0.5 t - 0.4896 = 0: 0.493.
  // AA along +y: tripod L1 L3 L5 reaches BM_min at the edge L1-L3 (y = 0.54) after 0.49;
  // tripod L2 L4 L6 at the edges through L2 after 0.49 / sin 30 = 0.98.
  // MS(L1 L3 L5) = min(0.49, 0.366, 0.366, 0.36) = 0.36 > MS(L2 L4 L6) = min(0.98, 0.30, 0.493) = 0.30:
  // support L1 L3 L5 first (L2 L4 L6 swing), step 0.36 m, then the other tripod.
  // With the goal to the right (-y) the picture mirrors: L2 L4 L6 first, step 0.36 m.
  for (const auto& [goal, first] : {std::pair<Vec2, LegMask>{Vec2(0, 8), kTripodA}, {Vec2(0, -8), kTripodB}}) {
    PlanRun run(periodic_request(Method::Tripod, goal, 2));
    run.run_to_end();
    const Plan p = run.plan();
    ASSERT_EQ(p.states.size(), 3u) << p.result.reason;
    ASSERT_TRUE(p.states[1].support && p.states[2].support);
    EXPECT_EQ(*p.states[1].support, first) << "goal " << goal.transpose();
    EXPECT_EQ(*p.states[2].support, first == kTripodA ? kTripodB : kTripodA);
    EXPECT_NEAR(p.states[1].step, 0.36, 1e-9);
    EXPECT_NEAR((p.states[1].body - Vec2::Zero()).norm(), 0.36, 1e-9);
  }
}

TEST(PeriodicGaits, WaveSwingsOneLegAtATimeInTheOrderL3L2L1L4L5L6) {
  // §8.3: the support state of transition k is "all legs but the k-th of L3 L2 L1 L4 L5 L6";
  // the seventh transition starts the cycle again with L3.
  PlanRun run(periodic_request(Method::Wave, Vec2(8, 0), 7));
  run.run_to_end();
  const Plan p = run.plan();
  ASSERT_EQ(p.states.size(), 8u) << p.result.reason;
  const int order[] = {3, 2, 1, 4, 5, 6, 3};  // leg numbers L1..L6
  for (int k = 1; k <= 7; ++k) {
    ASSERT_TRUE(p.states[k].support);
    EXPECT_EQ(*p.states[k].support, kAllLegs & ~leg_bit(order[k - 1] - 1)) << "transition " << k;
  }
}

TEST(PeriodicGaits, ATinyWorkspaceStopsTheTripodByNStopAndTheWaveByAWholeCycle) {
  // A robot whose workspace is the annular sector r in [0.495, 0.505] m from the coxa end,
  // +-0.5 deg: no two of its points are farther apart than its opposite corners, d =
  // sqrt((0.505 - 0.495)^2 cos^2(0.5 deg) + (0.505 + 0.495)^2 sin^2(0.5 deg)) = 0.01327 m.
  // A foot's KM (how far the body moves before the foot leaves its sector) is at most d,
  // so every step MS_s <= d, and every transition advances less than d < eps = 0.1 m.
  // Footholds: a 2 mm lattice around each nominal foothold, from -0.02 to +0.10 m in x and
  // +-0.015 m in y, so that a swing leg always finds one (the body moves along +x, at most
  // 6 d = 0.080 m in the transitions below, and the sector spans d).
  RobotGeometry tiny;
  tiny.workspace_r_min = 0.495;
  tiny.workspace_r_max = 0.505;
  tiny.workspace_half_angle_deg = 0.5;
  tiny.nominal_reach = 0.5;
  const double d = std::hypot(0.01 * std::cos(0.5 * M_PI / 180), 1.0 * std::sin(0.5 * M_PI / 180));
  ASSERT_NEAR(d, 0.01327, 1e-5);
  ASSERT_LT(6 * d, 0.1);
  const Robot robot(tiny);
  PlanRequest req;
  req.robot = tiny;
  req.map.goal = Vec2(8, 0);
  req.map.bounds = Bounds{-3, 10, -3, 3};
  for (int leg = 0; leg < kLegs; ++leg) {
    const Vec2 nominal = robot.nominal_foothold(leg, Vec2::Zero(), 0.0);
    for (int i = -10; i <= 50; ++i)
      for (int j = -7; j <= 7; ++j) req.map.points.push_back(nominal + Vec2(0.002 * i, 0.002 * j));
  }
  req.params.progress_eps = 0.1;
  req.params.n_stop = 4;
  req.params.step_cap = 100;
  // Tripod: the stuck rule N_stop. Each transition makes no progress, so the 4th is the
  // N_stop-th in a row: NoProgress after 4 transitions, 5 states.
  req.method = Method::Tripod;
  const Plan tripod = make_plan(req);
  EXPECT_EQ(tripod.result.stop, StopReason::NoProgress) << tripod.result.reason;
  EXPECT_EQ(tripod.states.size(), 5u) << tripod.result.reason;
  // Wave: not N_stop (it would stop at 4) but a whole cycle: the window is the last 6
  // transitions, first full after the 6th, and sums to at most 6 d < eps then:
  // WaveCycleNoProgress after exactly 6 transitions, 7 states.
  req.method = Method::Wave;
  const Plan wave = make_plan(req);
  EXPECT_EQ(wave.result.stop, StopReason::WaveCycleNoProgress) << wave.result.reason;
  EXPECT_EQ(wave.states.size(), 7u) << wave.result.reason;
  // Every transition of both moved the body by at most d.
  for (const Plan* p : {&tripod, &wave})
    for (std::size_t k = 1; k < p->states.size(); ++k)
      EXPECT_LE((p->states[k].body - p->states[k - 1].body).norm(), d + 1e-12) << "transition " << k;
}

TEST(Rules, NodeCapStopsSlidingMctsWithStatusBudget) {
  // §8.1: the node cap ends a run with status budget. Sliding-MCTS adds at most one node per
  // sample (§8.7: one untried action expanded) and needs N_Samp = 500 samples for its first
  // decision, so a cap of 50 nodes ends the run before any transition is committed.
  PlanRequest req = periodic_request(Method::SlidingMcts, Vec2(8, 0), 500);
  req.params.max_nodes = 50;
  PlanRun run(req);
  run.run_to_end();
  const Plan p = run.plan();
  EXPECT_EQ(p.result.status, PlanStatus::Budget) << p.result.reason;
  EXPECT_NE(p.result.reason.find("node cap of 50"), std::string::npos) << p.result.reason;
  EXPECT_EQ(p.states.size(), 1u);
  EXPECT_EQ(p.result.nodes, 50u);
}

TEST(PeriodicGaits, TheGaitsStopByTheRunInterfacesRules) {
  // The goal 8 m away, step_cap 3: no gait gets there in 3 transitions (a step is at most
  // the workspace sector's diameter, 2 x 0.86 m: 3 steps < 5.2 m), so each stops at the cap.
  for (Method m : {Method::Tripod, Method::Wave, Method::FreeGait}) {
    const Plan p = make_plan(periodic_request(m, Vec2(8, 0), 3));
    EXPECT_EQ(p.result.stop, StopReason::StepCap) << method_info(m).name << ": " << p.result.reason;
    EXPECT_EQ(p.result.status, PlanStatus::Budget);
    EXPECT_EQ(p.result.reason, "reached the step cap of 3 transitions");
    EXPECT_EQ(p.states.size(), 4u);
  }
  // The goal 0.3 m to the left: the tripod's first step is 0.36 m (derived in
  // PeriodicGaits.TripodStartsWithTheTripodOfTheLongerStep), so it reaches the goal with its
  // first transition.
  const Plan tripod = make_plan(periodic_request(Method::Tripod, Vec2(0, 0.3), 10));
  EXPECT_EQ(tripod.result.stop, StopReason::ReachedGoal) << tripod.result.reason;
  EXPECT_EQ(tripod.result.status, PlanStatus::Goal);
  EXPECT_EQ(tripod.states.size(), 2u);
}
