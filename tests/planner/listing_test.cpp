// The lazily listed action space (TransitionModel::list_successors / land_listed, used by
// the MCTS expansion so that only the actions it tries are landed) and the sector geometry
// it rests on: AnnularSector::support, sectors_disjoint and contains_box.
//
// The listing must be the action space of docs/model.md §8.4 exactly: the same states in
// the same order. The reference below is built here from the definition, one land() per
// (feasible support state, step option) with null actions dropped, and compared with both
// successors() and list_successors() + land_listed(), on states along random walks.
#include "gait/transition.h"

#include <gtest/gtest.h>

#include "test_maps.h"

#include <cmath>
#include <vector>

using namespace hexplan;

namespace {

Terrain grid_terrain(const Robot& robot, double resolution, int random_points, std::uint64_t seed) {
  MapSpec m = resolution > 0 ? test::flat_field(resolution) : MapSpec{};
  m.bounds = Bounds{-2, 10.5, -2.5, 2.5};
  if (random_points > 0) m.points = random_field_points(m.bounds, random_points, seed);
  return Terrain(m, test::start_pad(robot, m));
}

// The action space from its definition (no re-placement moves: the paper preset).
std::vector<HexState> reference_space(const TransitionModel& model, const HexState& x) {
  std::vector<SupportOption> options;
  model.feasible_supports(x, options);
  std::vector<HexState> space, landed;
  std::array<double, 3> steps;
  for (const SupportOption& o : options) {
    const int n = TransitionModel::step_options(o.max_step, steps);
    for (int k = 0; k < n; ++k) {
      landed.clear();
      if (!model.land(x, o, steps[k], model.params().footholds_per_action, landed)) continue;
      for (const HexState& y : landed)
        if (!model.is_null(x, y)) space.push_back(y);
    }
  }
  return space;
}

// Exact equality of two successor lists (operator== skips advance, margin, index, ...).
void expect_same(const std::vector<HexState>& a, const std::vector<HexState>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("successor " + std::to_string(i));
    EXPECT_TRUE(a[i] == b[i]);
    EXPECT_EQ(a[i].advance, b[i].advance);
    EXPECT_EQ(a[i].margin, b[i].margin);
    EXPECT_EQ(a[i].index, b[i].index);
    EXPECT_EQ(a[i].broken, b[i].broken);
    EXPECT_EQ(a[i].replaced, b[i].replaced);
    EXPECT_FALSE(a[i].unlanded);
    EXPECT_FALSE(b[i].unlanded);
  }
}

struct WalkCounts {
  int states = 0, listed = 0, unlanded = 0;
};

// Along a random walk of up to `steps` transitions from the start: the three lists agree at
// every state. Returns how many entries were listed, and how many of them unlanded.
WalkCounts walk_and_compare(const TransitionModel& model, int steps, std::uint64_t seed) {
  WalkCounts c;
  Rng rng(seed);
  HexState x = model.start_state();
  std::vector<HexState> eager, listed;
  for (int t = 0; t < steps; ++t) {
    SCOPED_TRACE("state " + std::to_string(t));
    const std::vector<HexState> expected = reference_space(model, x);
    model.successors(x, eager);
    expect_same(eager, expected);
    model.list_successors(x, listed);
    ++c.states;
    c.listed += static_cast<int>(listed.size());
    for (HexState& y : listed) {
      if (y.unlanded) {
        ++c.unlanded;
        EXPECT_GE((y.body - x.body).norm(), model.params().progress_eps);  // never a null action
      }
      model.land_listed(x, y);
    }
    expect_same(listed, expected);
    HexState next;
    if (!model.random_step(x, rng, next)) break;
    x = next;
  }
  return c;
}

}  // namespace

