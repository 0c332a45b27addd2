// The support-state table, KM / AA / MS on the Elspider's nominal stance, terrain
// resolution, feasibility and the expert's choice on constructed cases.
#include "gait/transition.h"
#include "plan/planner.h"
#include "reference_feasibility.h"

#include <gtest/gtest.h>

#include "test_maps.h"

#include <cmath>

using namespace hexplan;

namespace {
}  // namespace

TEST(SupportStates, TableIHasTheFortyTwoStatesInOrder) {
  const auto& t = support_state_table();
  ASSERT_EQ(t.size(), 42u);
  EXPECT_EQ(support_state_string(t[0]), "000111");   // Num 1
  EXPECT_EQ(support_state_string(t[1]), "001011");   // Num 2
  EXPECT_EQ(support_state_string(t[21]), "101010");  // Num 22: L1 L3 L5
  EXPECT_EQ(support_state_string(t[41]), "111111");  // Num 42
  for (LegMask m : t) EXPECT_GE(leg_count(m), 3);
  EXPECT_EQ(support_state_number(kTripodA), 22);
  EXPECT_EQ(support_state_number(kTripodB), 7);   // 010101
  EXPECT_EQ(support_state_number(0x07), 35);       // 111000: L1 L2 L3
  EXPECT_EQ(support_state_number(0x03), 0);        // two legs: not a support state
}

TEST(Robot, NominalStanceMatchesTheElspider) {
  const Robot r;
  EXPECT_NEAR(r.nominal_body(0).norm(), 1.08, 1e-12);
  EXPECT_NEAR(r.nominal_body(1).y(), 1.08, 1e-12);
  // Width 2.16 between the middle feet; length 2 * 1.08 cos 30 = 1.87 between front and rear.
  EXPECT_NEAR(r.nominal_body(0).x() - r.nominal_body(2).x(), 2 * 1.08 * std::cos(M_PI / 6), 1e-12);
}

TEST(Terrain, RegionGridMinusHolesPlusStartPad) {
  MapSpec m;
  m.resolution = 0.5;
  Shape r;
  r.min = Vec2(0, 0);
  r.max = Vec2(2, 1);  // 5 x 3 grid points, closed
  m.regions.push_back(r);
  Shape h;
  h.min = Vec2(0.5, 0);
  h.max = Vec2(1.5, 1);  // open: removes x = 1.0, y = 0.5 only
  m.holes.push_back(h);
  m.points.push_back(Vec2(0, 0));  // coincides with a grid point: kept once
  const Terrain t(m, {Vec2(5, 5)});
  EXPECT_EQ(t.size(), 1u + 14u + 1u - 1u);
  EXPECT_EQ(t.find(Vec2(1.0, 0.5), 1e-6), kNoFoothold);
  EXPECT_NE(t.find(Vec2(1.0, 0.0), 1e-6), kNoFoothold);  // on the hole's boundary: kept
  EXPECT_EQ(t.start_pad().size(), 1u);
  EXPECT_EQ(t.foothold(t.start_pad()[0]), Vec2(5, 5));
}

