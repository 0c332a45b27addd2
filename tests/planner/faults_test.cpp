// The extended model (docs/model.md §7) on constructed cases with hand-derived answers:
// a rear-leg fault that needs sway, a stance that needs a re-placement move, a support leg
// that breaks mid-walk; the presets; the validator's verdicts on each.
#include "io/files.h"
#include "plan/planner.h"
#include "gait/stance.h"
#include "plan/validate.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace hexplan;

namespace {

constexpr LegMask L(int n) { return leg_bit(n - 1); }

Params extended_without_standing() {
  Params p = preset_params("extended");
  p.fault_standing = 0;  // legs broken at step 0 up from the start, as in the paper
  return p;
}

// Footholds on a 0.1 m grid over the rectangle lo-hi; start at the origin.
MapSpec grid_map(const char* name, const Vec2& goal, const Vec2& lo, const Vec2& hi, double ymax) {
  MapSpec m;
  m.name = name;
  m.bounds = {lo.x(), hi.x(), lo.y(), ymax};
  m.start = Vec2::Zero();
  m.goal = goal;
  m.resolution = 0.1;
  Shape r;
  r.min = lo;
  r.max = hi;
  m.regions.push_back(r);
  return m;
}

// Flat ground (0.1 m grid) whose goal lies at 30 degrees: MD is parallel to the line
// through the nominal feet of L1 (+30 deg) and L4 (-150 deg), which passes through the COG.
MapSpec thirty_degree_map() {
  return grid_map("thirty", Vec2(6 * std::cos(M_PI / 6), 6 * std::sin(M_PI / 6)), Vec2(-3, -3), Vec2(10, 8), 8);
}

PlanRequest request(const MapSpec& map, const Params& params, const FaultSchedule& faults,
                    Method method = Method::FreeGait) {
  PlanRequest rq;
  rq.map = map;
  rq.robot = io::load_robot("elspider");
  rq.params = params;
  rq.method = method;
  rq.faults = faults;
  return rq;
}

const SupportOption* find_option(const std::vector<SupportOption>& options, LegMask s) {
  for (const SupportOption& o : options)
    if (o.support == s) return &o;
  return nullptr;
}

std::string violations_text(const std::vector<Violation>& vs) {
  std::string s;
  for (const Violation& v : vs) s += "step " + std::to_string(v.step) + " leg " + std::to_string(v.leg + 1) + ": " + v.message + "\n";
  return s;
}

// The first state k >= from in which `leg` (0-based) stands on the ground, or -1.
int first_state_standing(const Plan& plan, int leg, std::size_t from) {
  for (std::size_t i = from; i < plan.states.size(); ++i)
    if (has_leg(plan.states[i].contact, leg)) return static_cast<int>(i);
  return -1;
}

// docs/model.md §7.3 on a plan, for a leg broken in state k: while it stands on the ground
// every transition whose support holds it keeps the body exactly still; it is lifted at
// some transition after k and stays up from there.
void expect_broken_leg_rule(const Plan& plan, int leg, int k) {
  int lifted = -1;
  for (std::size_t i = static_cast<std::size_t>(k) + 1; i < plan.states.size(); ++i) {
    if (lifted < 0 && has_leg(plan.states[i - 1].contact, leg) && has_leg(*plan.states[i].support, leg)) {
      EXPECT_EQ(plan.states[i].body, plan.states[i - 1].body) << "transition " << i;
    }
    if (lifted < 0 && !has_leg(plan.states[i].contact, leg)) lifted = static_cast<int>(i);
    if (lifted >= 0) {
      EXPECT_FALSE(has_leg(plan.states[i].contact, leg)) << "state " << i;
    }
  }
  EXPECT_GT(lifted, k) << "L" << leg + 1 << " is never lifted";
}

}  // namespace

TEST(Presets, PaperIsTheDefaultStructAndExtendedTurnsOnTheThreeExtensions) {
  const Params paper = preset_params("paper"), ext = preset_params("extended");
  EXPECT_EQ(paper.preset, "paper");
  EXPECT_EQ(paper.sway_max_deg, Params{}.sway_max_deg);
  EXPECT_EQ(paper.sway_max_deg, 0);
  EXPECT_EQ(paper.replacement, 0);
  EXPECT_EQ(paper.fault_standing, 0);
  EXPECT_EQ(ext.preset, "extended");
  EXPECT_EQ(ext.sway_max_deg, 90);
  EXPECT_EQ(ext.replacement, 1);
  EXPECT_EQ(ext.fault_standing, 1);
  EXPECT_THROW(preset_params("fast"), std::invalid_argument);
  // 0, +-30, +-60, +-90 degrees: seven headings, straight first.
  const Robot robot(io::load_robot("elspider"));
  const MapSpec map = thirty_degree_map();
  const Terrain terrain(map, {});
  const TransitionModel model(robot, terrain, ext, 0);
  ASSERT_EQ(model.headings().size(), 7u);
  EXPECT_EQ(model.headings()[0], 0.0);
  EXPECT_NEAR(model.headings()[6], -M_PI / 2, 1e-12);
}

