// Every method on the built-in maps: goals, stuck cases, broken legs, the validator's
// verdict on each plan, determinism, the expert's choice on a constructed case, and
// golden plans.
#include "io/files.h"
#include "plan/planner.h"
#include "plan/validate.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace hexplan;

namespace {

PlanRequest request(const std::string& map, Method method, LegMask broken = 0, std::uint64_t seed = 1) {
  PlanRequest rq;
  rq.map = io::load_map(map);
  rq.robot = io::load_robot("elspider");
  rq.method = method;
  rq.broken = broken;
  rq.seed = seed;
  return rq;
}

std::string violations_text(const Plan& plan) {
  std::string s;
  for (const Violation& v : check_plan(plan))
    s += "step " + std::to_string(v.step) + " leg " + std::to_string(v.leg + 1) + ": " + v.message + "\n";
  return s;
}

void expect_broken_legs_never_down(const Plan& plan) {
  for (std::size_t k = 0; k < plan.states.size(); ++k)
    for (int i = 0; i < kLegs; ++i)
      if (has_leg(plan.broken, i)) {
        EXPECT_FALSE(has_leg(plan.states[k].contact, i)) << "broken L" << i + 1 << " down at state " << k;
        if (plan.states[k].support) {
          EXPECT_FALSE(has_leg(*plan.states[k].support, i));
        }
      }
}

class EveryMethod : public ::testing::TestWithParam<Method> {};

}  // namespace

TEST_P(EveryMethod, ReachesTheGoalOnFlatWithAValidPlan) {
  const Plan plan = make_plan(request("flat", GetParam()));
  EXPECT_EQ(plan.result.status, PlanStatus::Goal) << plan.result.reason;
  EXPECT_TRUE(plan.result.reached_goal);
  EXPECT_GE(plan.result.advance, 8.0);
  EXPECT_EQ(plan.result.steps + 1, static_cast<int>(plan.states.size()));
  EXPECT_EQ(violations_text(plan), "");
}

TEST_P(EveryMethod, PlansOnARandomFieldPassTheValidator) {
  const Plan plan = make_plan(request("random-350", GetParam()));
  EXPECT_NE(plan.result.status, PlanStatus::Running);
  EXPECT_EQ(violations_text(plan), "");
}

INSTANTIATE_TEST_SUITE_P(Methods, EveryMethod,
                         ::testing::Values(Method::Tripod, Method::Wave, Method::FreeGait, Method::Mcts,
                                           Method::FastMctsRandom, Method::FastMctsExpert, Method::SlidingMcts),
                         [](const auto& test) {
                           std::string n = method_info(test.param).name;
                           for (char& c : n) if (c == '-') c = '_';
                           return n;
                         });

TEST(Methods, SlidingMctsPassesTheHoleAndTheTripodIsStuck) {
  const Plan sliding = make_plan(request("hole", Method::SlidingMcts));
  EXPECT_EQ(sliding.result.status, PlanStatus::Goal) << sliding.result.reason;
  EXPECT_EQ(violations_text(sliding), "");
  // Over the hole L2 has no foothold: the sliding plan holds it up (an environmental fault).
  bool l2_held_up = false;
  for (const StateRecord& s : sliding.states) l2_held_up = l2_held_up || !has_leg(s.contact, 1);
  EXPECT_TRUE(l2_held_up);
  const Plan tripod = make_plan(request("hole", Method::Tripod));
  EXPECT_EQ(tripod.result.status, PlanStatus::Stuck);
  EXPECT_EQ(tripod.result.reason, "tripod: swing leg L2 has no foothold in its workspace");
  EXPECT_LT(tripod.result.advance, 5.5);
}

TEST(Methods, SlidingMctsWalksFlatWithL2Broken) {
  const Plan plan = make_plan(request("flat", Method::SlidingMcts, leg_bit(1)));
  EXPECT_EQ(plan.result.status, PlanStatus::Goal) << plan.result.reason;
  EXPECT_EQ(violations_text(plan), "");
  expect_broken_legs_never_down(plan);
}

TEST(Methods, BrokenLegsAreNeverDownForAnyMethod) {
  for (const MethodInfo& m : method_registry()) {
    const Plan plan = make_plan(request("segmented", m.method, leg_bit(4)));
    expect_broken_legs_never_down(plan);
    EXPECT_EQ(violations_text(plan), "") << m.name;
  }
}

TEST(Methods, TwoAdjacentBrokenLegsCannotStand) {
  const Plan plan = make_plan(request("flat", Method::SlidingMcts, leg_bit(0) | leg_bit(1)));
  EXPECT_EQ(plan.result.status, PlanStatus::Stuck);
  EXPECT_EQ(plan.result.steps, 0);
  ASSERT_EQ(plan.states.size(), 1u);
  // With L1 and L2 up the best hull edge (L3-L6) passes through the COG: SM = 0.
  EXPECT_EQ(plan.result.reason,
            "the robot cannot stand: no support state is feasible: the best leaves the COG a stability margin of "
            "0.000 m < BM_min 0.050 m (broken: L1, L2)");
}

