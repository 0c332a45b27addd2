// Hull, centroid, area, margins, offsets and workspace sectors on hand-computed cases.
#include "geometry/polygon.h"
#include "geometry/sector.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace hexplan;

namespace {
ConvexPolygon hull(std::initializer_list<Vec2> pts) {
  std::vector<Vec2> v(pts);
  return convex_hull(v.data(), static_cast<int>(v.size()));
}
}  // namespace

TEST(Polygon, HullDropsInteriorAndCollinearPointsCounterClockwise) {
  const ConvexPolygon sq = hull({{2, 2}, {0, 0}, {1, 1}, {2, 0}, {1, 0}, {0, 2}});
  ASSERT_EQ(sq.size(), 4);
  EXPECT_EQ(sq[0], Vec2(0, 0));
  EXPECT_EQ(sq[1], Vec2(2, 0));
  EXPECT_EQ(sq[2], Vec2(2, 2));
  EXPECT_EQ(sq[3], Vec2(0, 2));
  EXPECT_DOUBLE_EQ(polygon_area(sq), 4.0);
}

TEST(Polygon, TriangleAreaAndCentroid) {
  const ConvexPolygon t = hull({{0, 0}, {4, 0}, {0, 3}});
  EXPECT_DOUBLE_EQ(polygon_area(t), 6.0);
  const Vec2 c = polygon_centroid(t);
  EXPECT_NEAR(c.x(), 4.0 / 3.0, 1e-12);
  EXPECT_NEAR(c.y(), 1.0, 1e-12);
}

TEST(Polygon, StabilityMarginIsSignedDistanceToNearestEdge) {
  const ConvexPolygon sq = hull({{0, 0}, {2, 0}, {2, 2}, {0, 2}});
  EXPECT_DOUBLE_EQ(stability_margin(sq, {1, 1}), 1.0);
  EXPECT_DOUBLE_EQ(stability_margin(sq, {0.5, 1}), 0.5);
  EXPECT_DOUBLE_EQ(stability_margin(sq, {3, 1}), -1.0);
  // The 3-4-5 triangle's incircle has radius A / s = 6 / 6 = 1 at (1, 1).
  const ConvexPolygon t = hull({{0, 0}, {4, 0}, {0, 3}});
  EXPECT_NEAR(stability_margin(t, {1, 1}), 1.0, 1e-12);
  // A segment bounds nothing: minus the distance to it.
  const ConvexPolygon seg = hull({{0, 0}, {2, 0}});
  EXPECT_DOUBLE_EQ(stability_margin(seg, {1, 0.5}), -0.5);
}

TEST(Polygon, StarHullMarginUntilStopsAtTheFirstEdgeThatGivesUp) {
  // The square [-1, 1]^2 in counter-clockwise order with a reflex point (0.9, 0) between
  // the first two corners, which the star pass drops. Seen from p = (-0.5, 0) the hull's
  // edges, at positions 0-3 from (1, -1), lie at distances 1.5 (x = 1), 1 (y = 1),
  // 0.5 (x = -1) and 1 (y = -1).
  const Vec2 pts[5] = {{1, -1}, {0.9, 0}, {1, 1}, {-1, 1}, {-1, -1}};
  const Vec2 p(-0.5, 0);
  int calls = 0;
  auto never = [&](double) {
    ++calls;
    return false;
  };
  int first_edge = 0;
  EXPECT_DOUBLE_EQ(star_hull_margin_until(pts, 5, p, never, first_edge), 0.5);  // all four edges: the margin
  EXPECT_EQ(calls, 4);
  EXPECT_EQ(first_edge, 2);  // the edge x = -1
  EXPECT_DOUBLE_EQ(star_hull_margin(pts, 5, p), 0.5);
  // Giving up once the least distance is at most 1.2, from edge 0: after edges 0 and 1,
  // with 1 (at least the margin 0.5, as promised), and edge 1 as the next hint.
  calls = 0;
  first_edge = 0;
  auto below = [&](double least) {
    ++calls;
    return least <= 1.2;
  };
  EXPECT_DOUBLE_EQ(star_hull_margin_until(pts, 5, p, below, first_edge), 1.0);
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(first_edge, 1);
  // From edge 2 (the hint of the first call) it gives up at once, with the margin 0.5; a hint
  // past the hull's last position starts at its last edge (y = -1, distance 1).
  calls = 0;
  first_edge = 2;
  EXPECT_DOUBLE_EQ(star_hull_margin_until(pts, 5, p, below, first_edge), 0.5);
  EXPECT_EQ(calls, 1);
  calls = 0;
  first_edge = 5;
  EXPECT_DOUBLE_EQ(star_hull_margin_until(pts, 5, p, below, first_edge), 1.0);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(first_edge, 3);
}