TEST(Sway, ARearLegFaultNeedsSwayToLiftItsNeighbour) {
  // L3 (rear left) is up. Lifting L2 needs support L1 L4 L5 L6, whose edge L1-L4 passes
  // through the COG at the start stance: SM = 0 < BM_min. With MD parallel to that edge,
  // no straight body move changes the COG's distance to it, so the paper's model can never
  // lift L2 while L1 and L4 stand. A move of 0.1 m at -90 degrees (to the right of MD,
  // towards the inside of L1 L4 L5 L6) puts the COG 0.1 m inside that edge; the polygon's
  // other edges are chords of 60 degrees at 1.08 cos 30 = 0.935 m from the start, so the
  // margin is then exactly 0.1 m.
  const LegMask swing_l2 = static_cast<LegMask>(L(1) | L(4) | L(5) | L(6));
  const LegMask all_but_l3 = static_cast<LegMask>(kAllLegs & ~L(3));
  for (bool sway : {false, true}) {
    SCOPED_TRACE(sway ? "extended" : "paper");
    const Params params = sway ? extended_without_standing() : preset_params("paper");
    PlanRun run(request(thirty_degree_map(), params, FaultSchedule::from_mask(L(3))));
    const TransitionModel& model = run.model();
    const HexState x0 = run.committed().front();
    ASSERT_EQ(x0.contact(), all_but_l3);
    std::vector<SupportOption> options;
    model.feasible_supports(x0, options, false);
    EXPECT_EQ(find_option(options, swing_l2), nullptr);
    ASSERT_NE(find_option(options, all_but_l3), nullptr);
    const SupportOption shift = *find_option(options, all_but_l3);  // L3 up: a pure body move
    SupportOption straight = shift;
    straight.dir = model.motion_direction(x0.body);
    std::vector<HexState> landed;
    ASSERT_TRUE(model.land(x0, straight, 0.3, 1, landed));
    model.feasible_supports(landed[0], options, false);
    EXPECT_EQ(find_option(options, swing_l2), nullptr) << "a straight move cannot leave the line L1-L4";

    SupportOption right = shift;
    const Vec2 md = model.motion_direction(x0.body);
    right.dir = Vec2(md.y(), -md.x());  // -90 degrees
    landed.clear();
    ASSERT_TRUE(model.land(x0, right, 0.1, 1, landed));
    model.feasible_supports(landed[0], options, false);
    const SupportOption* lift = find_option(options, swing_l2);
    ASSERT_NE(lift, nullptr);
    EXPECT_NEAR(lift->cog_margin, 0.1, 1e-9);

    // The validator: that sideways move is a heading of the extended model's set only.
    Plan plan = run.plan();
    plan.states.resize(1);
    plan.states.push_back(run.record(landed[0]));
    const std::string v = violations_text(check_plan(plan));
    if (sway) EXPECT_EQ(v, "");
    else EXPECT_NE(v.find("does not move along the motion direction towards the goal"), std::string::npos) << v;
  }
}

TEST(Sway, TheExtendedModelReachesAStateWhereL2CanLiftWithinTwoTransitions) {
  // The same start: the extended action space is not cut off from a state in which L1 L4
  // L5 L6 hold the COG (a sway or a re-placement of L1 or L4 gets there; a straight body
  // move alone cannot, above).
  PlanRun run(request(thirty_degree_map(), extended_without_standing(), FaultSchedule::from_mask(L(3))));
  const TransitionModel& model = run.model();
  // Within two transitions (the heading rule prepares the lift of the most restricted
  // leg, which need not be L2 at the first one).
  std::vector<HexState> next, next2;
  model.successors(run.committed().front(), next);
  int found = 0;
  std::vector<SupportOption> options;
  for (const HexState& y : next) {
    model.successors(y, next2);
    for (const HexState& z : next2) {
      model.feasible_supports(z, options, false);
      found += find_option(options, static_cast<LegMask>(L(1) | L(4) | L(5) | L(6))) != nullptr ? 1 : 0;
    }
  }
  EXPECT_GT(found, 0);
}