TEST(Methods, TheSameSeedGivesTheSamePlan) {
  for (Method m : {Method::SlidingMcts, Method::FastMctsRandom, Method::Mcts}) {
    PlanRequest rq = request("random-300", m, 0, 42);
    rq.params.n_iter = 300;  // keeps standard MCTS short
    rq.params.n_samp = 200;
    const Plan a = make_plan(rq);
    const Plan b = make_plan(rq);
    ASSERT_EQ(a.states.size(), b.states.size());
    for (std::size_t k = 0; k < a.states.size(); ++k) {
      EXPECT_EQ(a.states[k].body, b.states[k].body);
      EXPECT_EQ(a.states[k].feet, b.states[k].feet);
      EXPECT_EQ(a.states[k].support, b.states[k].support);
    }
    EXPECT_EQ(a.result.nodes, b.result.nodes);
    EXPECT_EQ(a.result.rollouts, b.result.rollouts);
  }
}

TEST(Expert, ShiftsTheBodyFirstThenLiftsTheMostRestrictedLeg) {
  // From the nominal stance every feasible support state has MS = KM(L1) = KM(L6) =
  // (sqrt 3 - 1) / 2, so 0.7 MS + 0.3 SM picks the largest SM: all six legs (SM 1.08 cos 30).
  // Then L1 and L6 sit at their kinematic limit (KM = 0), every state is blocked, and the
  // rule lifts the down leg of least KM, the lower-numbered L1.
  const Plan plan = make_plan(request("flat", Method::FreeGait));
  ASSERT_GE(plan.states.size(), 3u);
  EXPECT_EQ(*plan.states[1].support, kAllLegs);
  EXPECT_NEAR(plan.states[1].step, 0.5 * (std::sqrt(3.0) - 1), 1e-12);
  EXPECT_FALSE(has_leg(*plan.states[2].support, 0));
  EXPECT_NEAR(plan.states[2].step, 0.0, 1e-12);
  EXPECT_NE(plan.states[2].feet[0], plan.states[1].feet[0]);  // L1 stepped
  EXPECT_TRUE(has_leg(plan.states[2].contact, 0));
}

TEST(Golden, FreeGaitAndSlidingMctsOnFlat) {
  // Golden plans (seed 1): any change to the model or the search shows here first.
  const Plan free_gait = make_plan(request("flat", Method::FreeGait));
  EXPECT_EQ(free_gait.result.steps, 16);
  EXPECT_NEAR(free_gait.result.advance, 8.10447925162223, 1e-9);
  const Plan sliding = make_plan(request("flat", Method::SlidingMcts));
  EXPECT_EQ(sliding.result.steps, 15);
  EXPECT_EQ(sliding.result.nodes, 5137u);
  EXPECT_NEAR(sliding.result.advance, 8.10447925162223, 1e-9);
}

TEST(Validator, FindsAMovedSupportFootAndAFootOffTheTerrain) {
  Plan plan = make_plan(request("hole", Method::FreeGait));
  ASSERT_GE(plan.states.size(), 4u);
  ASSERT_EQ(violations_text(plan), "");
  // Move a support foot of transition 3 in its end state.
  const LegMask s = *plan.states[3].support;
  int leg = 0;
  while (!has_leg(s, leg)) ++leg;
  plan.states[3].feet[leg].x() += 0.031;
  const auto v = check_plan(plan);
  bool moved = false, off = false;
  for (const auto& x : v) {
    moved = moved || (x.step == 3 && x.leg == leg && x.message == "support foot moved during the transition");
    off = off || (x.step == 3 && x.leg == leg && x.message.find("not a terrain foothold") != std::string::npos);
  }
  EXPECT_TRUE(moved);
  EXPECT_TRUE(off);
}

TEST(Methods, RootParallelSlidingMctsIsValidAndDeterministicForAGivenThreadCount) {
  PlanRequest rq = request("random-400", Method::SlidingMcts, 0, 3);
  rq.params.threads = 2;
  rq.params.n_samp = 200;
  const Plan a = make_plan(rq);
  const Plan b = make_plan(rq);
  EXPECT_EQ(violations_text(a), "");
  ASSERT_EQ(a.states.size(), b.states.size());
  for (std::size_t k = 0; k < a.states.size(); ++k) EXPECT_EQ(a.states[k].feet, b.states[k].feet);
  EXPECT_EQ(a.result.nodes, b.result.nodes);
  // Each decision is one iteration of N_Samp samples split across the threads.
  EXPECT_EQ(a.result.iterations % 200, 0u);
}

TEST(Methods, TheTreeExportMarksTheWholeCommittedPath) {
  for (Method m : {Method::SlidingMcts, Method::FastMctsRandom}) {
    PlanRun run(request("trenches", m));
    run.run_to_end();
    const Plan plan = run.plan();
    int on_plan = 0;
    for (const TreeNodeRecord& n : run.tree_records()) on_plan += n.on_plan ? 1 : 0;
    EXPECT_EQ(on_plan, plan.result.steps + 1) << method_info(m).name;  // the root and every step
  }
}
