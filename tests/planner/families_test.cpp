// Terrain families (planner/terrain/families.h, docs/families.md) and the proofs that a fault
// set cannot reach the goal (planner/plan/fault_proof.h): every expected value is derived here
// from the family's definition or the robot's geometry, not taken from a run.
#include "plan/fault_proof.h"
#include "terrain/families.h"
#include "terrain/terrain.h"

#include "core/random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

using namespace hexplan;

namespace {

constexpr LegMask L(int n) { return leg_bit(n - 1); }

bool same_shapes(const std::vector<Shape>& a, const std::vector<Shape>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].kind != b[i].kind || a[i].min != b[i].min || a[i].max != b[i].max || a[i].center != b[i].center ||
        a[i].radius != b[i].radius || a[i].vertices != b[i].vertices)
      return false;
  return true;
}

bool same_map(const MapSpec& a, const MapSpec& b) {
  return a.name == b.name && a.description == b.description && a.bounds.xmin == b.bounds.xmin &&
         a.bounds.xmax == b.bounds.xmax && a.bounds.ymin == b.bounds.ymin && a.bounds.ymax == b.bounds.ymax &&
         a.start == b.start && a.start_yaw == b.start_yaw && a.goal == b.goal && a.resolution == b.resolution &&
         a.points == b.points && same_shapes(a.regions, b.regions) && same_shapes(a.holes, b.holes) &&
         a.random.has_value() == b.random.has_value();
}

bool whole_mm(double v) { return std::abs(v * 1000 - std::round(v * 1000)) < 1e-9; }

// Distance from p to the nearest other point of pts (brute force), and how many lie within
// `d` (1 + 1e-9).
std::pair<double, int> nearest(const std::vector<Vec2>& pts, std::size_t i, double d) {
  double best = INFINITY;
  int within = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (k == i) continue;
    const double dist = (pts[k] - pts[i]).norm();
    best = std::min(best, dist);
    within += dist <= d * (1 + 1e-9) ? 1 : 0;
  }
  return {best, within};
}

// At least `margin` inside the field on every side.
bool interior(const Bounds& b, const Vec2& p, double margin) {
  return p.x() >= b.xmin + margin && p.x() <= b.xmax - margin && p.y() >= b.ymin + margin && p.y() <= b.ymax - margin;
}

}  // namespace

TEST(Families, EachFamilyIsTheSameMapForTheSameSeedAndAnotherForAnother) {
  const std::vector<std::string> names = family_names();
  ASSERT_EQ(names.size(), 7u);
  for (const std::string& f : names) {
    SCOPED_TRACE(f);
    const MapSpec a = make_family_map(f, 7), b = make_family_map(f, 7), c = make_family_map(f, 8);
    EXPECT_TRUE(same_map(a, b));
    EXPECT_FALSE(same_map(a, c));
    // Different footholds, not only another name (flat differs in its resolution).
    EXPECT_TRUE(a.points != c.points || a.resolution != c.resolution || !same_shapes(a.regions, c.regions) ||
                !same_shapes(a.holes, c.holes));
    // The paper's field, named after the family and the seed.
    EXPECT_EQ(a.name, "family-" + f + "-seed7");
    EXPECT_EQ(c.name, "family-" + f + "-seed8");
    EXPECT_NE(a.description.find("seed 7"), std::string::npos) << a.description;
    EXPECT_EQ(a.bounds.xmin, -2);
    EXPECT_EQ(a.bounds.xmax, 10.5);
    EXPECT_EQ(a.bounds.ymin, -2.5);
    EXPECT_EQ(a.bounds.ymax, 2.5);
    EXPECT_EQ(a.start, Vec2(0, 0));
    EXPECT_EQ(a.start_yaw, 0);
    EXPECT_EQ(a.goal, Vec2(8, 0));
    EXPECT_FALSE(a.random.has_value());
    for (const Vec2& p : a.points) ASSERT_TRUE(a.bounds.contains(p)) << p.transpose();
    // The start pad is free: no hole holds a nominal start foothold.
    for (const Vec2& p : family_start_pad())
      for (const Shape& h : a.holes) EXPECT_FALSE(h.contains(p, false));
    EXPECT_FALSE(family_summary(f).empty());
  }
}

TEST(Families, AnUnknownFamilyIsRefusedNamingTheKnownOnes) {
  try {
    make_family_map("lava", 1);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("\"lava\""), std::string::npos) << what;
    for (const std::string& f : family_names()) EXPECT_NE(what.find(f), std::string::npos) << f << ": " << what;
  }
  EXPECT_TRUE(family_summary("lava").empty());
}