TEST(Replacement, L1AndL6BrokenStandingReplaceL2AndL5ThenLiftBoth) {
  // L1 and L6 break while the robot stands on all six. Lifting both needs a support state
  // within L2 L3 L4 L5, whose edge L2-L5 (nominal feet at (0, +-1.08)) passes through the
  // COG: SM = 0, so at the start they must carry load. L1 L3 L4 L6 hold the COG in the
  // rectangle +-0.935 x +-0.54 (SM 0.54 m): with the body staying, L2 and L5 can be
  // re-placed; the foothold rule puts them forward (largest KM along +x), the edge L2-L5
  // then lies ahead of the COG and L1 and L6 can (so must) be lifted together.
  const MapSpec flat = io::load_map("flat");
  const FaultSchedule faults = FaultSchedule::from_mask(static_cast<LegMask>(L(1) | L(6)));
  PlanRun run(request(flat, preset_params("extended"), faults));
  const TransitionModel& model = run.model();
  const HexState x0 = run.committed().front();
  EXPECT_EQ(x0.contact(), kAllLegs);
  std::vector<SupportOption> options;
  model.feasible_supports(x0, options);
  ASSERT_FALSE(options.empty());
  for (const SupportOption& o : options) {  // they carry the body, which stays still (§7.3)
    EXPECT_EQ(o.support & (L(1) | L(6)), L(1) | L(6)) << support_state_string(o.support);
    EXPECT_EQ(o.max_step, 0.0) << support_state_string(o.support);
  }
  const SupportOption* rect = find_option(options, static_cast<LegMask>(L(1) | L(3) | L(4) | L(6)));
  ASSERT_NE(rect, nullptr);
  EXPECT_NEAR(rect->cog_margin, 0.54, 1e-9);

  std::vector<HexState> next;
  model.successors(x0, next);
  const HexState* replaced = nullptr;
  for (const HexState& y : next)
    if (y.support == rect->support && y.body == x0.body) replaced = &y;
  ASSERT_NE(replaced, nullptr) << "no re-placement move of L2 and L5";
  EXPECT_TRUE(replaced->replaced);
  EXPECT_GT(model.foot_position(*replaced, 1).x(), 0.05);
  EXPECT_GT(model.foot_position(*replaced, 4).x(), 0.05);
  model.feasible_supports(*replaced, options);
  ASSERT_FALSE(options.empty());
  // Now L1 and L6 can be lifted together (and with them down, the body still stays).
  bool lifts_both = false;
  for (const SupportOption& o : options) {
    lifts_both = lifts_both || (o.support & (L(1) | L(6))) == 0;
    if (o.support & (L(1) | L(6))) {
      EXPECT_EQ(o.support & (L(1) | L(6)), L(1) | L(6)) << support_state_string(o.support);
      EXPECT_EQ(o.max_step, 0.0) << support_state_string(o.support);
    }
  }
  EXPECT_TRUE(lifts_both);

  // At most one re-placement between body moves: from there, a transition that keeps the
  // body only comes from a support state that cannot move it (MS < progress_eps).
  const HexState after = *replaced;  // a copy: successors() refills `next`, which holds it
  model.successors(after, next);
  for (const HexState& z : next)
    if (z.step == 0) {
      const SupportOption* o = find_option(options, z.support);
      ASSERT_NE(o, nullptr);
      EXPECT_LT(o->max_step, preset_params("extended").progress_eps);
    }

  // The paper's model: both legs up from the start, the same SM = 0: it cannot stand.
  const Plan paper = make_plan(request(flat, preset_params("paper"), faults));
  EXPECT_EQ(paper.result.status, PlanStatus::Stuck);
  EXPECT_EQ(paper.result.steps, 0);
  EXPECT_NE(paper.result.reason.find("cannot stand"), std::string::npos) << paper.result.reason;
}

TEST(MidWalkFault, ASupportLegThatBreaksHoldsTheBodyStillUntilLiftedAndNeverLandsAgain) {
  // The free gait on flat ground, healthy; L3 breaks at the first step k >= 3 where it
  // stands. Before k nothing changes (the schedule has not struck). At state k, L1 L2 L4
  // L5 L6 hold the COG (every foot in its workspace around the body: checked below from
  // the plan itself), so it can be lifted; until it is, the body stays still (§7.3).
  const MapSpec flat = io::load_map("flat");
  const Plan healthy = make_plan(request(flat, preset_params("extended"), {}));
  ASSERT_EQ(healthy.result.status, PlanStatus::Goal);
  const int k = first_state_standing(healthy, 2, 3);
  ASSERT_GT(k, 0);
  FaultSchedule faults;
  faults.step[2] = k;
  PlanRun run(request(flat, preset_params("extended"), faults));
  run.run_to_end();
  const Plan plan = run.plan();
  ASSERT_GT(static_cast<int>(plan.states.size()), k + 1);
  for (int i = 0; i <= k; ++i) EXPECT_EQ(plan.states[i].body, healthy.states[i].body) << i;
  // Can L3 be lifted at state k? The COG's margin in the hull of the other five feet.
  std::array<Vec2, kLegs> pts;
  int n = 0;
  for (int i = 0; i < kLegs; ++i)
    if (i != 2 && has_leg(plan.states[k].contact, i)) pts[n++] = plan.states[k].feet[i];
  const bool can_lift = hull_margin(pts.data(), n, plan.states[k].body) >= plan.params.bm_min;
  ASSERT_TRUE(can_lift);
  expect_broken_leg_rule(plan, 2, k);
  EXPECT_EQ(violations_text(check_plan(plan)), "");
  EXPECT_EQ(plan.faults.step[2], k);

  // A plan in which L3 lands again, or carries a moving body, is invalid.
  Plan lands = plan;
  const std::size_t last = lands.states.size() - 1;
  lands.states[last].contact |= L(3);
  lands.states[last].fault &= static_cast<LegMask>(~L(3));
  EXPECT_NE(violations_text(check_plan(lands)).find("broken leg lands after its fault step"), std::string::npos);
  Plan late = plan;
  late.faults.step[2] = k - 1;  // broken at state k-1: transition k either kept it down or landed it
  const std::string v = violations_text(check_plan(late));
  EXPECT_TRUE(v.find("while broken legs L3 carry it as support legs") != std::string::npos ||
              v.find("broken leg lands after its fault step") != std::string::npos)
      << v;
}

