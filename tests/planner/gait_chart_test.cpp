// The gait chart and the swing profile (plan/gait_chart.h), on hand-made states.
#include "plan/gait_chart.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace hexplan;

namespace {
StateRecord state(LegMask contact, std::optional<LegMask> support) {
  StateRecord s;
  s.feet.fill(Vec2::Zero());
  s.contact = contact;
  s.fault = static_cast<LegMask>(kAllLegs & ~contact);
  s.support = support;
  return s;
}
}  // namespace

TEST(GaitChart, EachLegGetsOnePhasePerTransition) {
  // L3 breaks at step 1: in state 1, after transition 1 (docs/model.md §7.3).
  // Transition 1: support L1 L3 L5, L2 and L4 land again (swing), L6 finds no foothold and
  // stays up (held); L3 is not broken yet. Transition 2: support L1 L3 L4 L5 (L3, broken,
  // still carries load), L2 swings, L6 is still up (held). Transition 3: L3 is lifted
  // (support L1 L2 L4 L5), so it is broken and up; L6 lands (swing).
  Plan plan;
  plan.states = {state(kAllLegs, std::nullopt),
                 state(static_cast<LegMask>(kAllLegs & ~leg_bit(5)), leg_bit(0) | leg_bit(2) | leg_bit(4)),
                 state(static_cast<LegMask>(kAllLegs & ~leg_bit(5)), leg_bit(0) | leg_bit(2) | leg_bit(3) | leg_bit(4)),
                 state(static_cast<LegMask>(kAllLegs & ~leg_bit(2)), leg_bit(0) | leg_bit(1) | leg_bit(3) | leg_bit(4))};
  plan.faults.step[2] = 1;
  const std::vector<GaitRow> chart = gait_chart(plan);
  ASSERT_EQ(chart.size(), 3u);
  using P = LegPhase;
  EXPECT_EQ(chart[0], (GaitRow{P::Support, P::Swing, P::Support, P::Swing, P::Support, P::Held}));
  EXPECT_EQ(chart[1], (GaitRow{P::Support, P::Swing, P::BrokenSupport, P::Support, P::Support, P::Held}));
  EXPECT_EQ(chart[2], (GaitRow{P::Support, P::Support, P::Broken, P::Support, P::Support, P::Swing}));
  EXPECT_EQ(legs_up(plan.states[1]), leg_bit(5));
  for (P p : {P::Support, P::BrokenSupport, P::Swing, P::Held, P::Broken})
    EXPECT_EQ(leg_phase_from_name(leg_phase_name(p)), p);
  EXPECT_FALSE(leg_phase_from_name("fault").has_value());
}

TEST(GaitChart, TheSwingProfileRisesToTheClearanceAtHalfTime) {
  const SwingProfile p = swing_profile(0.15, 4);
  ASSERT_EQ(p.t.size(), 5u);
  EXPECT_EQ(p.t, (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
  // quintic 10t^3 - 15t^4 + 6t^5: 0 and 1 at the ends, 1/2 at t = 1/2 (odd about it), and at
  // t = 1/4: 10/64 - 15/256 + 6/1024 = (160 - 60 + 6) / 1024 = 106/1024.
  EXPECT_DOUBLE_EQ(p.along[0], 0);
  EXPECT_DOUBLE_EQ(p.along[1], 106.0 / 1024);
  EXPECT_DOUBLE_EQ(p.along[2], 0.5);
  EXPECT_DOUBLE_EQ(p.along[3], 1 - 106.0 / 1024);
  EXPECT_DOUBLE_EQ(p.along[4], 1);
  // height 0.15 sin(pi t): 0, 0.15/sqrt(2), 0.15, 0.15/sqrt(2), 0 (to rounding at the ends)
  EXPECT_DOUBLE_EQ(p.height[0], 0);
  EXPECT_NEAR(p.height[1], 0.15 / std::sqrt(2.0), 1e-15);
  EXPECT_DOUBLE_EQ(p.height[2], 0.15);
  EXPECT_NEAR(p.height[4], 0, 1e-15);
  EXPECT_EQ(swing_profile(0.15).t.size(), static_cast<std::size_t>(kSwingSamples + 1));
}