TEST(Families, EveryFamilyResolvesUnderTheMapLimit) {
  // Terrain throws past kMaxMapPoints; the densest draws are the finest spacings of each range.
  for (const std::string& f : family_names())
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE(f + " seed " + std::to_string(seed));
      const Terrain t(make_family_map(f, seed), family_start_pad());
      EXPECT_LE(t.size(), kMaxMapPoints);
      EXPECT_GT(t.size(), 6u);
    }
}

TEST(Families, FlatHasEveryGridPointOfItsResolutionPlusTheStartPadOffTheGrid) {
  // The region's grid points are the multiples of r in the field: with r = R mm, x = i R mm
  // for -2000 <= i R <= 10500, i.e. floor(2000 / R) + floor(10500 / R) + 1 columns, and
  // 2 floor(2500 / R) + 1 rows. The start pad (docs/model.md §2): 1.08 m from the centre at
  // 30, 90, 150, -150, -90, -30 deg; the four at +-30 and +-150 deg have x = +-1.08 cos 30 deg,
  // irrational, never on the grid; (0, +-1.08) is on it exactly when R divides 1080.
  bool seen_on = false, seen_off = false;
  for (std::uint64_t seed = 1; seed <= 200 && !(seen_on && seen_off && seed > 10); ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const FamilyMap fm = generate_family("flat", seed);
    const MapSpec& m = fm.map;
    ASSERT_TRUE(m.points.empty());
    ASSERT_EQ(m.regions.size(), 1u);
    EXPECT_EQ(m.regions[0].min, Vec2(-2, -2.5));
    EXPECT_EQ(m.regions[0].max, Vec2(10.5, 2.5));
    const double r = m.resolution;
    EXPECT_EQ(fm.draw.spacing, r);
    EXPECT_TRUE(whole_mm(r)) << r;
    const long R = std::lround(r * 1000);
    EXPECT_GE(R, 30);
    EXPECT_LE(R, 120);
    const long columns = 2000 / R + 10500 / R + 1, rows = 2 * (2500 / R) + 1;
    const bool on_grid = 1080 % R == 0;
    (on_grid ? seen_on : seen_off) = true;
    const Terrain t(m, family_start_pad());
    EXPECT_EQ(t.size(), static_cast<std::size_t>(columns * rows + 4 + (on_grid ? 0 : 2))) << "R = " << R;
  }
  EXPECT_TRUE(seen_on && seen_off) << "the seeds drew no resolution of each kind";
}

TEST(Families, JitteredMovesEachGridPointByAtMostAThirdOfTheSpacing) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const FamilyMap fm = generate_family("jittered", seed);
    const double s = fm.draw.spacing;
    EXPECT_TRUE(whole_mm(s));
    EXPECT_GE(s, 0.04 - 1e-12);
    EXPECT_LE(s, 0.12 + 1e-12);
    EXPECT_NEAR(fm.draw.jitter, s / 3, 1e-15);
    // An offset under s/3 < s/2 per axis keeps each point nearest its own node (i s, k s).
    std::set<std::pair<long, long>> nodes;
    double largest = 0;
    for (const Vec2& p : fm.map.points) {
      const long i = std::lround(p.x() / s), k = std::lround(p.y() / s);
      const double dx = std::abs(p.x() - static_cast<double>(i) * s), dy = std::abs(p.y() - static_cast<double>(k) * s);
      ASSERT_LE(dx, s / 3 + 1e-12) << p.transpose();
      ASSERT_LE(dy, s / 3 + 1e-12) << p.transpose();
      largest = std::max({largest, dx, dy});
      EXPECT_TRUE(nodes.insert({i, k}).second) << "two points of node " << i << ", " << k;
    }
    EXPECT_GT(largest, s / 4);  // the offsets do spread over (0, s/3): thousands of draws
    // Every node at least s/3 inside the field keeps its point; no node outside it has one.
    long inner = 0, all = 0;
    for (long i = -200; i <= 300; ++i)
      for (long k = -100; k <= 100; ++k) {
        const Vec2 n(static_cast<double>(i) * s, static_cast<double>(k) * s);
        all += fm.map.bounds.contains(n) ? 1 : 0;
        inner += interior(fm.map.bounds, n, s / 3 + 1e-9) ? 1 : 0;
      }
    EXPECT_GE(static_cast<long>(fm.map.points.size()), inner);
    EXPECT_LE(static_cast<long>(fm.map.points.size()), all);
  }
}