TEST(Stance, OnlyOppositePairsLeaveEveryLegASwingButThreeNeighboursCannotHoldTheCog) {
  // Three consecutive legs (e.g. L4 L5 L6, all on the right) cannot hold the COG: their
  // workspaces reach at most y = -0.29 + 0.86 sin 15 deg = -0.0674 m (L4's and L6's outer
  // corner; L5's reaches y = -0.58 + ... < 0 as well), so the COG at y = 0 is at least
  // 0.0674 m outside. A pair that is not opposite leaves some leg whose swing needs three
  // consecutive legs; the opposite pairs L1+L4, L2+L5, L3+L6 do not.
  const Robot robot(io::load_robot("elspider"));
  for (int i = 0; i < kLegs; ++i)
    for (int j = i + 1; j < kLegs; ++j) {
      const LegMask working = static_cast<LegMask>(kAllLegs & ~leg_bit(i) & ~leg_bit(j));
      const StanceCheck c = check_stance(robot, working, 0.05);
      const bool opposite = j == i + 3;
      EXPECT_EQ(c.possible, opposite) << "L" << i + 1 << "+L" << j + 1 << ": " << c.reason;
      if (!opposite) {
        const double corner = -0.29 + 0.86 * std::sin(15 * M_PI / 180);  // hip 0.58 sin 30 = 0.29
        EXPECT_NEAR(c.best_margin, corner, 1e-3) << "L" << i + 1 << "+L" << j + 1;
      }
    }
  EXPECT_TRUE(check_stance(robot, static_cast<LegMask>(kAllLegs & ~L(3)), 0.05).possible);
}

// The fault list the pictures and titles print: legs in order 1..6, a start fault bare and a
// mid-walk one with its step (L4 breaks at the start, L2 at step 12: "L2 from step 12, L4").
TEST(FaultSchedule, DescribeNamesEachLegInOrderWithItsStep) {
  FaultSchedule f = FaultSchedule::from_mask(L(4));
  f.step[1] = 12;
  EXPECT_EQ(f.describe(), "L2 from step 12, L4");
  EXPECT_EQ(f.at(11), L(4));
  EXPECT_EQ(f.at(12), static_cast<LegMask>(L(2) | L(4)));
  EXPECT_EQ(FaultSchedule{}.describe(), "");
}

namespace {
// Same state, field by field (the continued plan copies the records exactly).
void expect_same_state(const StateRecord& a, const StateRecord& b, int i) {
  EXPECT_EQ(a.body, b.body) << "state " << i;
  for (int leg = 0; leg < kLegs; ++leg) EXPECT_EQ(a.feet[leg], b.feet[leg]) << "state " << i << " L" << leg + 1;
  EXPECT_EQ(a.contact, b.contact) << "state " << i;
  EXPECT_EQ(a.support, b.support) << "state " << i;
  EXPECT_EQ(a.step, b.step) << "state " << i;
  EXPECT_EQ(a.margin, b.margin) << "state " << i;
}
}  // namespace

TEST(ContinuePlan, ReplanFromStepKWithASupportLegBrokenKeepsStates0ToKAndPassesTheCheck) {
  // "Replan from here" (POST /api/runs continue): a healthy plan, then L3 breaks at the
  // first state k >= 3 where it stands (a support leg). The continued plan holds states
  // 0..k of the healthy one unchanged, then new states with L3 lifted at the first
  // transition and never landing again; hexplan check accepts the whole plan.
  const MapSpec flat = io::load_map("flat");
  for (Method method : {Method::FreeGait, Method::SlidingMcts, Method::FastMctsExpert, Method::Tripod}) {
    SCOPED_TRACE(method_info(method).name);
    const Plan healthy = make_plan(request(flat, preset_params("extended"), {}, method));
    ASSERT_GE(healthy.states.size(), 5u);
    const int k = first_state_standing(healthy, 2, 3);
    ASSERT_GT(k, 0);
    FaultSchedule faults;
    faults.step[2] = k;
    PlanRequest rq = request(flat, preset_params("extended"), faults, method);
    rq.prefix.assign(healthy.states.begin(), healthy.states.begin() + k + 1);
    const Plan cont = make_plan(rq);
    ASSERT_GT(static_cast<int>(cont.states.size()), k + 1) << cont.result.reason;
    for (int i = 0; i <= k; ++i) expect_same_state(cont.states[i], healthy.states[i], i);
    EXPECT_TRUE(has_leg(cont.states[k].contact, 2));  // broken at k while standing on it
    expect_broken_leg_rule(cont, 2, k);
    EXPECT_EQ(cont.faults.step[2], k);
    EXPECT_EQ(cont.faults.ever(), L(3));
    EXPECT_EQ(violations_text(check_plan(cont)), "");
    if (method == Method::FreeGait) {
      // The free gait draws no random numbers: continuing from k is the same plan as
      // planning from the start with the fault scheduled at k.
      const Plan scheduled = make_plan(request(flat, preset_params("extended"), faults, method));
      ASSERT_EQ(scheduled.states.size(), cont.states.size());
      for (std::size_t i = 0; i < cont.states.size(); ++i) expect_same_state(cont.states[i], scheduled.states[i], static_cast<int>(i));
    }
  }
}

