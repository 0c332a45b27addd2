// Every method on the built-in maps: goals, stuck cases, broken legs, the validator's
// verdict on each plan, determinism, the expert's choice on a constructed case, and the
// result of a run against the stop rule and the result's definitions.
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

// The result of a run on flat against the stop rule and the result's definitions
// (docs/model.md §8.1, §11), each recomputed here from the states: it used to compare with
// numbers copied from one run's output. On flat the start is (0, 0) and the goal (8, 0), so
// a state's advance is its body's x.
void expect_result_follows_from_the_states(const Plan& plan) {
  ASSERT_GE(plan.states.size(), 2u);
  const std::size_t n = plan.states.size();
  EXPECT_EQ(plan.result.status, PlanStatus::Goal) << plan.result.reason;
  EXPECT_EQ(plan.result.steps, static_cast<int>(n) - 1);
  // The run ends at the first state whose advance reaches the goal distance 8 m.
  for (std::size_t k = 0; k + 1 < n; ++k) EXPECT_LT(plan.states[k].body.x(), 8.0 - 1e-9) << "state " << k;
  EXPECT_GE(plan.states.back().body.x(), 8.0 - 1e-9);
  EXPECT_DOUBLE_EQ(plan.result.advance, plan.states.back().body.x());
  EXPECT_DOUBLE_EQ(plan.result.avg_step_length, plan.states.back().body.x() / static_cast<double>(n - 1));
  double margin = 0, travelled = 0;
  for (std::size_t k = 1; k < n; ++k) {
    margin += plan.states[k].margin;
    travelled += (plan.states[k].body - plan.states[k - 1].body).norm();
    // The recorded step is the body's displacement (the paper model moves along MD = +x).
    EXPECT_NEAR(plan.states[k].step, (plan.states[k].body - plan.states[k - 1].body).norm(), 1e-12) << "state " << k;
    EXPECT_NEAR(plan.states[k].body.y(), 0.0, 1e-12) << "state " << k;
  }
  EXPECT_NEAR(plan.result.mean_margin, margin / static_cast<double>(n - 1), 1e-12);
  EXPECT_NEAR(travelled, plan.states.back().body.x(), 1e-9);  // straight along +x
  // A lower bound on the steps: no body move is longer than the longest chord of a leg's
  // workspace along x: for L2 (sector of 0.20-0.86 m, 90 +- 45 deg about C_2) the chord at
  // height b between the 45 and 135 deg rays is 2b, and b sqrt 2 <= 0.86, so 2 (0.86 /
  // sqrt 2) = 1.216 m (the other sectors are this one turned, so no longer along any
  // direction). 8 / 1.216 = 6.6: at least 7 steps.
  EXPECT_GE(plan.result.steps, 7);
  EXPECT_EQ(violations_text(plan), "");
}

TEST(Methods, FreeGaitAndSlidingMctsOnFlatEndWhereTheStopRuleSays) {
  expect_result_follows_from_the_states(make_plan(request("flat", Method::FreeGait)));
  const Plan sliding = make_plan(request("flat", Method::SlidingMcts));
  expect_result_follows_from_the_states(sliding);
  // Sliding-MCTS: one rollout per sample at most, and N_Samp = 500 samples for each decision
  // but a goal found early; each decision but the last commits one transition, so at most
  // steps decisions: iterations <= 500 steps.
  EXPECT_LE(sliding.result.rollouts, sliding.result.iterations);
  EXPECT_LE(sliding.result.iterations, 500u * static_cast<std::uint64_t>(sliding.result.steps));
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
  // One iterate() is one decision of the root-parallel search: N_Samp = 200 samples split
  // 100 + 100 between the threads. Counted here by the calls (the last one, which ends the
  // run, also decides), and checked after each call: the iteration count is 200 per
  // decision (not 100 per thread, not 200 per thread), and every decision but the one that
  // ends the run commits exactly one transition (the root slides by one).
  PlanRun run(rq);
  std::uint64_t decisions = 0;
  bool more = true;
  while (more) {
    const int before = run.progress().steps;
    more = run.iterate();
    ++decisions;
    EXPECT_EQ(run.progress().iterations, 200u * decisions) << "decision " << decisions;
    if (more) {
      EXPECT_EQ(run.progress().steps, before + 1) << "decision " << decisions;
    }
    ASSERT_LT(decisions, 2000u) << "no end after 2000 decisions";
  }
  const Plan a = run.plan();
  const Plan b = make_plan(rq);
  EXPECT_EQ(violations_text(a), "");
  ASSERT_EQ(a.states.size(), b.states.size());
  for (std::size_t k = 0; k < a.states.size(); ++k) EXPECT_EQ(a.states[k].feet, b.states[k].feet);
  EXPECT_EQ(a.result.nodes, b.result.nodes);
  EXPECT_EQ(a.result.iterations, 200u * decisions);
  EXPECT_EQ(b.result.iterations, a.result.iterations);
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