TEST(Families, RotatedIsASquareLatticeOfItsSpacingAtItsAngle) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const FamilyMap fm = generate_family("rotated", seed);
    const double s = fm.draw.spacing, a = fm.draw.angle_deg * M_PI / 180;
    EXPECT_TRUE(whole_mm(s));
    EXPECT_GE(s, 0.04 - 1e-12);
    EXPECT_LE(s, 0.12 + 1e-12);
    EXPECT_GE(fm.draw.angle_deg, 0);
    EXPECT_LT(fm.draw.angle_deg, 90);
    EXPECT_GE(fm.draw.offset.x(), 0);
    EXPECT_LE(fm.draw.offset.x(), s);
    const std::vector<Vec2>& pts = fm.map.points;
    const Vec2 e1(std::cos(a), std::sin(a)), e2(-std::sin(a), std::cos(a));
    for (const Vec2& p : pts) {  // o + i s e1 + k s e2 with whole i, k
      const double u = (p - fm.draw.offset).dot(e1) / s, v = (p - fm.draw.offset).dot(e2) / s;
      ASSERT_NEAR(u, std::round(u), 1e-6);
      ASSERT_NEAR(v, std::round(v), 1e-6);
    }
    // The nearest neighbour of each point is s away; a point s inside the field has its 4.
    int checked = 0;
    for (std::size_t i = 0; i < pts.size(); i += 97) {
      const auto [d, n] = nearest(pts, i, s);
      EXPECT_NEAR(d, s, 1e-9);
      if (interior(fm.map.bounds, pts[i], s + 1e-6)) {
        EXPECT_EQ(n, 4) << pts[i].transpose();
        ++checked;
      }
    }
    EXPECT_GT(checked, 20);
    // Area / s^2 points, give or take the points along the border.
    const double expected = 12.5 * 5 / (s * s), border = 2 * (12.5 + 5) / s + 4;
    EXPECT_NEAR(static_cast<double>(pts.size()), expected, border);
  }
}

TEST(Families, HexagonalHasSixNeighboursAtTheSpacing) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const FamilyMap fm = generate_family("hexagonal", seed);
    const double s = fm.draw.spacing, a = fm.draw.angle_deg * M_PI / 180, row = s * std::sqrt(3.0) / 2;
    EXPECT_TRUE(whole_mm(s));
    EXPECT_GE(s, 0.05 - 1e-12);
    EXPECT_LE(s, 0.12 + 1e-12);
    EXPECT_GE(fm.draw.angle_deg, 0);
    EXPECT_LT(fm.draw.angle_deg, 60);
    const std::vector<Vec2>& pts = fm.map.points;
    const Vec2 e1(std::cos(a), std::sin(a)), e2(-std::sin(a), std::cos(a));
    for (const Vec2& p : pts) {  // rows k s sqrt(3)/2 apart, odd rows shifted by s/2
      const double v = (p - fm.draw.offset).dot(e2) / row;
      ASSERT_NEAR(v, std::round(v), 1e-6);
      const long k = std::lround(v);
      const double u = (p - fm.draw.offset).dot(e1) / s - ((k & 1) ? 0.5 : 0.0);
      ASSERT_NEAR(u, std::round(u), 1e-6);
    }
    int checked = 0;
    for (std::size_t i = 0; i < pts.size(); i += 131) {
      const auto [d, n] = nearest(pts, i, s);
      EXPECT_NEAR(d, s, 1e-9);
      if (interior(fm.map.bounds, pts[i], s + 1e-6)) {
        EXPECT_EQ(n, 6) << pts[i].transpose();
        ++checked;
      }
    }
    EXPECT_GT(checked, 20);
    // One point per cell of area s * s sqrt(3)/2.
    const double expected = 12.5 * 5 / (s * row), border = 2 * (12.5 + 5) / row + 4;
    EXPECT_NEAR(static_cast<double>(pts.size()), expected, border);
  }
}