TEST(ContinuePlan, AFootOffEveryFootholdIsRefused) {
  const MapSpec flat = io::load_map("flat");
  const Plan healthy = make_plan(request(flat, preset_params("extended"), {}));
  ASSERT_GE(healthy.states.size(), 3u);
  PlanRequest rq = request(flat, preset_params("extended"), {});
  rq.prefix.assign(healthy.states.begin(), healthy.states.begin() + 3);
  int leg = 0;
  while (!has_leg(rq.prefix[1].contact, leg)) ++leg;  // a foot on the ground in state 1
  // Half a grid cell (0.1 m) off: 0.05 m from the nearest grid foothold. (A start-pad
  // foothold lies off the grid, but state 1 stands on grid points after its swing.)
  rq.prefix[1].feet[leg] += Vec2(0.05, 0);
  try {
    PlanRun run(rq);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string want = "state 1: the foot of L" + std::to_string(leg + 1) + " is on no foothold";
    EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
  }
}

namespace {
// The next-lift cases (docs/model.md §6.3, §7.2): L3 up (broken at the start, fault_standing
// 0), the body at the origin, MD = +x; L1 (0.9353, 0.54), L2 (0, 1.08) and L6 (0.9353, -0.54)
// at their nominal footholds, L4 far back at (-1.2, -0.4), L5 on A = (0, -1.08); the map
// holds those points and `extra`, L5's only other footholds (every other point is > 0.86 m
// from L5's coxa end (0, -0.58)).
//  KM along +x (the foot moves by -x in its sector of radius 0.2-0.86 and +-45 degrees): for
//   a point (u, v) from L5's coxa end, v < 0, the -135 degree edge is met at x = v, so
//   KM = u - v while the outer radius is not met first. A (0, -0.5): 0.5 m.
//   L4, (-0.6977, -0.11) from its coxa end (-0.5023, -0.29): the outer radius when
//   (0.6977 + t)^2 + 0.11^2 = 0.86^2, t = 0.155 m; L1 and L6 0.366 m (the 75 degree edge),
//   L2 0.5 m. So R, the support leg of least KM, is L4.
//  SM over all five feet is bound by the edge L2-L4 for any of these L5 footholds:
//   1.296 / sqrt(1.2^2 + 1.48^2) = 0.6802 m, so the paper's score 0.7 KM + 0.3 SM picks
//   the largest KM. The extended score takes SM' in the polygon without L4 (L1 L2 L5 L6),
//   bound by the edge L2-L5: through A it is the line x = 0 through the COG, SM' = 0; through
//   (x5, y5) with x5 < 0 its distance from the COG is -x5 * 1.08 / |(x5, y5 - 1.08)|.
const double kSmAllFive = 1.296 / std::sqrt(1.2 * 1.2 + 1.48 * 1.48);  // m, the L2-L4 edge
struct NextLiftCase {
  MapSpec map;
  Terrain terrain;
  HexState x;
  explicit NextLiftCase(const std::vector<Vec2>& extra) : map(make_map(extra)), terrain(map, {}) {
    const Vec2 pos[kLegs] = {map.points[0], map.points[1], Vec2::Zero(), map.points[2], map.points[3], map.points[4]};
    x.broken = L(3);
    for (int i = 0; i < kLegs; ++i) x.foot[i] = i == 2 ? kNoFoothold : terrain.find(pos[i], 1e-9);
    x.margin = kSmAllFive;  // with L5 on A too (its edges to L4 and L6 are farther: 0.94, 0.935 m)
  }
  static MapSpec make_map(const std::vector<Vec2>& extra) {
    MapSpec m;
    m.name = "next-lift";
    m.start = Vec2::Zero();
    m.goal = Vec2(8, 0);
    const double c30 = 1.08 * std::cos(M_PI / 6);
    m.points = {Vec2(c30, 0.54), Vec2(0, 1.08), Vec2(-1.2, -0.4), Vec2(0, -1.08), Vec2(c30, -0.54)};
    m.points.insert(m.points.end(), extra.begin(), extra.end());
    return m;
  }
  // Where L5 lands when it swings with support L1 L2 L4 L6 and the body stays.
  FootholdId landing(const Params& params, double* margin = nullptr) const {
    const Robot robot(io::load_robot("elspider"));
    const TransitionModel model(robot, terrain, params, L(3));
    std::vector<SupportOption> options;
    model.feasible_supports(x, options, false);
    const SupportOption* o = find_option(options, static_cast<LegMask>(L(1) | L(2) | L(4) | L(6)));
    if (!o) return -2;
    std::vector<HexState> landed;
    if (!model.land(x, *o, 0.0, 1, landed)) return -3;
    if (margin) *margin = landed[0].margin;
    return landed[0].foot[4];
  }
};
}  // namespace