TEST(Polygon, AdvanceAmountStopsAtTheReducedPolygon) {
  const ConvexPolygon sq = hull({{0, 0}, {2, 0}, {2, 2}, {0, 2}});
  EXPECT_DOUBLE_EQ(advance_amount(sq, {1, 1}, {1, 0}, 0.25), 0.75);
  const double s = std::sqrt(0.5);
  EXPECT_NEAR(advance_amount(sq, {1, 1}, {s, s}, 0.25), 0.75 / s, 1e-12);
  EXPECT_DOUBLE_EQ(advance_amount(sq, {0.1, 1}, {1, 0}, 0.25), 0.0);  // already outside
}

TEST(Polygon, InwardOffsetKeepsTheMarginOnEveryEdge) {
  const ConvexPolygon sq = hull({{0, 0}, {2, 0}, {2, 2}, {0, 2}});
  const ConvexPolygon in = inward_offset(sq, 0.5);
  ASSERT_EQ(in.size(), 4);
  EXPECT_NEAR(polygon_area(in), 1.0, 1e-12);
  EXPECT_NEAR(in[0].x(), 0.5, 1e-12);
  EXPECT_NEAR(in[0].y(), 0.5, 1e-12);
  // Triangle 3-4-5 offset by 0.5: similar triangle scaled by (r - d) / r = 0.5 about the incentre.
  const ConvexPolygon t = inward_offset(hull({{0, 0}, {4, 0}, {0, 3}}), 0.5);
  ASSERT_EQ(t.size(), 3);
  EXPECT_NEAR(polygon_area(t), 6.0 * 0.25, 1e-12);
  EXPECT_TRUE(inward_offset(sq, 1.5).empty());
}

TEST(Sector, ContainsRespectsRadiiAndBearings) {
  const AnnularSector s(Vec2(0, 0), 0.0, 0.2, 0.86, M_PI / 4);
  EXPECT_TRUE(s.contains({0.5, 0}));
  EXPECT_FALSE(s.contains({0.1, 0}));
  EXPECT_FALSE(s.contains({0.9, 0}));
  EXPECT_FALSE(s.contains({0.5, 0.6}));  // bearing 50 degrees
  EXPECT_TRUE(s.contains({0.5, 0.5}));   // on the bounding ray
}

TEST(Sector, ExitDistanceHitsTheFirstBoundary) {
  const AnnularSector s(Vec2(0, 0), 0.0, 0.2, 0.86, M_PI / 4);
  EXPECT_NEAR(s.exit_distance({0.5, 0}, {-1, 0}), 0.3, 1e-12);   // inner circle
  EXPECT_NEAR(s.exit_distance({0.5, 0}, {1, 0}), 0.36, 1e-12);   // outer circle
  EXPECT_NEAR(s.exit_distance({0.5, 0}, {0, 1}), 0.5, 1e-12);    // upper ray y = x
  EXPECT_NEAR(s.exit_distance({0.5, 0}, {0, -1}), 0.5, 1e-12);   // lower ray y = -x
  EXPECT_DOUBLE_EQ(s.exit_distance({0.1, 0}, {1, 0}), 0.0);      // outside
  const auto [mn, mx] = s.bounds();
  EXPECT_NEAR(mn.x(), 0.2 * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(mx.x(), 0.86, 1e-12);
  EXPECT_NEAR(mx.y(), 0.86 * std::sqrt(0.5), 1e-12);
}