TEST(Families, DenseRandomDrawsOneToFiveThousandPoints) {
  std::set<int> counts;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const FamilyMap fm = generate_family("dense-random", seed);
    EXPECT_GE(fm.map.points.size(), 1000u);
    EXPECT_LE(fm.map.points.size(), 5000u);
    EXPECT_EQ(static_cast<int>(fm.map.points.size()), fm.draw.count);
    EXPECT_NE(fm.map.description.find(std::to_string(fm.draw.count) + " footholds"), std::string::npos);
    counts.insert(fm.draw.count);
  }
  EXPECT_GT(counts.size(), 5u);  // the count is drawn, not fixed
}

TEST(Families, SteppingStonesHaveTheirSidesAndGapsAndEveryWorkspaceAFoothold) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const FamilyMap fm = generate_family("stepping-stones", seed);
    const MapSpec& m = fm.map;
    const Bounds& b = m.bounds;
    EXPECT_EQ(m.resolution, 0.05);
    ASSERT_EQ(m.regions.size(), static_cast<std::size_t>(fm.draw.count) + 6);
    // The last six: a 0.3 m stone centred on each nominal start foothold.
    const std::vector<Vec2> pad = family_start_pad();
    for (int leg = 0; leg < 6; ++leg) {
      const Shape& s = m.regions[static_cast<std::size_t>(fm.draw.count + leg)];
      EXPECT_NEAR((s.max - s.min).x(), 0.3, 1e-12);
      EXPECT_NEAR((s.max - s.min).y(), 0.3, 1e-12);
      EXPECT_NEAR(((s.min + s.max) / 2 - pad[static_cast<std::size_t>(leg)]).norm(), 0, 1e-12);
    }
    // The others, in columns (same x range): sides in [0.25, 0.8] unless cut by the field's
    // edge, gaps between columns and between the stones of a column in [0.05, 0.3].
    std::map<std::pair<double, double>, std::vector<std::pair<double, double>>> columns;
    for (int k = 0; k < fm.draw.count; ++k) {
      const Shape& s = m.regions[static_cast<std::size_t>(k)];
      ASSERT_EQ(s.kind, Shape::Kind::Rect);
      ASSERT_TRUE(b.contains(s.min) && b.contains(s.max));
      columns[{s.min.x(), s.max.x()}].push_back({s.min.y(), s.max.y()});
    }
    const auto side_ok = [](double lo, double hi, double field_lo, double field_hi) {
      const double side = hi - lo;
      if (lo == field_lo || hi == field_hi) return side > 0 && side <= 0.8 + 1e-9;  // cut by the edge
      return side >= 0.25 - 1e-9 && side <= 0.8 + 1e-9;
    };
    double last_x = -INFINITY;
    for (auto& [x, stones] : columns) {
      EXPECT_TRUE(side_ok(x.first, x.second, b.xmin, b.xmax)) << x.first << " " << x.second;
      if (last_x > -INFINITY) {
        EXPECT_GE(x.first - last_x, 0.05 - 1e-9);
        EXPECT_LE(x.first - last_x, 0.3 + 1e-9);
      }
      last_x = x.second;
      std::sort(stones.begin(), stones.end());
      for (std::size_t i = 0; i < stones.size(); ++i) {
        EXPECT_TRUE(side_ok(stones[i].first, stones[i].second, b.ymin, b.ymax));
        if (i > 0) {
          EXPECT_GE(stones[i].first - stones[i - 1].second, 0.05 - 1e-9);
          EXPECT_LE(stones[i].first - stones[i - 1].second, 0.3 + 1e-9);
        }
      }
      // The column covers the field's width: no gap of more than 0.3 m at either edge.
      EXPECT_LE(stones.front().first, b.ymin + 0.3 + 1e-9);
      EXPECT_GE(stones.back().second, b.ymax - 0.3 - 1e-9);
    }
    EXPECT_LE(columns.begin()->first.first, b.xmin + 0.3 + 1e-9);  // and the columns its length
    EXPECT_GE(columns.rbegin()->first.second, b.xmax - 0.3 - 1e-9);
    // Gaps <= 0.3 m and a 0.05 m grid: every axis-aligned 0.35 m square in the field holds a
    // foothold (the argument in families.cpp), hence so does every workspace in the field.
    const Terrain t(m, pad);
    Rng rng(seed);
    for (int trial = 0; trial < 300; ++trial) {
      const Vec2 lo(rng.uniform(b.xmin, b.xmax - 0.35), rng.uniform(b.ymin, b.ymax - 0.35));
      bool found = false;
      for (const Vec2& p : t.footholds())
        if (p.x() >= lo.x() && p.x() <= lo.x() + 0.35 && p.y() >= lo.y() && p.y() <= lo.y() + 0.35) {
          found = true;
          break;
        }
      ASSERT_TRUE(found) << "no foothold in the 0.35 m square at " << lo.transpose();
    }
  }
}

