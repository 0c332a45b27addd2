// The terrain's region and hole tests (issue 13, item 4): resolved row by row of the grid,
// they give exactly the footholds of the point-by-point definition (every grid point
// tested against every shape), boundaries included, and a map too complex to resolve in
// about a second is refused naming the limit.
#include "core/random.h"
#include "terrain/terrain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <set>
#include <vector>

using namespace hexplan;

namespace {

// The definition, point by point (what Terrain did before its row scan): explicit points,
// then for each region the grid points in it (closed) and in no hole (open), columns outer,
// then the start pad; coincident points kept once.
std::vector<Vec2> reference_footholds(MapSpec m, const std::vector<Vec2>& pad) {
  // Coincident points are kept once: the same point quantised to 1e-7 m.
  std::vector<Vec2> out;
  std::set<std::pair<std::int64_t, std::int64_t>> seen;
  const auto add = [&](const Vec2& p) {
    const auto qx = static_cast<std::int64_t>(std::llround(p.x() * 1e7));
    const auto qy = static_cast<std::int64_t>(std::llround(p.y() * 1e7));
    if (seen.insert({qx, qy}).second) out.push_back(p);
  };
  for (const Vec2& p : m.points) add(p);
  const double res = m.resolution;
  for (const Shape& region : m.regions) {
    const auto [mn, mx] = region.bounds();
    const long i0 = std::lround(std::ceil(mn.x() / res - 1e-9)), i1 = std::lround(std::floor(mx.x() / res + 1e-9));
    const long j0 = std::lround(std::ceil(mn.y() / res - 1e-9)), j1 = std::lround(std::floor(mx.y() / res + 1e-9));
    for (long i = i0; i <= i1; ++i)
      for (long j = j0; j <= j1; ++j) {
        const Vec2 p(static_cast<double>(i) * res, static_cast<double>(j) * res);
        if (!region.contains(p, true)) continue;
        bool in_hole = false;
        for (const Shape& hole : m.holes) in_hole = in_hole || hole.contains(p, false);
        if (!in_hole) add(p);
      }
  }
  for (const Vec2& p : pad) add(p);
  return out;
}

Shape rect(double x0, double y0, double x1, double y1) {
  Shape s;
  s.min = Vec2(x0, y0);
  s.max = Vec2(x1, y1);
  return s;
}

Shape polygon(std::vector<Vec2> v) {
  Shape s;
  s.kind = Shape::Kind::Polygon;
  s.vertices = std::move(v);
  return s;
}

// The outline of [x0, x1] x [y0, y1] with `per_side` vertices on each side.
Shape square_polygon(double x0, double y0, double x1, double y1, int per_side) {
  std::vector<Vec2> v;
  for (int k = 0; k < per_side; ++k) v.emplace_back(x0 + (x1 - x0) * k / per_side, y0);
  for (int k = 0; k < per_side; ++k) v.emplace_back(x1, y0 + (y1 - y0) * k / per_side);
  for (int k = 0; k < per_side; ++k) v.emplace_back(x1 - (x1 - x0) * k / per_side, y1);
  for (int k = 0; k < per_side; ++k) v.emplace_back(x0, y1 - (y1 - y0) * k / per_side);
  return polygon(std::move(v));
}

// A random polygon: a star around c (self-intersections allowed: even-odd decides), some
// vertices snapped to grid points so that edges run along and through grid lines.
Shape random_polygon(Rng& rng, const Vec2& c, double radius, int n, double res) {
  std::vector<Vec2> v;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * (k + rng.uniform(0, 0.9)) / n;
    const double r = radius * rng.uniform(0.2, 1.0);
    Vec2 p = c + r * Vec2(std::cos(a), std::sin(a));
    if (rng.uniform(0, 1) < 0.4) p = Vec2(std::round(p.x() / res) * res, std::round(p.y() / res) * res);
    v.push_back(p);
  }
  return polygon(std::move(v));
}

}  // namespace