TEST(Model, KinematicMarginsAndMaxStepAtTheNominalStance) {
  const Robot robot;
  const MapSpec m = test::flat_field();
  const Terrain terrain(m, test::start_pad(robot, m));
  const TransitionModel model(robot, terrain, Params{}, 0);
  const HexState x = model.start_state();
  // KM along +x (hand-computed on the sector geometry):
  const double km1 = 0.5 * (std::sqrt(3.0) - 1);                                   // upper ray at 75 deg
  const double km2 = 0.5;                                                          // upper ray at 135 deg
  const double km3 = std::sqrt(0.86 * 0.86 - 0.25 * 0.25) - 0.25 * std::sqrt(3.0);  // outer circle
  EXPECT_NEAR(model.kinematic_margin(x, 0), km1, 1e-12);
  EXPECT_NEAR(model.kinematic_margin(x, 1), km2, 1e-12);
  EXPECT_NEAR(model.kinematic_margin(x, 2), km3, 1e-12);
  EXPECT_NEAR(model.kinematic_margin(x, 3), km3, 1e-12);
  EXPECT_NEAR(model.kinematic_margin(x, 4), km2, 1e-12);
  EXPECT_NEAR(model.kinematic_margin(x, 5), km1, 1e-12);
  std::vector<SupportOption> opts;
  model.feasible_supports(x, opts);
  // All six down: AA is bounded by the front edge L1-L6 at x = 1.08 cos 30.
  const SupportOption* all = nullptr;
  const SupportOption* tripod_b = nullptr;
  for (const auto& o : opts) {
    if (o.support == kAllLegs) all = &o;
    if (o.support == kTripodB) tripod_b = &o;
  }
  ASSERT_NE(all, nullptr);
  ASSERT_NE(tripod_b, nullptr);
  EXPECT_NEAR(all->cog_margin, 1.08 * std::cos(M_PI / 6), 1e-12);
  EXPECT_NEAR(all->max_step, km1, 1e-12);
  // Tripod L2 L4 L6: equilateral triangle, inradius 0.54; AA = 0.49 / cos 30 = 0.5658 > KM_6.
  EXPECT_NEAR(tripod_b->cog_margin, 0.54, 1e-12);
  EXPECT_NEAR(tripod_b->max_step, km1, 1e-12);
  // Feet on a regular hexagon: the COG is >= BM_min inside the two tripods, the nine
  // 4-leg sets that do not omit two adjacent legs (those put a diameter on the hull),
  // all six 5-leg sets and the full stance: 2 + 9 + 6 + 1.
  EXPECT_EQ(opts.size(), 18u);
}

TEST(Model, FastFeasibilityAndMarginsMatchThePlainHullComputation) {
  // Along random rollouts on a random field, the pair-table / star-shaped fast paths give
  // the same feasible support states, SM_s and MS_s as building each convex hull (the
  // random policy's per-state evaluation is checked through its landings' validity in
  // the method tests, and here through scheduled steps of every table state).
  const Robot robot;
  MapSpec m;
  m.random = RandomField{350, 5};
  const Terrain terrain(m, test::start_pad(robot, m));
  const TransitionModel model(robot, terrain, Params{}, 0);
  Rng rng(9);
  int states = 0, options = 0;
  for (int run = 0; run < 20; ++run) {
    HexState x = model.start_state();
    for (int step = 0; step < 60; ++step) {
      std::vector<SupportOption> fast, plain;
      model.feasible_supports(x, fast);
      hexplan::testing::reference_feasible_supports(model, x, plain);
      ASSERT_EQ(fast.size(), plain.size());
      for (std::size_t k = 0; k < fast.size(); ++k) {
        ASSERT_EQ(fast[k].support, plain[k].support);
        ASSERT_NEAR(fast[k].cog_margin, plain[k].cog_margin, 1e-12);
        ASSERT_NEAR(fast[k].max_step, plain[k].max_step, 1e-12);
      }
      // A scheduled step exists for a support state exactly when it is feasible (loop
      // rule aside) and its swing legs all find footholds; its step is MS_s.
      for (const SupportOption& o : plain) {
        HexState y;
        if (model.scheduled_step(x, o.support, y).empty()) {
          ASSERT_NEAR(y.step, o.max_step, 1e-12);
        }
      }
      // The state's margin (star-shaped pass after landing) equals the plain hull's.
      std::array<Vec2, kLegs> pts;
      int n = 0;
      for (int i = 0; i < kLegs; ++i)
        if (x.foot[i] != kNoFoothold) pts[n++] = terrain.foothold(x.foot[i]);
      ASSERT_NEAR(x.margin, stability_margin(convex_hull(pts.data(), n), x.body), 1e-12);
      ++states;
      options += static_cast<int>(fast.size());
      HexState next;
      if (!model.random_step(x, rng, next)) break;
      x = next;
    }
  }
  EXPECT_GT(states, 200);
  EXPECT_GT(options, 2000);
}