TEST(Families, RubbleHasItsHolesAwayFromTheStartPadAndNoFootholdInThem) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const FamilyMap fm = generate_family("rubble", seed);
    const MapSpec& m = fm.map;
    const double r = m.resolution;
    EXPECT_TRUE(whole_mm(r));
    EXPECT_GE(r, 0.05 - 1e-12);
    EXPECT_LE(r, 0.1 + 1e-12);
    EXPECT_GE(fm.draw.coverage, 0.05 - 1e-12);
    EXPECT_LE(fm.draw.coverage, 0.2 + 1e-12);
    ASSERT_EQ(m.regions.size(), 1u);
    ASSERT_EQ(static_cast<int>(m.holes.size()), fm.draw.count);
    EXPECT_GT(fm.draw.count, 0);
    const std::vector<Vec2> pad = family_start_pad();
    double area = 0;
    for (const Shape& h : m.holes) {
      ASSERT_EQ(h.kind, Shape::Kind::Circle);
      EXPECT_GE(h.radius, 0.1 - 1e-12);
      EXPECT_LE(h.radius, 0.7 + 1e-12);
      area += M_PI * h.radius * h.radius;
      for (const Vec2& p : pad) EXPECT_GE((p - h.center).norm(), h.radius + 0.3 - 1e-12);
    }
    EXPECT_LE(area, fm.draw.coverage * 12.5 * 5 + 1e-9);
    // The footholds: the grid points (multiples of r, as in the flat test) outside every hole,
    // and the six start feet (off the grid: x = +-1.08 cos 30 deg is irrational; (0, +-1.08)
    // when r does not divide 1.08).
    const long R = std::lround(r * 1000);
    std::size_t expected = 0;
    for (long i = -(2000 / R); i <= 10500 / R; ++i)
      for (long k = -(2500 / R); k <= 2500 / R; ++k) {
        const Vec2 p(static_cast<double>(i) * r, static_cast<double>(k) * r);
        bool in_hole = false;
        for (const Shape& h : m.holes) in_hole = in_hole || (p - h.center).norm() < h.radius;
        expected += in_hole ? 0 : 1;
      }
    expected += 4 + (1080 % R == 0 ? 0 : 2);
    const Terrain t(m, pad);
    EXPECT_EQ(t.size(), expected);
    for (const Vec2& p : t.footholds())
      for (const Shape& h : m.holes) ASSERT_GE((p - h.center).norm(), h.radius - 1e-9) << p.transpose();
  }
}

TEST(FaultProof, ThreeNeighboursCannotHoldTheCogAndTheBoundIsTheirSectorsReach) {
  const Robot robot{RobotGeometry{}};
  // docs/model.md §7.4: L4, L5, L6 reach at most y = -0.58 sin 30 deg + 0.86 sin 15 deg (the
  // outer corners of L4's and L6's sectors), along a horizontal edge of their hull that spans
  // x = 0, so the body centre lies that far outside: the bound is that y.
  const double reach = -0.58 * std::sin(M_PI / 6) + 0.86 * std::sin(M_PI / 12);
  EXPECT_NEAR(stance_margin_bound(robot, static_cast<LegMask>(L(4) | L(5) | L(6))), reach, 1e-9);
  // By the 60 deg symmetry the same for L1, L2, L3 (mirror image).
  EXPECT_NEAR(stance_margin_bound(robot, static_cast<LegMask>(L(1) | L(2) | L(3))), reach, 1e-9);
  // Fewer than three legs hold no support state.
  EXPECT_EQ(stance_margin_bound(robot, static_cast<LegMask>(L(1) | L(4))), -INFINITY);
  // The bound is an upper bound: at least the best margin the grid search finds.
  const StanceCheck st = check_stance(robot, static_cast<LegMask>(L(3) | L(4) | L(5) | L(6)), 0.05);
  ASSERT_FALSE(st.possible);
  EXPECT_LE(st.best_margin, stance_margin_bound(robot, static_cast<LegMask>(L(4) | L(5) | L(6))) + 1e-12);
  // Diameter of a 0.2-0.86 m, +-45 deg sector: the outer corners' chord 2 * 0.86 sin 45 deg
  // (against 0.86 - 0.2 along a ray and sqrt(0.2^2 + 0.86^2) across the corners).
  EXPECT_NEAR(workspace_diameter(robot), 2 * 0.86 * std::sin(M_PI / 4), 1e-12);
}