TEST(TerrainRows, RandomRegionsAndHolesGiveExactlyThePointByPointFootholds) {
  Rng rng(20261215);
  for (int trial = 0; trial < 60; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    MapSpec m;
    m.resolution = trial % 3 == 0 ? 0.1 : (trial % 3 == 1 ? 0.05 : 0.25);
    const double res = m.resolution;
    for (int k = 0; k < 1 + trial % 3; ++k) {
      const Vec2 c(rng.uniform(-3, 3), rng.uniform(-2, 2));
      if (k % 2 == 0) m.regions.push_back(random_polygon(rng, c, rng.uniform(1, 3), 3 + static_cast<int>(rng.uniform(0, 40)), res));
      else m.regions.push_back(rect(c.x() - 1, c.y() - 1, c.x() + 1.5, c.y() + 0.5));
    }
    for (int k = 0; k < trial % 7; ++k) {
      const Vec2 c(rng.uniform(-3, 3), rng.uniform(-2, 2));
      switch (k % 3) {
        case 0: m.holes.push_back(random_polygon(rng, c, rng.uniform(0.3, 1.5), 3 + static_cast<int>(rng.uniform(0, 60)), res)); break;
        case 1: {  // a rect with its sides on grid lines (boundary points stay)
          const double x0 = std::round(c.x() / res) * res, y0 = std::round(c.y() / res) * res;
          m.holes.push_back(rect(x0, y0, x0 + 4 * res, y0 + 3 * res));
          break;
        }
        default: {
          Shape s;
          s.kind = Shape::Kind::Circle;
          s.center = Vec2(std::round(c.x() / res) * res, std::round(c.y() / res) * res);
          s.radius = 3 * res;  // grid points exactly on the circle stay
          m.holes.push_back(s);
        }
      }
    }
    // A hole along grid lines, as a polygon: its boundary points (on the grid) stay.
    if (trial % 4 == 0) m.holes.push_back(square_polygon(0, 0, 10 * res, 6 * res, 5));
    m.points = {Vec2(0, 0), Vec2(0.123, 0.456)};
    const std::vector<Vec2> pad = {Vec2(0.5, 0.5), Vec2(-9, -9)};
    const Terrain t(m, pad);
    const std::vector<Vec2> expected = reference_footholds(m, pad);
    if (t.size() != expected.size()) {
      std::set<std::pair<double, double>> a, b;
      for (const Vec2& p : t.footholds()) a.insert({p.x(), p.y()});
      for (const Vec2& p : expected) b.insert({p.x(), p.y()});
      for (const auto& p : b)
        if (!a.count(p)) ADD_FAILURE() << "missing " << p.first << " " << p.second;
      for (const auto& p : a)
        if (!b.count(p)) ADD_FAILURE() << "extra " << p.first << " " << p.second;
    }
    ASSERT_EQ(t.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) ASSERT_EQ(t.footholds()[i], expected[i]) << "foothold " << i;
  }
}

// The probe's case, scaled to a test: 170 holes of 1,000 vertices each (squares, 250 per
// side). Point by point that is 18,711 grid points x 170,000 edges; by rows each hole
// costs its few rows. The count follows from the geometry: the region [0, 170] x [0, 1]
// at 0.1 m has 1701 x 11 grid points; each open hole (k + 0.25, k + 0.75) x (0.25, 0.75)
// holds x in {k+0.3 .. k+0.7} x y in {0.3 .. 0.7}: 5 x 5 points.
TEST(TerrainRows, ManyHolesOfAThousandVerticesResolveThroughTheRows) {
  MapSpec m;
  m.resolution = 0.1;
  m.regions.push_back(rect(0, 0, 170, 1));
  for (int k = 0; k < 170; ++k) m.holes.push_back(square_polygon(k + 0.25, 0.25, k + 0.75, 0.75, 250));
  const Terrain t(m, {});
  EXPECT_EQ(t.size(), 1701u * 11u - 170u * 25u);
  EXPECT_EQ(t.find(Vec2(0.5, 0.5), 1e-6), kNoFoothold);
  EXPECT_NE(t.find(Vec2(0.2, 0.5), 1e-6), kNoFoothold);
}