TEST(NextLiftFootholds, TheExtendedScoreLandsAFootWhereTheNextLiftNeedsIt) {
  // B = (-0.1, -1.17), (-0.1, -0.59) from L5's coxa end: KM 0.49 m; SM' = 0.1 * 1.08 /
  // |(-0.1, -2.25)| = 0.04795 m. Both A (SM' 0) and B are below BM_min 0.05, so both carry
  // the same penalty and the scores decide: A 0.7 * 0.5 = 0.35, B 0.7 * 0.49 + 0.3 * 0.04795
  // = 0.3574. The paper picks A (larger KM, same SM); the extended model B. The state
  // records SM over all feet on the ground, 0.6802 m.
  const Vec2 b(-0.1, -1.17);
  const NextLiftCase c({b});
  const Robot robot(io::load_robot("elspider"));
  const TransitionModel model(robot, c.terrain, extended_without_standing(), L(3));
  EXPECT_NEAR(model.kinematic_margin(c.x, 3), std::sqrt(0.86 * 0.86 - 0.11 * 0.11) - 0.6977, 1e-3);
  EXPECT_NEAR(model.kinematic_margin(c.x, 4), 0.5, 1e-9);
  double margin = 0;
  EXPECT_EQ(c.landing(preset_params("paper"), &margin), c.terrain.find(Vec2(0, -1.08), 1e-9));
  EXPECT_NEAR(margin, kSmAllFive, 1e-9);
  EXPECT_EQ(c.landing(extended_without_standing(), &margin), c.terrain.find(b, 1e-9));
  EXPECT_NEAR(margin, kSmAllFive, 1e-9);
}

TEST(NextLiftFootholds, ALandingAfterWhichTheNextLegCannotLiftRanksLast) {
  // C = (-0.2, -1.17), (-0.2, -0.59) from L5's coxa end: KM 0.39 m (the outer radius is not
  // met: |(-0.59, -0.59)| = 0.834 m); SM' = 0.2 * 1.08 / |(-0.2, -2.25)| = 0.09562 m >=
  // BM_min. Without the penalty A would win even in the extended score (0.35 against
  // 0.7 * 0.39 + 0.3 * 0.09562 = 0.3017); with it A, after which L4 cannot be lifted
  // (SM' = 0 < BM_min), ranks after C. The paper picks A.
  const Vec2 cpt(-0.2, -1.17);
  const NextLiftCase c({cpt});
  EXPECT_EQ(c.landing(preset_params("paper")), c.terrain.find(Vec2(0, -1.08), 1e-9));
  EXPECT_EQ(c.landing(extended_without_standing()), c.terrain.find(cpt, 1e-9));
}

TEST(NextLiftReplacement, AFootIsSteppedBackForTheNextLiftWhenThatScoresAtLeastProgressEpsBetter) {
  // The re-placement towards the next lift (§7.2) of L5 (support L1 L2 L4 L6, the body
  // staying), scored 0.7 KM + 0.3 SM' in the polygon without R = L4, against L5's current
  // foothold A: 0.7 * 0.5 + 0.3 * 0 = 0.35.
  //  B' = (-0.1, -1.18), (-0.1, -0.6) from the coxa end: KM = u - v = 0.5 m (the outer
  //  radius is not met: |(-0.6, -0.6)| = 0.849 m), SM' = 0.1 * 1.08 / |(-0.1, -2.26)| =
  //  0.04774 m: 0.3643 >= 0.35 + progress_eps 0.01: offered, L5 moves to B'.
  //  B = (-0.1, -1.17) alone: 0.3574 < 0.36: not offered.
  // The paper's re-placement move (§7.2, score over all feet) is no better at either point
  // (same KM or less, the same SM 0.6802 m), so any step-0 landing of L5 alone is this rule.
  const LegMask s = static_cast<LegMask>(L(1) | L(2) | L(4) | L(6));
  const Robot robot(io::load_robot("elspider"));
  for (bool offered : {true, false}) {
    SCOPED_TRACE(offered ? "B'" : "B");
    const Vec2 p = offered ? Vec2(-0.1, -1.18) : Vec2(-0.1, -1.17);
    const NextLiftCase c({p});
    const TransitionModel model(robot, c.terrain, extended_without_standing(), L(3));
    std::vector<HexState> next;
    model.successors(c.x, next);
    int found = 0;
    for (const HexState& y : next)
      if (y.support == s && y.body == c.x.body) {
        ++found;
        EXPECT_EQ(y.foot[4], c.terrain.find(p, 1e-9));
        EXPECT_TRUE(y.replaced);
        EXPECT_NEAR(y.margin, kSmAllFive, 1e-9);
      }
    EXPECT_EQ(found, offered ? 1 : 0);
  }
}

TEST(FreeGait, WithARearLegBrokenTheLookAheadWalksFlatGroundToTheGoal) {
  // The one-step rules stall with L3 or L4 broken on flat ground (docs/model.md §8.2: L4,
  // the only rear leg left, reaches the back of its workspace with L2 and L5 in front of the
  // COG, so it can be neither lifted nor carried on). The look-ahead must reach the goal
  // (8 m), with a plan that passes the check, and L3/L4 never lands (broken at the start,
  // standing: it holds a body that stands still until it is lifted).
  const MapSpec flat = io::load_map("flat");
  for (int leg : {3, 4}) {
    SCOPED_TRACE("L" + std::to_string(leg));
    const Plan plan = make_plan(request(flat, preset_params("extended"), FaultSchedule::from_mask(L(leg))));
    EXPECT_EQ(plan.result.status, PlanStatus::Goal) << plan.result.reason;
    EXPECT_GE(plan.result.advance, 8.0 - 1e-9);
    EXPECT_EQ(violations_text(check_plan(plan)), "");
    ASSERT_GE(plan.states.size(), 3u);
    expect_broken_leg_rule(plan, leg - 1, 0);
  }
}