// Sector apex (1, 2), axis along +x, radii 0.2-0.86 m, +-45 deg. Along +x the sector's
// farthest point is on its axis: 1 + 0.86 = 1.86. Along +y (outside the +-45 deg bearings)
// the cosine's best is at the 45 deg ray: 2 + 0.86 sin 45 = 2.60811. Along -x every bearing
// has a negative cosine, largest at either ray, -cos 45, taken at r_min: the sector's least
// x is 1 + 0.2 cos 45 (the inner arc's ends), so support = -(1 + 0.2 cos 45) = -1.14142.
TEST(SectorGeometry, SupportFunctionOfAnAnnularSector) {
  const AnnularSector s(Vec2(1, 2), 0.0, 0.2, 0.86, M_PI / 4);
  EXPECT_NEAR(s.support(Vec2(1, 0)), 1.86, 1e-12);
  EXPECT_NEAR(s.support(Vec2(0, 1)), 2 + 0.86 * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(s.support(Vec2(-1, 0)), -(1 + 0.2 * std::sqrt(0.5)), 1e-12);
  // Against a dense polar sampling of the sector: never below a sample, and within the
  // sampling's resolution (0.66 m / 200 radially, 90 deg / 400) of the best one.
  for (int k = 0; k < 64; ++k) {
    const Vec2 u(std::cos(2 * M_PI * k / 64), std::sin(2 * M_PI * k / 64));
    double best = -1e9;
    for (int i = 0; i <= 200; ++i)
      for (int j = 0; j <= 400; ++j) {
        const double r = 0.2 + 0.66 * i / 200, t = -M_PI / 4 + (M_PI / 2) * j / 400;
        best = std::max(best, u.dot(Vec2(1 + r * std::cos(t), 2 + r * std::sin(t))));
      }
    EXPECT_GE(s.support(u), best - 1e-12) << "direction " << k;
    EXPECT_LT(s.support(u), best + 4e-3) << "direction " << k;
  }
}

// Two sectors back to back: A from the origin along +x has every point at x >= 0.2 cos 45
// = 0.141; B from (-0.1, 0) along -x at x <= -0.241: disjoint. B' from (1, 0) along -x holds
// (0.5, 0) (0.5 m from its apex, on its axis), and so does A: not disjoint.
TEST(SectorGeometry, DisjointSectorsAreSeparatedAndOverlappingOnesAreNot) {
  const AnnularSector a(Vec2(0, 0), 0.0, 0.2, 0.86, M_PI / 4);
  const AnnularSector b(Vec2(-0.1, 0), M_PI, 0.2, 0.86, M_PI / 4);
  const AnnularSector b2(Vec2(1, 0), M_PI, 0.2, 0.86, M_PI / 4);
  EXPECT_TRUE(sectors_disjoint(a, b, 1e-3));
  EXPECT_FALSE(sectors_disjoint(a, b2, 1e-3));
  ASSERT_TRUE(a.contains(Vec2(0.5, 0)) && b2.contains(Vec2(0.5, 0)));
  // Soundness on the ElSpider's workspaces and on a robot with +-90 deg fans: a pair called
  // disjoint has no common point on a 5 mm grid. (The ElSpider's are all disjoint: the
  // listing of list_successors relies on it for its speed, not for its correctness.)
  for (double half_deg : {45.0, 90.0}) {
    RobotGeometry g;
    g.workspace_half_angle_deg = half_deg;
    const Robot robot(g);
    int disjoint_pairs = 0;
    for (int i = 0; i < kLegs; ++i)
      for (int j = i + 1; j < kLegs; ++j) {
        const AnnularSector si = robot.workspace(i, Vec2::Zero(), 0), sj = robot.workspace(j, Vec2::Zero(), 0);
        if (!sectors_disjoint(si, sj, 1e-3)) continue;
        ++disjoint_pairs;
        for (double x = -1.5; x <= 1.5; x += 0.005)
          for (double y = -1.5; y <= 1.5; y += 0.005)
            ASSERT_FALSE(si.contains(Vec2(x, y)) && sj.contains(Vec2(x, y))) << "L" << i + 1 << " L" << j + 1;
      }
    if (half_deg == 45) EXPECT_EQ(disjoint_pairs, 15);
    else EXPECT_LT(disjoint_pairs, 15);  // +-90 deg fans of neighbours overlap
  }
}

// A box claimed inside has every point inside: the box [0.3, 0.4]^2 seen from the apex of a
// sector with its axis at 45 deg (bearings 0-90 deg, radii 0.2-0.86) spans bearings
// 36.9-53.1 deg and distances 0.424-0.566 m: inside. A box across the 90 deg ray is not.
TEST(SectorGeometry, ContainsBoxOnlyForBoxesWhollyInside) {
  const AnnularSector s(Vec2(0, 0), M_PI / 4, 0.2, 0.86, M_PI / 4);
  EXPECT_TRUE(s.contains_box(Vec2(0.3, 0.3), Vec2(0.4, 0.4)));
  EXPECT_FALSE(s.contains_box(Vec2(-0.05, 0.3), Vec2(0.05, 0.4)));
  Rng rng(99);
  int inside_boxes = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec2 lo(rng.uniform(-1, 1), rng.uniform(-1, 1));
    const Vec2 hi = lo + Vec2(rng.uniform(0.01, 0.3), rng.uniform(0.01, 0.3));
    if (!s.contains_box(lo, hi)) continue;
    ++inside_boxes;
    for (int i = 0; i <= 10; ++i)
      for (int j = 0; j <= 10; ++j) {
        const Vec2 p(lo.x() + (hi.x() - lo.x()) * i / 10, lo.y() + (hi.y() - lo.y()) * j / 10);
        ASSERT_TRUE(s.contains(p)) << "box " << k;
      }
  }
  EXPECT_GT(inside_boxes, 50);  // the check is not vacuous
}