// Past kMaxTerrainWork the map is refused before any work, naming the limit: here 1000
// holes of 1,000 vertices each spanning a region of 2000 x 100 grid points (at least
// 1000 x (100 rows x 1000 edges) = 1e8 shape tests).
TEST(TerrainRows, AMapPastTheComplexityLimitIsRefusedNamingIt) {
  MapSpec m;
  m.resolution = 0.1;
  m.regions.push_back(rect(0, 0, 199.9, 9.9));
  for (int k = 0; k < 1000; ++k) m.holes.push_back(square_polygon(0.05, 0.05, 199.85, 9.85, 250));
  try {
    const Terrain t(m, {});
    ADD_FAILURE() << "a map past the limit was resolved";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("50000000 shape tests"), std::string::npos) << what;
  }
}

// Terrain::for_each_in (the foothold search's query: no buffer, no sort, whole grid cells
// outside the sector skipped) visits exactly the footholds of the definition: every point
// of the map for which AnnularSector::contains holds, each once. Sectors of every size and
// heading, among them ones whose arcs and rays pass exactly through grid points (apex on
// the grid, radii and ray directions at grid multiples), where the tolerance decides.
namespace {
// The terrain of the query tests: a grid over [-2, 2]^2 and 300 points drawn from rng in
// [-2.5, 2.5]^2. The 0.05 m grid holds up to 25 points to a 0.25 m cell of the index, fewer
// than its cell tests need (Terrain::kCellTestsFrom = 32), so every point is tested; the
// 0.02 m grid holds 144 to 169, so whole cells are skipped or taken.
MapSpec query_map(Rng& rng, double resolution) {
  MapSpec m;
  m.resolution = resolution;
  m.regions.push_back(rect(-2, -2, 2, 2));
  for (int k = 0; k < 300; ++k) m.points.push_back(Vec2(rng.uniform(-2.5, 2.5), rng.uniform(-2.5, 2.5)));
  return m;
}
}  // namespace

TEST(TerrainQuery, ForEachInVisitsExactlyThePointsTheSectorContains) {
  for (const double resolution : {0.05, 0.02}) {
    Rng rng(20261216);
    const Terrain t(query_map(rng, resolution), {});
    int visited_total = 0;
    for (int trial = 0; trial < 400; ++trial) {
      SCOPED_TRACE("resolution " + std::to_string(resolution) + ", trial " + std::to_string(trial));
      const bool on_grid = trial % 2 == 0;
      const Vec2 apex = on_grid ? Vec2(std::round(rng.uniform(-2, 2) / 0.05) * 0.05, std::round(rng.uniform(-2, 2) / 0.05) * 0.05)
                                : Vec2(rng.uniform(-2.2, 2.2), rng.uniform(-2.2, 2.2));
      const double heading = on_grid ? (trial % 8) * M_PI / 4 : rng.uniform(-M_PI, M_PI);
      const double r_min = trial % 3 == 0 ? 0.0 : (on_grid ? 0.05 * (1 + trial % 5) : rng.uniform(0, 0.5));
      const double r_max = on_grid ? r_min + 0.05 * (2 + trial % 17) : r_min + rng.uniform(0.05, 1.5);
      const double half = on_grid ? M_PI / 4 * (1 + trial % 2) : rng.uniform(0.05, M_PI / 2);
      const AnnularSector sector(apex, heading, r_min, r_max, half);
      std::set<FootholdId> expected;
      for (std::size_t id = 0; id < t.size(); ++id)
        if (sector.contains(t.footholds()[id])) expected.insert(static_cast<FootholdId>(id));
      std::multiset<FootholdId> seen;
      t.for_each_in(sector, [&](FootholdId id, const Vec2& p) {
        EXPECT_EQ(p, t.foothold(id));
        seen.insert(id);
      });
      EXPECT_EQ(std::set<FootholdId>(seen.begin(), seen.end()), expected);
      EXPECT_EQ(seen.size(), expected.size());  // each once
      visited_total += static_cast<int>(seen.size());
    }
    EXPECT_GT(visited_total, 1000);  // the sectors do hold points (not a vacuous comparison)
  }
}