TEST(FreeGait, WithNoLegBrokenTheFreeGaitIsTheOneStepExpert) {
  // The look-ahead applies only while a leg is broken: a healthy extended run takes, at
  // every state, exactly the one-step expert's action.
  const MapSpec flat = io::load_map("flat");
  PlanRun run(request(flat, preset_params("extended"), {}));
  run.run_to_end();
  const auto& states = run.committed();
  ASSERT_GE(states.size(), 3u);
  for (std::size_t i = 0; i + 1 < states.size(); ++i) {
    HexState a, b;
    ASSERT_TRUE(run.model().expert_step(states[i], a));
    ASSERT_TRUE(run.model().free_gait_step(states[i], b));
    EXPECT_TRUE(a == b && a == states[i + 1]) << i;
  }
}

// Footholds only at y <= 0.4 (a 0.1 m grid; the start pad besides): L2's workspace reaches
// no lower than 0.58 + 0.2 sin 45 = 0.721 m left of the body centre (its inner corners,
// docs/model.md §7.4), so once lifted L2 can land only with the body at y <= 0.4 - 0.721 =
// -0.321 m.
MapSpec cliff_map() { return grid_map("cliff", Vec2(4, 0), Vec2(-2, -2.5), Vec2(10.5, 0.4), 2.5); }

TEST(Sway, WithALegBrokenTheHeadingLetsTheSwingLegsLand) {
  // L3 broken: with L2 held up as well, the legs out are the neighbours L2 and L3, and L1
  // can then never swing (it needs L4 L5 L6, three neighbours, §7.4), so the walk needs L2
  // to land each time it swings, which needs the body swayed to y <= -0.321 m. Straight
  // full steps (heading 0) keep y = 0 and leave L2 without a foothold; the heading rule
  // (§7.1) takes a heading whose full step lets every working swing leg land. The free gait
  // draws no random numbers: it reaches the goal, and wherever L2 stands after its first
  // lift the body is at y <= -0.321 m.
  const Plan plan = make_plan(request(cliff_map(), preset_params("extended"), FaultSchedule::from_mask(L(3))));
  EXPECT_TRUE(plan.result.reached_goal) << plan.result.reason;
  // Each swing of L2 that lands on the grid (every foothold above y = 0.4 is a start-pad
  // point) ends with the body at y <= -0.321 m.
  int grid_landings = 0;
  for (std::size_t i = 1; i < plan.states.size(); ++i) {
    const StateRecord& st = plan.states[i];
    if (!st.support || has_leg(*st.support, 1) || !has_leg(st.contact, 1) || st.feet[1].y() > 0.4 + 1e-9) continue;
    ++grid_landings;
    EXPECT_LE(st.body.y(), -0.321 + 1e-9) << "state " << i;
  }
  EXPECT_GT(grid_landings, 0);
  EXPECT_EQ(violations_text(check_plan(plan)), "");
}

TEST(Crippled, ABrokenLegAndAHeldUpNeighbourLeaveALegThatCanNeverSwing) {
  // §7.4: three neighbouring legs never hold the COG, so with two legs out only the
  // opposite pairs (L1+L4, L2+L5, L3+L6) leave every remaining leg a swing; with three out
  // any swing leaves two feet down. The state: the start stance with some feet lifted.
  const Robot robot(io::load_robot("elspider"));
  const MapSpec map = cliff_map();
  std::vector<Vec2> pad;
  for (int i = 0; i < kLegs; ++i) pad.push_back(robot.nominal_foothold(i, map.start, map.start_yaw));
  const Terrain terrain(map, pad);
  struct Case {
    const char* what;
    LegMask broken, held;
    bool crippled;
  } cases[] = {
      {"L3 broken, L2 held up: L1 needs L4 L5 L6", L(3), L(2), true},
      {"L3 broken, L4 held up: L3's neighbour", L(3), L(4), true},
      {"L5 broken, L2 held up: the opposite pair", L(5), L(2), false},
      {"L3 broken alone", L(3), 0, false},
      {"L3 broken, L1 and L6 held up: three out", L(3), static_cast<LegMask>(L(1) | L(6)), true},
      {"no leg broken, L2 and L3 held up", 0, static_cast<LegMask>(L(2) | L(3)), false},
  };
  for (const char* preset : {"extended", "paper"}) {
    const TransitionModel model(robot, terrain, preset_params(preset), 0);
    for (const Case& c : cases) {
      SCOPED_TRACE(std::string(preset) + ": " + c.what);
      HexState x = model.start_state();
      x.broken = c.broken;
      for (int i = 0; i < kLegs; ++i)
        if (has_leg(static_cast<LegMask>(c.broken | c.held), i)) x.foot[i] = kNoFoothold;
      // The paper preset's search never uses it: false there.
      EXPECT_EQ(model.crippled(x), std::string(preset) == "extended" && c.crippled);
    }
  }
}

