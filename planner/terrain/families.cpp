#include "terrain/families.h"

#include "core/random.h"
#include "robot/robot.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace hexplan {

namespace {

using namespace family_ranges;

// Rounded to 1 mm (lengths) or 0.01 degree (angles): the description then states exactly the
// value the map was built with.
double mm(double v) { return std::round(v * 1000) / 1000; }
double centideg(double v) { return std::round(v * 100) / 100; }

std::string fmt(const char* format, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c, d);
  return buf;
}

// FNV-1a of the family name: mixed into the seed so that two families drawn from one seed
// do not draw the same values (both first draw a spacing from a similar range).
std::uint64_t name_hash(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

// The paper's field (docs/model.md §3), named after the family and the seed.
MapSpec field(const std::string& family, std::uint64_t seed) {
  MapSpec m;
  m.name = "family-" + family + "-seed" + std::to_string(seed);
  m.bounds = Bounds{};  // x in [-2, 10.5], y in [-2.5, 2.5]
  m.start = Vec2::Zero();
  m.start_yaw = 0;
  m.goal = Vec2(8, 0);
  return m;
}

void check_size(const MapSpec& m) {
  double grid = 0;
  for (const Shape& s : m.regions) {
    const auto [mn, mx] = s.bounds();
    grid += ((mx.x() - mn.x()) / m.resolution + 1) * ((mx.y() - mn.y()) / m.resolution + 1);
  }
  if (static_cast<double>(m.points.size()) + grid + kLegs > static_cast<double>(kMaxMapPoints))
    throw std::logic_error("terrain family map " + m.name + " exceeds kMaxMapPoints");  // the ranges forbid it
}

Shape rect(const Vec2& lo, const Vec2& hi) {
  Shape s;
  s.kind = Shape::Kind::Rect;
  s.min = lo;
  s.max = hi;
  return s;
}

// flat: the full grid over the field at a drawn resolution (a region, not listed points):
// the planner's easiest ground at densities from about 70 to 1,100 footholds per m².
FamilyMap flat(std::uint64_t seed, Rng& rng) {
  FamilyMap f{field("flat", seed), {}};
  const double r = mm(rng.uniform(kFlatResolution[0], kFlatResolution[1]));
  f.map.resolution = r;
  f.map.regions.push_back(rect(Vec2(f.map.bounds.xmin, f.map.bounds.ymin), Vec2(f.map.bounds.xmax, f.map.bounds.ymax)));
  f.draw.spacing = r;
  f.map.description = "Terrain family flat, seed " + std::to_string(seed) + ": every point of a " +
                      fmt("%.3f", r) + " m grid over the field (resolution drawn from [0.03, 0.12] m).";
  return f;
}

// jittered: the grid nodes i*s, j*s of the field, each moved by an offset uniform in
// [-s/3, s/3) in x and in y independently; nodes moved out of the field are dropped. Regular
// density, irregular places: no foothold sits where the nominal gait wants it.
FamilyMap jittered(std::uint64_t seed, Rng& rng) {
  FamilyMap f{field("jittered", seed), {}};
  const Bounds& b = f.map.bounds;
  const double s = mm(rng.uniform(kJitteredSpacing[0], kJitteredSpacing[1]));
  const double j = s / 3;
  const long i0 = std::lround(std::ceil(b.xmin / s - 1e-9)), i1 = std::lround(std::floor(b.xmax / s + 1e-9));
  const long j0 = std::lround(std::ceil(b.ymin / s - 1e-9)), j1 = std::lround(std::floor(b.ymax / s + 1e-9));
  for (long i = i0; i <= i1; ++i)
    for (long k = j0; k <= j1; ++k) {
      const double dx = rng.uniform(-j, j), dy = rng.uniform(-j, j);  // both drawn for every node
      const Vec2 p(static_cast<double>(i) * s + dx, static_cast<double>(k) * s + dy);
      if (b.contains(p)) f.map.points.push_back(p);
    }
  f.draw.spacing = s;
  f.draw.jitter = j;
  f.map.description = "Terrain family jittered, seed " + std::to_string(seed) + ": a " + fmt("%.3f", s) +
                      " m grid (spacing drawn from [0.04, 0.12] m), each point moved by up to " + fmt("%.4f", j) +
                      " m (a third of the spacing) in x and y independently; " + std::to_string(f.map.points.size()) +
                      " points.";
  return f;
}

// A lattice o + R(angle) (u, v) over the field, (u, v) running over `cell` (its lattice
// coordinates); the points inside the field are kept. `cell(i, k)` gives (u, v) of node (i, k).
template <class Cell>
void lattice(MapSpec& m, const Vec2& o, double angle_rad, double du, double dv, Cell&& cell) {
  const Bounds& b = m.bounds;
  const Vec2 e1(std::cos(angle_rad), std::sin(angle_rad)), e2(-std::sin(angle_rad), std::cos(angle_rad));
  // The field's corners in lattice coordinates bound the nodes to visit.
  const double inf = std::numeric_limits<double>::infinity();
  double umin = inf, umax = -inf, vmin = inf, vmax = -inf;
  for (const Vec2& c : {Vec2(b.xmin, b.ymin), Vec2(b.xmax, b.ymin), Vec2(b.xmin, b.ymax), Vec2(b.xmax, b.ymax)}) {
    const Vec2 q = c - o;
    umin = std::min(umin, q.dot(e1));
    umax = std::max(umax, q.dot(e1));
    vmin = std::min(vmin, q.dot(e2));
    vmax = std::max(vmax, q.dot(e2));
  }
  const long i0 = std::lround(std::floor(umin / du)) - 1, i1 = std::lround(std::ceil(umax / du)) + 1;
  const long k0 = std::lround(std::floor(vmin / dv)) - 1, k1 = std::lround(std::ceil(vmax / dv)) + 1;
  for (long k = k0; k <= k1; ++k)
    for (long i = i0; i <= i1; ++i) {
      const Vec2 uv = cell(i, k);
      const Vec2 p = o + uv.x() * e1 + uv.y() * e2;
      if (b.contains(p)) m.points.push_back(p);
    }
}

// rotated: a square lattice of spacing s turned by an angle in [0, 90) deg about a random
// origin: rows of footholds that run across the motion direction at every angle.
FamilyMap rotated(std::uint64_t seed, Rng& rng) {
  FamilyMap f{field("rotated", seed), {}};
  const double s = mm(rng.uniform(kRotatedSpacing[0], kRotatedSpacing[1]));
  const double angle = centideg(rng.uniform(0, 90));
  const double ox = mm(rng.uniform(0, s)), oy = mm(rng.uniform(0, s));
  lattice(f.map, Vec2(ox, oy), angle * M_PI / 180, s, s,
          [&](long i, long k) { return Vec2(static_cast<double>(i) * s, static_cast<double>(k) * s); });
  f.draw.spacing = s;
  f.draw.angle_deg = angle;
  f.draw.offset = Vec2(ox, oy);
  f.map.description = "Terrain family rotated, seed " + std::to_string(seed) + ": a square lattice of spacing " +
                      fmt("%.3f m (drawn from [0.04, 0.12] m) turned by %.2f deg (from [0, 90)) about the origin (%.3f, %.3f) m; ",
                          s, angle, ox, oy) +
                      std::to_string(f.map.points.size()) + " points.";
  return f;
}

// hexagonal: a triangular lattice (each point's six nearest neighbours at distance a; rows
// a*sqrt(3)/2 apart, alternate rows shifted by a/2), turned by an angle in [0, 60) deg (its
// symmetry) about a random origin: the densest even spread of footholds.
FamilyMap hexagonal(std::uint64_t seed, Rng& rng) {
  FamilyMap f{field("hexagonal", seed), {}};
  const double a = mm(rng.uniform(kHexagonalSpacing[0], kHexagonalSpacing[1]));
  const double angle = centideg(rng.uniform(0, 60));
  const double ox = mm(rng.uniform(0, a)), oy = mm(rng.uniform(0, a));
  const double row = a * std::sqrt(3.0) / 2;
  lattice(f.map, Vec2(ox, oy), angle * M_PI / 180, a, row, [&](long i, long k) {
    const double shift = (k & 1) ? a / 2 : 0.0;  // (k & 1 is 1 for odd k, negative ones too)
    return Vec2(static_cast<double>(i) * a + shift, static_cast<double>(k) * row);
  });
  f.draw.spacing = a;
  f.draw.angle_deg = angle;
  f.draw.offset = Vec2(ox, oy);
  f.map.description = "Terrain family hexagonal, seed " + std::to_string(seed) + ": a triangular lattice of spacing " +
                      fmt("%.3f m (drawn from [0.05, 0.12] m; rows %.4f m apart) turned by %.2f deg (from [0, 60)) ", a, row, angle) +
                      fmt("about the origin (%.3f, %.3f) m; ", ox, oy) + std::to_string(f.map.points.size()) + " points.";
  return f;
}

// dense-random: the paper's random field (§IV-A) at 3 to 17 times its densities.
FamilyMap dense_random(std::uint64_t seed, Rng& rng) {
  FamilyMap f{field("dense-random", seed), {}};
  const Bounds& b = f.map.bounds;
  const int n = kDenseRandomCount[0] + static_cast<int>(rng.below(static_cast<std::uint32_t>(kDenseRandomCount[1] - kDenseRandomCount[0] + 1)));
  f.map.points = random_field_points(b, n, rng);
  f.draw.count = n;
  f.map.description = "Terrain family dense-random, seed " + std::to_string(seed) + ": " + std::to_string(n) +
                      " footholds uniform at random over the field (count drawn from [1000, 5000]).";
  return f;
}

// stepping-stones: rectangular stones with grid footholds (0.05 m), laid in columns across
// the field: each column's width and the gap after it are drawn, and within each column the
// stones' lengths and the gaps between them (so the rows of neighbouring columns do not line
// up: a jittered grid). Sides in [0.25, 0.8] m, gaps in [0.05, 0.3] m. Why the gaps are
// traversable: an x-interval of 0.35 m inside the field holds >= 0.05 m of some column
// (gaps <= 0.3 m), and within that column a y-interval of 0.35 m holds >= 0.05 m of a stone;
// a closed interval of 0.05 m holds a grid coordinate, so every axis-aligned 0.35 m square in
// the field holds a foothold. A workspace sector (radius 0.2-0.86 m, +-45 deg) holds a disc
// of radius 0.33 m (centre 0.53 m from its apex on its axis: 0.53 - 0.2 = 0.86 - 0.53 = 0.33,
// 0.53 sin 45 deg = 0.375), hence every 0.467 m square turned any way: every foot's workspace
// inside the field holds a foothold. The start: a 0.3 m stone under each nominal start foot.
FamilyMap stepping_stones(std::uint64_t seed, Rng& rng) {
  FamilyMap f{field("stepping-stones", seed), {}};
  const Bounds& b = f.map.bounds;
  f.map.resolution = kStoneResolution;
  // The first column and each column's first stone start up to one stone before the field's
  // edge (a random phase); stones are clipped to the field.
  double x = mm(b.xmin - rng.uniform(0, kStoneSide[1]));
  int columns = 0;
  while (x < b.xmax) {
    const double w = mm(rng.uniform(kStoneSide[0], kStoneSide[1]));
    const double gap = mm(rng.uniform(kStoneGap[0], kStoneGap[1]));
    double y = mm(b.ymin - rng.uniform(0, kStoneSide[1]));
    while (y < b.ymax) {
      const double h = mm(rng.uniform(kStoneSide[0], kStoneSide[1]));
      const double ygap = mm(rng.uniform(kStoneGap[0], kStoneGap[1]));
      const Vec2 lo(std::max(x, b.xmin), std::max(y, b.ymin));
      const Vec2 hi(std::min(mm(x + w), b.xmax), std::min(mm(y + h), b.ymax));
      if (lo.x() < hi.x() && lo.y() < hi.y()) f.map.regions.push_back(rect(lo, hi));
      y = mm(y + h + ygap);
    }
    x = mm(x + w + gap);
    ++columns;
  }
  const int stones = static_cast<int>(f.map.regions.size());
  for (const Vec2& p : family_start_pad()) {
    const Vec2 half = Vec2::Constant(kStartStoneSide / 2);
    f.map.regions.push_back(rect(p - half, p + half));
  }
  f.draw.spacing = kStoneResolution;
  f.draw.count = stones;
  f.map.description = "Terrain family stepping-stones, seed " + std::to_string(seed) + ": " + std::to_string(stones) +
                      " rectangular stones in " + std::to_string(columns) +
                      " columns (sides drawn from [0.25, 0.8] m, gaps from [0.05, 0.3] m, footholds on a 0.05 m grid)"
                      " and a 0.3 m stone under each nominal start foot.";
  return f;
}

// rubble: a grid (resolution in [0.05, 0.1] m) with circular holes of radius 0.1-0.7 m,
// drawn until the next would take their summed area past a drawn share (5-20%) of the field,
// each hole at least 0.3 m from every nominal start foothold. Why it is a family of its own:
// on every other family each foot's workspace holds footholds, so a fault leg is only ever a
// broken one; a hole of radius > 0.61 m (the sector's circumradius: the circle on the chord
// between its outer corners, 2 * 0.86 sin 45 deg = 1.216 m, holds the rest of it) or a cluster
// of smaller ones can swallow a whole workspace, so the leg over it becomes an environmental
// fault leg (docs/model.md §4), and with a broken leg that makes the pairs of §7.4 that cannot
// walk, at random places: the failure of the `hole` map, which a sweep must tell apart from
// the planner's own.
FamilyMap rubble(std::uint64_t seed, Rng& rng) {
  FamilyMap f{field("rubble", seed), {}};
  const Bounds& b = f.map.bounds;
  const double r = mm(rng.uniform(kRubbleResolution[0], kRubbleResolution[1]));
  const double coverage = std::round(rng.uniform(kRubbleCoverage[0], kRubbleCoverage[1]) * 1000) / 1000;
  const double budget = coverage * (b.xmax - b.xmin) * (b.ymax - b.ymin);  // m²
  f.map.resolution = r;
  f.map.regions.push_back(rect(Vec2(b.xmin, b.ymin), Vec2(b.xmax, b.ymax)));
  const std::vector<Vec2> pad = family_start_pad();
  double area = 0;
  for (int attempt = 0; attempt < 100000; ++attempt) {  // (a hole is rejected only near the pad)
    const double radius = mm(rng.uniform(kRubbleRadius[0], kRubbleRadius[1]));
    const Vec2 c(mm(rng.uniform(b.xmin, b.xmax)), mm(rng.uniform(b.ymin, b.ymax)));
    bool near_pad = false;
    for (const Vec2& p : pad) near_pad = near_pad || (p - c).norm() < radius + kRubblePadClearance;
    if (near_pad) continue;
    const double a = M_PI * radius * radius;
    if (area + a > budget) break;
    Shape h;
    h.kind = Shape::Kind::Circle;
    h.center = c;
    h.radius = radius;
    f.map.holes.push_back(h);
    area += a;
  }
  f.draw.spacing = r;
  f.draw.count = static_cast<int>(f.map.holes.size());
  f.draw.coverage = coverage;
  f.map.description = "Terrain family rubble, seed " + std::to_string(seed) + ": a " + fmt("%.3f", r) +
                      " m grid (resolution drawn from [0.05, 0.1] m) with " + std::to_string(f.map.holes.size()) +
                      " circular holes of radius 0.1-0.7 m, " +
                      fmt("%.2f m² in all (at most %.1f%% of the field, drawn from [5, 20]%%), ", area, 100 * coverage) +
                      "none within 0.3 m of a nominal start foothold.";
  return f;
}

struct Family {
  const char* name;
  const char* summary;
  FamilyMap (*make)(std::uint64_t seed, Rng& rng);
};

const Family kFamilies[] = {
    {"flat", "a full grid, resolution from [0.03, 0.12] m", flat},
    {"jittered", "a grid of spacing s from [0.04, 0.12] m, each point moved by up to s/3 in x and y", jittered},
    {"rotated", "a square lattice, spacing from [0.04, 0.12] m, turned by [0, 90) deg, random origin", rotated},
    {"hexagonal", "a triangular lattice, spacing from [0.05, 0.12] m, turned by [0, 60) deg, random origin", hexagonal},
    {"dense-random", "1,000 to 5,000 footholds uniform at random", dense_random},
    {"stepping-stones", "rectangular stones, sides [0.25, 0.8] m, gaps [0.05, 0.3] m, 0.05 m grid on each", stepping_stones},
    {"rubble", "a grid of [0.05, 0.1] m with circular holes of radius 0.1-0.7 m over 5-20% of the field", rubble},
};

std::string known_list() {
  std::string s;
  for (const Family& f : kFamilies) s += (s.empty() ? "" : ", ") + std::string(f.name);
  return s;
}

}  // namespace

std::vector<std::string> family_names() {
  std::vector<std::string> out;
  for (const Family& f : kFamilies) out.emplace_back(f.name);
  return out;
}

std::string family_summary(const std::string& family) {
  for (const Family& f : kFamilies)
    if (family == f.name) return f.summary;
  return "";
}

std::vector<Vec2> family_start_pad() {
  const Robot robot{RobotGeometry{}};  // the paper's Elspider
  std::vector<Vec2> pad;
  for (int leg = 0; leg < kLegs; ++leg) pad.push_back(robot.nominal_foothold(leg, Vec2::Zero(), 0.0));
  return pad;
}

FamilyMap generate_family(const std::string& family, std::uint64_t seed) {
  for (const Family& f : kFamilies) {
    if (family != f.name) continue;
    Rng rng(seed ^ name_hash(family));  // the map's one generator
    FamilyMap out = f.make(seed, rng);
    out.draw.family = family;
    out.draw.seed = seed;
    check_size(out.map);
    return out;
  }
  throw std::invalid_argument("unknown terrain family \"" + family + "\" (known: " + known_list() + ")");
}

}  // namespace hexplan