TEST(TerrainQuery, CollectInListsExactlyTheSectorsFootholdsInTheBox) {
  // collect_in(sector, lo, hi) is for_each_in with the box [lo, hi] as a filter: compared
  // with a scan of every point (contains() and the closed box), on the grid and off it,
  // with a box around part of the sector, an infinite one (the whole sector) and an empty
  // one (lo > hi: nothing).
  for (const double resolution : {0.05, 0.02}) {
    Rng rng(20261218);
    const Terrain t(query_map(rng, resolution), {});
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<Terrain::Hit> hits;
    int listed_total = 0, partial = 0;
    for (int trial = 0; trial < 300; ++trial) {
      SCOPED_TRACE("resolution " + std::to_string(resolution) + ", trial " + std::to_string(trial));
      const Vec2 apex(rng.uniform(-2.2, 2.2), rng.uniform(-2.2, 2.2));
      const AnnularSector sector(apex, rng.uniform(-M_PI, M_PI), rng.uniform(0, 0.4), rng.uniform(0.5, 1.2),
                                 rng.uniform(0.1, M_PI / 2));
      Vec2 lo(-inf, -inf), hi(inf, inf);
      if (trial % 3 == 1) {  // a box that cuts the sector
        lo = apex + Vec2(rng.uniform(-1, 0.5), rng.uniform(-1, 0.5));
        hi = lo + Vec2(rng.uniform(0.1, 1), rng.uniform(0.1, 1));
      } else if (trial % 3 == 2 && trial % 5 == 0) {  // empty
        lo = apex + Vec2(0.1, 0);
        hi = apex;
      }
      std::set<FootholdId> expected;
      for (std::size_t id = 0; id < t.size(); ++id) {
        const Vec2& p = t.footholds()[id];
        if (sector.contains(p) && p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y())
          expected.insert(static_cast<FootholdId>(id));
      }
      t.collect_in(sector, lo, hi, hits);
      std::multiset<FootholdId> seen;
      for (const Terrain::Hit& h : hits) {
        EXPECT_EQ(h.p, t.foothold(h.id));
        seen.insert(h.id);
      }
      EXPECT_EQ(std::set<FootholdId>(seen.begin(), seen.end()), expected);
      EXPECT_EQ(seen.size(), expected.size());  // each once
      listed_total += static_cast<int>(seen.size());
      partial += trial % 3 == 1 && !expected.empty();
    }
    EXPECT_GT(listed_total, 1000);  // the sectors do hold points (not a vacuous comparison)
    EXPECT_GT(partial, 30);         // and the cutting boxes keep some of them
  }
}

TEST(TerrainKey, DistinctPointsAreNeverMergedAndCoincidentOnesAre) {
  // The duplicate-point key is the quantised pair itself. The old key, one hash word
  // (qx * K ^ qy), merged (0.5, 0.5) with (-0.5, -0.5) and 344 of the footholds of `flat`.
  MapSpec m;
  m.points = {Vec2(0.5, 0.5), Vec2(-0.5, -0.5), Vec2(0.5, 0.5), Vec2(0.5 + 4e-8, 0.5)};  // the last two: the first again
  const Terrain t(m, {});
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.foothold(0), Vec2(0.5, 0.5));
  EXPECT_EQ(t.foothold(1), Vec2(-0.5, -0.5));

  // `flat`: a 0.1 m grid over [-2, 10.5] x [-2.5, 2.5], 126 columns x 51 rows = 6,426
  // points, plus the six nominal footholds of the start pad, none on the grid (their
  // coordinates are +-0.93531, +-0.54 and 0, +-1.08: 1.08 is no multiple of 0.1, nor is
  // 0.93531), so 6,432 footholds.
  MapSpec flat;
  flat.bounds = {-2, 10.5, -2.5, 2.5};
  flat.resolution = 0.1;
  Shape r;
  r.min = Vec2(-2, -2.5);
  r.max = Vec2(10.5, 2.5);
  flat.regions.push_back(r);
  std::vector<Vec2> pad;
  for (int i = 0; i < 6; ++i) {
    const double a = (30.0 + 60.0 * (i < 3 ? i : i - 6)) * M_PI / 180.0;  // L1 +30 ... L6 -30 deg
    pad.push_back(1.08 * Vec2(std::cos(a), std::sin(a)));
  }
  EXPECT_EQ(Terrain(flat, pad).size(), 126u * 51u + 6u);
}