namespace {
// A plan of one transition on `flat` (extended preset, every leg broken while the robot
// stands): the body moves `dx` along +x (the goal direction) on all six feet, which stay at
// their start footholds.
Plan six_broken_legs_carry(double dx) {
  Plan plan;
  plan.method = Method::FreeGait;
  plan.params = preset_params("extended");
  plan.robot = io::load_robot("elspider");
  plan.map = io::load_map("flat");
  plan.broken = kAllLegs;
  plan.faults = FaultSchedule::from_mask(kAllLegs);
  const Robot robot(plan.robot);
  StateRecord start;
  for (int i = 0; i < kLegs; ++i) start.feet[i] = robot.nominal_foothold(i, Vec2::Zero(), 0.0);
  start.contact = kAllLegs;
  // The start pad is the regular hexagon of radius 1.08 m: its edges lie 1.08 cos 30 deg
  // = 0.93531 m from the COG.
  start.margin = 1.08 * std::cos(M_PI / 6);
  StateRecord moved = start;
  moved.body = Vec2(dx, 0);
  moved.support = kAllLegs;
  moved.step = dx;
  // Moving along +x, the front edge L1-L6 (x = 0.93531) comes nearest: 0.93531 - dx (the
  // oblique edges lose only dx cos 60 deg).
  moved.margin = 1.08 * std::cos(M_PI / 6) - dx;
  plan.states = {start, moved};
  return plan;
}
}  // namespace

TEST(BrokenLegRule, ABodyThatMovesOnBrokenSupportLegsIsRejected) {
  // docs/model.md §7.3: a broken leg on the ground keeps its shape, so the body cannot move
  // relative to its planted foot. The rule as first specified let the broken legs carry a
  // moving body until some support state could lift them all; with all six broken none
  // can, so this plan passed `hexplan check` before. Every other invariant holds: the feet
  // stay in their workspaces over 0.1 m (the nominal foot has 0.5 m of reach either way),
  // the margin 0.83531 m is far above BM_min, the step is not null.
  const Plan plan = six_broken_legs_carry(0.1);
  const std::vector<Violation> v = check_plan(plan);
  ASSERT_EQ(v.size(), 1u) << violations_text(v);
  EXPECT_EQ(v[0].step, 1);
  EXPECT_NE(v[0].message.find("the body moves 0.1"), std::string::npos) << v[0].message;
  EXPECT_NE(v[0].message.find("L1, L2, L3, L4, L5, L6"), std::string::npos) << v[0].message;
}

TEST(BrokenLegRule, SixBrokenLegsOrAnAdjacentPairStandingNeverMoveTheBodyOnThem) {
  // With every leg broken no support state can lift them all (none has three legs left),
  // and with the body still on six feet nothing else can move: no action exists, so each
  // method stops at step 0. With L1+L2 broken standing, any transition whose support
  // holds L1 or L2 keeps the body exactly where it was, in every method's plan.
  const MapSpec flat = io::load_map("flat");
  for (Method method : {Method::FreeGait, Method::SlidingMcts, Method::FastMctsExpert, Method::Tripod, Method::Wave}) {
    SCOPED_TRACE(method_info(method).name);
    const Plan all = make_plan(request(flat, preset_params("extended"), FaultSchedule::from_mask(kAllLegs), method));
    EXPECT_EQ(all.result.steps, 0) << all.result.reason;
    EXPECT_EQ(all.result.status, PlanStatus::Stuck);
    const LegMask pair = static_cast<LegMask>(L(1) | L(2));
    const Plan adjacent = make_plan(request(flat, preset_params("extended"), FaultSchedule::from_mask(pair), method));
    EXPECT_EQ(violations_text(check_plan(adjacent)), "");
    for (std::size_t i = 1; i < adjacent.states.size(); ++i)
      if (*adjacent.states[i].support & adjacent.states[i - 1].contact & pair) {
        EXPECT_EQ(adjacent.states[i].body, adjacent.states[i - 1].body) << "transition " << i;
      }
  }
}

TEST(BrokenLegRule, EachLegBreakingMidWalkStaysDownOnlyWithTheBodyStill) {
  // Each leg in turn breaks at state 4 of the free gait on flat ground. From there, a
  // transition whose support state holds it keeps the body still; once lifted it never
  // lands again; the plan passes the check.
  const MapSpec flat = io::load_map("flat");
  for (int leg = 0; leg < kLegs; ++leg) {
    SCOPED_TRACE("L" + std::to_string(leg + 1));
    FaultSchedule faults;
    faults.step[leg] = 4;
    const Plan plan = make_plan(request(flat, preset_params("extended"), faults));
    ASSERT_GT(plan.states.size(), 5u);
    EXPECT_EQ(violations_text(check_plan(plan)), "");
    bool lifted = false;
    for (std::size_t i = 5; i < plan.states.size(); ++i) {
      const bool was_down = has_leg(plan.states[i - 1].contact, leg);
      if (was_down && has_leg(*plan.states[i].support, leg)) {
        EXPECT_EQ(plan.states[i].body, plan.states[i - 1].body) << i;
      }
      lifted = lifted || !has_leg(plan.states[i].contact, leg);
      if (lifted) {
        EXPECT_FALSE(has_leg(plan.states[i].contact, leg)) << i;
      }
    }
  }
}