// The listing equals the action space on a dense grid (every tripod and most other support
// states moving the body: many entries unlanded), on a random field, with L3 broken, and
// for a robot whose +-90 deg workspaces overlap (neighbouring swing legs may compete for a
// foothold, so those landings are done at once).
TEST(ActionSpaceListing, EqualsTheSpaceLandedAtOnce) {
  struct Case {
    const char* name;
    double half_deg;
    double resolution;
    int random_points;
    LegMask broken;
    int per_action;
  };
  const Case cases[] = {{"grid", 45, 0.1, 0, 0, 1},          {"random field", 45, 0, 300, 0, 1},
                        {"grid, L3 broken", 45, 0.1, 0, leg_bit(2), 1}, {"grid, 2 per action", 45, 0.1, 0, 0, 2},
                        {"+-90 deg fans", 90, 0.1, 0, 0, 1}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    RobotGeometry g;
    g.workspace_half_angle_deg = c.half_deg;
    const Robot robot(g);
    const Terrain terrain = grid_terrain(robot, c.resolution, c.random_points, 5);
    Params params;  // the paper preset
    params.footholds_per_action = c.per_action;
    const TransitionModel model(robot, terrain, params, c.broken);
    WalkCounts total;
    for (std::uint64_t seed = 1; seed <= 20 && total.states < 40; ++seed) {  // walks may stop early
      const WalkCounts w = walk_and_compare(model, 25, seed);
      total.states += w.states;
      total.listed += w.listed;
      total.unlanded += w.unlanded;
    }
    EXPECT_GT(total.states, 30);
    EXPECT_GT(total.listed, 100);
    if (c.per_action > 1) EXPECT_EQ(total.unlanded, 0);  // several combinations: landed at once
    else EXPECT_GT(total.unlanded, total.listed / 4);    // most body moves are left to land
  }
}

// The one landing the listing must not defer: two swing legs whose workspaces overlap and
// whose only candidate is the same foothold. Robot with +-90 deg fans (apexes 0.58 m out on
// the hip bearings: L1 (0.502, 0.29), L6 (0.502, -0.29)); L1 and L6 up; support feet L2
// (0.3, 0.9), L3 (-0.9, 0.5), L4 (-0.9, -0.5), L5 (0.3, -0.9), each inside its own fan (L2:
// 0.44 m from its apex at 47 deg, 43 deg off its axis; L3 0.45 m at 152 deg; L4, L5 mirrored).
// The quadrilateral of the four holds the COG (origin) 0.3 m from its front edge x = 0.3,
// so the support state L2 L3 L4 L5 is feasible and moves the body. The one other foothold,
// P = (1.1, 0), lies in both L1's and L6's fans (0.665 m from each apex, 56 deg off the
// axis) for every step this support state allows (MS <= 0.36 m: the steps leave P 0.33-0.67
// m out, within 74 deg of each axis), and the support feet are occupied: both swing legs'
// only candidate is P, no combination is distinct, and that action does not exist.
TEST(ActionSpaceListing, CompetingSwingLegsAreLandedAtOnce) {
  RobotGeometry g;
  g.workspace_half_angle_deg = 90;
  const Robot robot(g);
  MapSpec m;
  m.points = {Vec2(0.3, 0.9), Vec2(-0.9, 0.5), Vec2(-0.9, -0.5), Vec2(0.3, -0.9), Vec2(1.1, 0)};
  const Terrain terrain(m, {});
  const TransitionModel model(robot, terrain, Params{}, 0);
  HexState x;  // (the map has no start pad: the state is built here)
  x.body = Vec2::Zero();
  x.foot = {kNoFoothold, terrain.find(Vec2(0.3, 0.9), 1e-9), terrain.find(Vec2(-0.9, 0.5), 1e-9),
            terrain.find(Vec2(-0.9, -0.5), 1e-9), terrain.find(Vec2(0.3, -0.9), 1e-9), kNoFoothold};
  x.margin = 0.3;
  const LegMask middle = leg_bit(1) | leg_bit(2) | leg_bit(3) | leg_bit(4);
  std::vector<SupportOption> options;
  model.feasible_supports(x, options);
  const auto it = std::find_if(options.begin(), options.end(), [&](const SupportOption& o) { return o.support == middle; });
  ASSERT_NE(it, options.end());
  EXPECT_NEAR(it->cog_margin, 0.3, 1e-9);
  ASSERT_GE(it->max_step, 3 * Params{}.progress_eps);  // every step moves the body
  ASSERT_LE(it->max_step, 0.36);
  std::vector<HexState> landed;
  EXPECT_FALSE(model.land(x, *it, it->max_step, 1, landed));  // the two legs compete for P
  const std::vector<HexState> expected = reference_space(model, x);
  for (const HexState& y : expected) EXPECT_NE(y.support, middle);
  std::vector<HexState> listed;
  model.list_successors(x, listed);
  for (const HexState& y : listed) EXPECT_FALSE(y.unlanded && y.support == middle);
  for (HexState& y : listed) model.land_listed(x, y);
  expect_same(listed, expected);
}