TEST(FaultProof, APairOfNeighboursIsProvenStuckOnlyFarEnoughFromTheGoal) {
  const Robot robot{RobotGeometry{}};
  const double bm_min = 0.05;
  const LegMask pair = static_cast<LegMask>(L(1) | L(2));
  const StanceCheck st = check_stance(robot, static_cast<LegMask>(kAllLegs & ~pair), bm_min);
  ASSERT_FALSE(st.possible);
  // A stuck run: two states, the second at x = 0.3.
  Plan plan;
  plan.map.start = Vec2::Zero();
  plan.states.resize(2);
  plan.states[1].body = Vec2(0.3, 0);
  plan.result.steps = 1;
  plan.result.stop = StopReason::NoProgress;
  const double walk = 2 * 2 * 0.86 * std::sin(M_PI / 4);  // 2 workspace diameters, 2.432 m
  // L1 + L2 leave L3-L6, and L3's swing needs L4 L5 L6 (§7.4): the first working leg checked.
  plan.map.goal = Vec2(8, 0);
  FaultProof p = prove_goal_unreachable(robot, plan, pair, 0, st, bm_min);
  EXPECT_TRUE(p.proven);
  EXPECT_EQ(p.kind, "stance");
  EXPECT_EQ(p.leg, 2);
  EXPECT_NEAR(p.bound, -0.58 * std::sin(M_PI / 6) + 0.86 * std::sin(M_PI / 12), 1e-9);
  EXPECT_NE(p.text.find("L3 can never swing"), std::string::npos) << p.text;
  // The goal just past / just within two workspace diameters of the fault's state.
  plan.map.goal = Vec2(walk + 0.01, 0);
  EXPECT_TRUE(prove_goal_unreachable(robot, plan, pair, 0, st, bm_min).proven);
  plan.map.goal = Vec2(walk - 0.01, 0);
  EXPECT_FALSE(prove_goal_unreachable(robot, plan, pair, 0, st, bm_min).proven);
  // Striking at step 1 (x = 0.3): the goal must lie beyond 0.3 + 2.432.
  plan.map.goal = Vec2(0.3 + walk - 0.01, 0);
  EXPECT_FALSE(prove_goal_unreachable(robot, plan, pair, 1, st, bm_min).proven);
  plan.map.goal = Vec2(0.3 + walk + 0.01, 0);
  EXPECT_TRUE(prove_goal_unreachable(robot, plan, pair, 1, st, bm_min).proven);
  // A fault at a step the plan never reached proves nothing.
  EXPECT_FALSE(prove_goal_unreachable(robot, plan, pair, 2, st, bm_min).proven);
  // An opposite pair can walk (§7.4): no proof.
  const LegMask opposite = static_cast<LegMask>(L(1) | L(4));
  const StanceCheck ok = check_stance(robot, static_cast<LegMask>(kAllLegs & ~opposite), bm_min);
  EXPECT_TRUE(ok.possible);
  EXPECT_FALSE(prove_goal_unreachable(robot, plan, opposite, 0, ok, bm_min).proven);
  // A run that reached the goal is never impossible.
  plan.result.reached_goal = true;
  EXPECT_FALSE(prove_goal_unreachable(robot, plan, pair, 0, st, bm_min).proven);
}

TEST(FaultProof, ARobotThatCannotStandAtTheStartIsProvenStuck) {
  const Robot robot{RobotGeometry{}};
  Plan plan;
  plan.map.goal = Vec2(8, 0);
  plan.states.resize(1);
  plan.result.steps = 0;
  plan.result.stop = StopReason::CannotStand;
  plan.result.reason = "cannot stand";
  const LegMask opposite = static_cast<LegMask>(L(1) | L(4));
  const StanceCheck ok = check_stance(robot, static_cast<LegMask>(kAllLegs & ~opposite), 0.05);
  const FaultProof p = prove_goal_unreachable(robot, plan, opposite, 0, ok, 0.05);
  EXPECT_TRUE(p.proven);
  EXPECT_EQ(p.kind, "cannot-stand");
  // Stopped for another reason at step 0: no proof.
  plan.result.stop = StopReason::NoFeasibleAction;
  EXPECT_FALSE(prove_goal_unreachable(robot, plan, opposite, 0, ok, 0.05).proven);
}
