// Foothold choice (docs/model.md §6.3): the tie-break after the score, the top-k rule above
// 64 combinations, and land()'s pruning by an upper bound on SM, which claims to give exactly
// the result of scoring every combination. Expected values are derived in the comments or by
// a brute-force scorer written here from the spec (its own hull, its own enumeration).
#include "gait/transition.h"

#include <gtest/gtest.h>

#include "test_maps.h"

#include <algorithm>
#include <cmath>
#include <numeric>

using namespace hexplan;

namespace {

// Distance from the origin to the line through a and b.
double line_distance(const Vec2& a, const Vec2& b) {
  return std::abs(a.x() * b.y() - b.x() * a.y()) / (b - a).norm();
}

// --- Tie-break: equal score, then nearer the nominal foothold, then lower x, then lower y ---
//
// A tie in the foothold score needs bitwise-equal KM and SM, so the constructions below use
// exact symmetries of the floating-point formulas (sector.cpp's exit_distance):
// - a workspace of half-angle 90 deg: the sector is a half annulus whose bounding rays lie
//   on one line through the apex C_i; a foot moving parallel to that line's normal exits at
//   the line, so KM = the foot's distance from the line, whatever its position along it
//   (the inner circle does not bind when the foot is >= r_min = 0.2 m off the normal
//   through C_i, the outer circle is farther);
// - SM bound by an edge of two support feet far from the swing leg, so every candidate
//   leaves the same SM;
// - one swing leg, so mean KM = its KM and score = 0.7 KM + 0.3 SM ties exactly.
// Each map is built twice, its points in opposite orders: the winner may not depend on the
// container order (§6.3: "never container order").

struct TieCase {
  Robot robot;
  MapSpec map;
  std::vector<Vec2> support_feet;  // by leg; the swing leg's entry unused
  int swing;
};

// The state of the case: body at the origin, the support feet on their points, the swing
// leg up; land() with the support state "all but swing" and l = 0, best `count` first.
std::vector<Vec2> landings(const TieCase& c, const std::vector<Vec2>& candidates, bool reversed, int count) {
  MapSpec m = c.map;
  std::vector<Vec2> pts = candidates;
  for (int i = 0; i < kLegs; ++i)
    if (i != c.swing) pts.push_back(c.support_feet[i]);
  if (reversed) std::reverse(pts.begin(), pts.end());
  m.points = pts;
  std::vector<Vec2> pad = c.support_feet;
  pad[c.swing] = c.support_feet[(c.swing + 3) % kLegs];  // the same point: kept once
  const Terrain terrain(m, pad);
  const TransitionModel model(c.robot, terrain, Params{}, 0);
  HexState x;
  x.body = Vec2::Zero();
  for (int i = 0; i < kLegs; ++i) x.foot[i] = i == c.swing ? kNoFoothold : terrain.find(c.support_feet[i], 1e-9);
  for (int i = 0; i < kLegs; ++i) EXPECT_TRUE(i == c.swing || x.foot[i] != kNoFoothold);
  const LegMask s = static_cast<LegMask>(kAllLegs & ~leg_bit(c.swing));
  std::vector<SupportOption> opts;
  model.feasible_supports(x, opts);
  const auto it = std::find_if(opts.begin(), opts.end(), [&](const SupportOption& o) { return o.support == s; });
  EXPECT_NE(it, opts.end()) << "support state without L" << c.swing + 1 << " not feasible";
  if (it == opts.end()) return {};
  std::vector<HexState> out;
  EXPECT_TRUE(model.land(x, *it, 0.0, count, out));
  std::vector<Vec2> feet;
  for (const HexState& y : out) {
    EXPECT_NE(y.foot[c.swing], kNoFoothold);
    if (y.foot[c.swing] != kNoFoothold) feet.push_back(terrain.foothold(y.foot[c.swing]));
  }
  return feet;
}

// Default Elspider bearings (L2 at 90 deg), half-angle 90; goal straight ahead along +y, so
// MD = (0, 1) exactly. L2's sector: apex C_2 = (~0, 0.58), bounding line y = 0.58; a foot
// (x, y) moving along -y (the body moves +y) exits at that line: KM = y - 0.58 for every x
// with |x| >= 0.2. Candidates on the row y = 1.13 (KM 0.55), x relative to L2's nominal
// foothold N = (n, 1.08) (n = 1.08 cos 90 deg ~ 6.6e-17):
//   A = N + (0.25, 0.05), B = N + (-0.25, 0.05), C = N + (-0.30, 0.05).
// Distances to N: A and B sqrt(0.25^2 + 0.05^2) = 0.2550 (bitwise equal: the x offsets are
// exact negatives, asserted below), C sqrt(0.30^2 + 0.05^2) = 0.3041.
// Support feet: L1 (0.935, 0.54), L3 (-0.935, 0.54) (their nominal footholds), L4
// (-0.935, -0.3), L5 (0, -0.6), L6 (0.935, -0.3). SM after landing: the edges L4-L5 and L5-L6
// at 0.561 / sqrt(0.935^2 + 0.3^2) = 0.571 m; L2's edges are farther (the nearest, L1-C, at
// 1.2186 / 1.3687 = 0.890 m); SM in the pentagon without L2 (edge L1-L3 at 0.54 m) >= BM_min,
// so "all but L2" is feasible.
// Expected order: B, A (equal KM and nominal distance: lower x first), then C (equal KM,
// farther from N, although its x is the lowest: the nominal distance comes before x).
TEST(FootholdTieBreak, EqualKmNearerTheNominalThenLowerX) {
  RobotGeometry g;
  g.workspace_half_angle_deg = 90;
  TieCase c{Robot(g), {}, {}, 1};
  c.map.goal = Vec2(0, 8);
  c.map.bounds = Bounds{-10, 10, -10, 10};
  const Robot& r = c.robot;
  c.support_feet = {r.nominal_foothold(0, Vec2::Zero(), 0), Vec2(0, -3), r.nominal_foothold(2, Vec2::Zero(), 0),
                    Vec2(-0.935, -0.3), Vec2(0, -0.6), Vec2(0.935, -0.3)};
  const Vec2 n = r.nominal_foothold(1, Vec2::Zero(), 0);
  const Vec2 a(n.x() + 0.25, 1.13), b(n.x() - 0.25, 1.13), cc(n.x() - 0.30, 1.13);
  // The construction's exact ties (preconditions, not the rule under test).
  ASSERT_EQ(a.x() - n.x(), -(b.x() - n.x()));
  const AnnularSector ws = r.workspace(1, Vec2::Zero(), 0);
  const Vec2 back(-0.0, -1.0);
  ASSERT_EQ(ws.exit_distance(a, back), ws.exit_distance(b, back));
  ASSERT_EQ(ws.exit_distance(a, back), ws.exit_distance(cc, back));
  EXPECT_NEAR(ws.exit_distance(a, back), 1.13 - 0.58, 1e-12);  // KM = y - 0.58
  const Vec2 l1 = c.support_feet[0], l3 = c.support_feet[2];
  ASSERT_GT(std::min({line_distance(l1, cc), line_distance(cc, l3), line_distance(l1, b), line_distance(a, l3)}),
            line_distance(c.support_feet[3], c.support_feet[4]));
  for (bool reversed : {false, true}) {
    const std::vector<Vec2> order = landings(c, {a, b, cc}, reversed, 8);
    ASSERT_EQ(order.size(), 3u) << "reversed " << reversed;
    EXPECT_EQ(order[0], b) << "reversed " << reversed;
    EXPECT_EQ(order[1], a) << "reversed " << reversed;
    EXPECT_EQ(order[2], cc) << "reversed " << reversed;
    // Only the pair that differs in the nominal distance: the nearer one, despite its x.
    const std::vector<Vec2> best = landings(c, {a, cc}, reversed, 1);
    ASSERT_EQ(best.size(), 1u);
    EXPECT_EQ(best[0], a) << "reversed " << reversed;
  }
}

// Bearings rotated by -30 deg (L1 at 0 deg, exactly on +x: cos 0 = 1, sin 0 = 0), half-angle
// 90; goal along +x, MD = (1, 0). L1's sector: apex C_1 = (0.58, 0), bounding line x = 0.58;
// a foot moving along -x exits there: KM = x - 0.58 = 0.5 for every foot on x = 1.08 with
// |y| >= 0.2. L1's nominal foothold N = (1.08, 0). Candidates D = (1.08, 0.25) and
// E = (1.08, -0.25): equal KM, equal distance 0.25 to N (mirror images), equal x: the lower
// y, E, wins. F = (1.08, -0.30): same KM, distance 0.30: after D although its y is lower.
// Support feet L2 (0.54, 0.935), L6 (0.54, -0.935) (nominal), L3 (-0.3, 0.6), L4 (-0.35, 0),
// L5 (-0.3, -0.6): SM after landing at the edges L3-L4, L4-L5: 0.21 / sqrt(0.05^2 + 0.6^2)
// = 0.349 m; L1's edges are farther (the nearer, L6-F, at ~0.88 m).
// Expected order: E, D, F.
TEST(FootholdTieBreak, EqualKmAndNominalDistanceAndXThenLowerY) {
  RobotGeometry g;
  g.hip_bearing_deg = {0, 60, 120, 180, -120, -60};
  g.workspace_half_angle_deg = 90;
  TieCase c{Robot(g), {}, {}, 0};
  c.map.bounds = Bounds{-10, 10, -10, 10};
  const Robot& r = c.robot;
  c.support_feet = {Vec2(-3, 0), r.nominal_foothold(1, Vec2::Zero(), 0), Vec2(-0.3, 0.6), Vec2(-0.35, 0),
                    Vec2(-0.3, -0.6), r.nominal_foothold(5, Vec2::Zero(), 0)};
  const Vec2 n = r.nominal_foothold(0, Vec2::Zero(), 0);
  ASSERT_EQ(n.y(), 0.0);
  const Vec2 d(n.x(), 0.25), e(n.x(), -0.25), f(n.x(), -0.30);
  const AnnularSector ws = r.workspace(0, Vec2::Zero(), 0);
  const Vec2 back(-1.0, -0.0);
  ASSERT_EQ(ws.exit_distance(d, back), ws.exit_distance(e, back));
  ASSERT_EQ(ws.exit_distance(d, back), ws.exit_distance(f, back));
  EXPECT_NEAR(ws.exit_distance(d, back), 0.5, 1e-12);
  ASSERT_GT(std::min({line_distance(c.support_feet[1], d), line_distance(c.support_feet[5], f)}),
            line_distance(c.support_feet[2], c.support_feet[3]));
  for (bool reversed : {false, true}) {
    const std::vector<Vec2> order = landings(c, {d, e, f}, reversed, 8);
    ASSERT_EQ(order.size(), 3u) << "reversed " << reversed;
    EXPECT_EQ(order[0], e) << "reversed " << reversed;
    EXPECT_EQ(order[1], d) << "reversed " << reversed;
    EXPECT_EQ(order[2], f) << "reversed " << reversed;
    const std::vector<Vec2> best = landings(c, {d, f}, reversed, 1);
    ASSERT_EQ(best.size(), 1u);
    EXPECT_EQ(best[0], d) << "reversed " << reversed;
  }
}

// --- Top-k above 64 combinations (§6.3), on a case where it changes the answer ----------
//
// The paper robot at its start stance, support "all but L2", l = 0, MD = +x. A foot of L2 at
// (a, b) from C_2 = (0, 0.58), b in [0.2, 0.608], |a| <= b, moves along -x until it meets the
// 135 deg ray at (-b, b): KM = a + b (rules_test derives it). SM after landing at P:
// min(1.08 cos 30, dist(L1, P), dist(P, L3)) with L1, L3 the nominal feet (the other
// hexagon edges stay at 1.08 cos 30 = 0.935).
// - four candidates T_k at (0.48..0.495, 1 - a): KM 1.00, but far right, so the edge P-L3
//   comes in: SM <= 0.846 (T at a = 0.48: 1.2877 / 1.5218);
// - one candidate W at (0.40, 0.59): KM 0.99, SM = dist(W, L3) = 1.310 / 1.476 = 0.8875;
//   score 0.7 * 0.99 + 0.3 * 0.8875 = 0.9593 against at most 0.7 + 0.3 * 0.846 = 0.9539:
//   W is the best combination of all;
// - L2's own pad point (0, 0.5): KM 0.5, and fillers at a in [-0.10, -0.01], b in
//   [0.30, 0.40]: KM <= 0.39, score <= 0.7 * 0.5 + 0.3 * 0.935 < 0.64.
// With 64 candidates in all the search is exhaustive: W. With 65 the leg keeps its 4 of
// largest KM, the T_k, and the best of them wins (the one of largest SM, computed below).
TEST(FootholdTopK, AboveSixtyFourCombinationsOnlyTheFourOfLargestKmCompete) {
  const Robot robot;
  std::vector<Vec2> pad;
  for (int i = 0; i < kLegs; ++i) pad.push_back(robot.nominal_foothold(i, Vec2::Zero(), 0));
  const Vec2 c2(0, 0.58);
  std::vector<Vec2> tops;
  for (double a : {0.48, 0.485, 0.49, 0.495}) tops.push_back(c2 + Vec2(a, 1.0 - a));
  const Vec2 w = c2 + Vec2(0.40, 0.59);
  auto sm_of = [&](const Vec2& p) { return std::min({1.08 * std::cos(M_PI / 6), line_distance(pad[0], p), line_distance(p, pad[2])}); };
  auto score_of = [&](const Vec2& p, double km) { return 0.7 * km + 0.3 * sm_of(p); };
  Vec2 best_top = tops[0];
  for (const Vec2& t : tops)
    if (score_of(t, 1.0) > score_of(best_top, 1.0)) best_top = t;
  ASSERT_GT(score_of(w, 0.99), score_of(best_top, 1.0) + 1e-3);
  ASSERT_NE(best_top, tops[3]);  // not simply the last one
  for (int fillers : {58, 59}) {  // 4 + W + pad + fillers = 64 or 65 candidates
    MapSpec m;
    for (const Vec2& t : tops) m.points.push_back(t);
    m.points.push_back(w);
    for (int k = 0; k < fillers; ++k) m.points.push_back(c2 + Vec2(-0.10 + 0.01 * (k % 10), 0.30 + 0.02 * (k / 10)));
    const Terrain terrain(m, pad);
    const TransitionModel model(robot, terrain, Params{}, 0);
    const HexState x = model.start_state();
    std::vector<SupportOption> opts;
    model.feasible_supports(x, opts);
    const auto it = std::find_if(opts.begin(), opts.end(), [](const SupportOption& o) { return o.support == (kAllLegs & ~leg_bit(1)); });
    ASSERT_NE(it, opts.end());
    std::vector<FootholdId> in_sector;
    terrain.query(robot.workspace(1, Vec2::Zero(), 0), in_sector);
    ASSERT_EQ(static_cast<int>(in_sector.size()), 4 + 1 + 1 + fillers);
    std::vector<HexState> out;
    ASSERT_TRUE(model.land(x, *it, 0.0, 1, out));
    ASSERT_EQ(out.size(), 1u);
    const Vec2 got = terrain.foothold(out[0].foot[1]);
    EXPECT_EQ(got, fillers == 58 ? w : best_top) << fillers + 6 << " candidates";
  }
}

// --- The pruning: land() against every combination scored from the spec ------------------

// SM of p in the convex hull of pts: Andrew's monotone chain, then the least signed
// distance to an edge (negative outside). Written apart from planner/geometry.
double brute_margin(std::vector<Vec2> pts, const Vec2& p) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) { return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y(); });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return -std::numeric_limits<double>::infinity();
  auto turn = [](const Vec2& o, const Vec2& a, const Vec2& b) { return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x(); };
  std::vector<Vec2> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && turn(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && turn(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);  // counter-clockwise, no repeated end
  if (hull.size() < 3) return -std::numeric_limits<double>::infinity();
  double sm = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec2 a = hull[i], e = hull[(i + 1) % hull.size()] - a;
    sm = std::min(sm, (e.x() * (p - a).y() - e.y() * (p - a).x()) / e.norm());
  }
  return sm;
}

struct Scored {
  double score, sm;
  std::array<FootholdId, kLegs> foot;
  bool keeps_next_lift = true;  // the extended rule below
};

// docs/model.md §6.3-§6.4 read literally: the candidates of each swing leg (free terrain
// points in its sector at the new pose, by a scan of every point), sorted by KM (desc),
// nominal distance, x, y; above 64 combinations the first foothold_top_k of each; every
// (with foothold_cell c > 0: the first foothold_top_k of the first of each cell of the c-grid); every
// combination of distinct points scored 0.7 mean KM + 0.3 SM over all feet on the ground;
// the best `count`, ties in enumeration order (the last swing leg fastest). A leg with no
// candidate is held up; a broken leg stays up. Empty: no combination.
// With `next_lift` (the extended model with body sway, §6.3) and four or five feet down
// after landing, the margin term is SM' in the polygon without R, the support leg of least
// KM at the new pose (a broken one first; lower number on ties), and every landing after
// which R can still be lifted (SM' >= BM_min) ranks before every one after which it cannot;
// the recorded margin stays SM over every foot.
std::vector<Scored> brute_land(const Robot& robot, const Terrain& terrain, const Params& params, const HexState& x,
                               const SupportOption& opt, double step, int count, bool* top_k = nullptr,
                               bool next_lift = false) {
  const Vec2 body = x.body + step * opt.dir;
  const Vec2 goal = terrain.spec().goal;
  const Vec2 md = (goal - body).norm() > 1e-12 ? Vec2((goal - body).normalized()) : Vec2(1, 0);
  const double yaw = terrain.spec().start_yaw;
  struct Cand {
    FootholdId id;
    double km, nominal;
  };
  std::vector<int> legs;
  std::vector<std::vector<Cand>> cand;
  for (int i = 0; i < kLegs; ++i) {
    if (has_leg(opt.support, i) || has_leg(x.broken, i)) continue;
    const AnnularSector ws = robot.workspace(i, body, yaw);
    const Vec2 nominal = robot.nominal_foothold(i, body, yaw);
    std::vector<Cand> c;
    for (FootholdId id = 0; id < static_cast<FootholdId>(terrain.size()); ++id) {
      const Vec2& p = terrain.foothold(id);
      bool taken = false;
      for (int j = 0; j < kLegs; ++j) taken = taken || (has_leg(opt.support, j) && x.foot[j] == id);
      if (!taken && ws.contains(p)) c.push_back({id, ws.exit_distance(p, -md), (p - nominal).norm()});
    }
    if (c.empty()) continue;  // held up
    std::sort(c.begin(), c.end(), [&](const Cand& a, const Cand& b) {
      if (a.km != b.km) return a.km > b.km;
      if (a.nominal != b.nominal) return a.nominal < b.nominal;
      const Vec2 &pa = terrain.foothold(a.id), &pb = terrain.foothold(b.id);
      return pa.x() != pb.x() ? pa.x() < pb.x() : pa.y() < pb.y();
    });
    legs.push_back(i);
    cand.push_back(std::move(c));
  }
  double product = 1;
  for (const auto& c : cand) product *= static_cast<double>(c.size());
  if (top_k) *top_k = product > 64;
  if (product > 64)
    for (auto& c : cand) {
      if (params.foothold_cell > 0) {  // the first (best) of each cell of the c-grid, cells centred on multiples of c
        std::vector<Cand> best_of_cell;
        std::vector<std::pair<long long, long long>> cells;
        for (const Cand& a : c) {
          const Vec2& p = terrain.foothold(a.id);
          const std::pair<long long, long long> cell{static_cast<long long>(std::floor(p.x() / params.foothold_cell + 0.5)),
                                                     static_cast<long long>(std::floor(p.y() / params.foothold_cell + 0.5))};
          if (std::find(cells.begin(), cells.end(), cell) != cells.end()) continue;
          cells.push_back(cell);
          best_of_cell.push_back(a);
        }
        c = std::move(best_of_cell);
      }
      c.resize(std::min<std::size_t>(c.size(), static_cast<std::size_t>(params.foothold_top_k)));
    }
  std::vector<Scored> all;
  std::vector<std::size_t> pick(legs.size(), 0);
  while (true) {
    bool distinct = true;
    for (std::size_t k = 0; k < legs.size(); ++k)
      for (std::size_t j = 0; j < k; ++j) distinct = distinct && cand[k][pick[k]].id != cand[j][pick[j]].id;
    if (distinct) {
      Scored s;
      s.foot = x.foot;
      std::vector<Vec2> ground;
      double km = 0;
      for (int i = 0; i < kLegs; ++i)
        if (!has_leg(opt.support, i)) s.foot[i] = kNoFoothold;
      for (std::size_t k = 0; k < legs.size(); ++k) {
        s.foot[legs[k]] = cand[k][pick[k]].id;
        km += cand[k][pick[k]].km;
      }
      for (int i = 0; i < kLegs; ++i)
        if (s.foot[i] != kNoFoothold) ground.push_back(terrain.foothold(s.foot[i]));
      s.sm = brute_margin(ground, body);
      double sm_term = s.sm;
      if (next_lift && ground.size() > 3 && ground.size() < static_cast<std::size_t>(kLegs)) {
        int r = -1;
        double least = std::numeric_limits<double>::infinity();
        for (int i = 0; i < kLegs; ++i) {
          if (!has_leg(opt.support, i)) continue;
          const double km_i = has_leg(x.broken, i) ? -1.0
                                                    : robot.workspace(i, body, yaw).exit_distance(terrain.foothold(x.foot[i]), -md);
          if (km_i < least) least = km_i, r = i;
        }
        std::vector<Vec2> rest;
        for (int i = 0; i < kLegs; ++i)
          if (s.foot[i] != kNoFoothold && i != r) rest.push_back(terrain.foothold(s.foot[i]));
        sm_term = brute_margin(rest, body);
        s.keeps_next_lift = sm_term >= params.bm_min - 1e-9;
      }
      s.score = params.w_km * (legs.empty() ? 0.0 : km / static_cast<double>(legs.size())) + params.w_sm * sm_term;
      all.push_back(s);
    }
    std::size_t k = legs.size();
    while (k > 0 && ++pick[k - 1] == cand[k - 1].size()) pick[--k] = 0;
    if (k == 0) break;
  }
  std::stable_sort(all.begin(), all.end(), [](const Scored& a, const Scored& b) {
    if (a.keeps_next_lift != b.keeps_next_lift) return a.keeps_next_lift;
    return a.score > b.score;
  });
  all.resize(std::min<std::size_t>(all.size(), static_cast<std::size_t>(std::clamp(count, 1, 8))));
  return all;
}

// Every state of a short random walk on random fields of two densities (sparse: a few
// candidates per leg, the exhaustive path; dense: products above 64, the top-k path), in
// both presets; at each, every feasible support state, every step option and count 1..4.
TEST(FootholdPruning, LandGivesTheBruteForceResultOnRandomFields) {
  const Robot robot;
  long compared = 0, top_k_cases = 0, multi = 0;
  for (const char* preset : {"paper", "extended"}) {
    const Params params = preset_params(preset);
    for (int density : {300, 2000}) {
      for (std::uint64_t seed = 1; seed <= 6; ++seed) {
        MapSpec m;
        m.random = RandomField{density, seed};
        const Terrain terrain(m, test::start_pad(robot, m));
        const TransitionModel model(robot, terrain, params, 0);
        Rng rng(seed);
        HexState x = model.start_state();
        for (int walk = 0; walk < 5; ++walk) {
          std::vector<SupportOption> opts;
          model.feasible_supports(x, opts);
          for (const SupportOption& opt : opts) {
            std::array<double, 3> options;
            const int n_options = TransitionModel::step_options(opt.max_step, options);
            std::vector<double> steps(options.begin(), options.begin() + n_options);
            steps.push_back(0.0);  // l = 0 as well: a re-placement move lands this way
            const int n = static_cast<int>(steps.size());
            for (int j = 0; j < n; ++j) {
              for (int count = 1; count <= 4; ++count) {
                std::vector<HexState> out;
                const bool ok = model.land(x, opt, steps[j], count, out);
                bool top_k = false;
                const std::vector<Scored> want =
                    brute_land(robot, terrain, params, x, opt, steps[j], count, &top_k, model.headings().size() > 1);
                top_k_cases += top_k;
                const std::string where = std::string(preset) + " field " + std::to_string(density) + "/" + std::to_string(seed) +
                                          " walk " + std::to_string(walk) + " s " + support_state_string(opt.support) +
                                          " step " + std::to_string(j) + " count " + std::to_string(count);
                ASSERT_EQ(ok, !want.empty()) << where;
                ASSERT_EQ(out.size(), want.size()) << where;
                ++compared;
                multi += want.size() > 1;
                for (std::size_t r = 0; r < want.size(); ++r) {
                  EXPECT_NEAR(out[r].margin, want[r].sm, 1e-9) << where << " rank " << r;
                  // A near tie (scores within 1e-9) may order differently under rounding.
                  const bool tie = (r > 0 && want[r - 1].keeps_next_lift == want[r].keeps_next_lift &&
                                    want[r - 1].score - want[r].score < 1e-9) ||
                                   (r + 1 < want.size() && want[r].keeps_next_lift == want[r + 1].keeps_next_lift &&
                                    want[r].score - want[r + 1].score < 1e-9);
                  if (!tie) {
                    EXPECT_EQ(out[r].foot, want[r].foot) << where << " rank " << r;
                  }
                }
              }
            }
          }
          HexState next;
          if (!model.random_step(x, rng, next)) break;
          x = next;
        }
      }
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_GT(top_k_cases, 100);  // the dense fields reach the top-k path
  EXPECT_GT(multi, 100);  // the count > 1 ranking is exercised
}

// The window walk (footholds.cpp): a leg reads only the footholds whose KM can reach its
// threshold, and the landing must still be the one the rules give over the whole workspace.
// With two or more legs to place the window's top k must settle the top-k rule; with one
// (the single window) the footholds not read must be unable to win. A 0.05 m grid (about
// 200 footholds per workspace) with a hole band the left legs cross (so that some windows
// come up short and the legs are walked again in whole), under both presets, and under the
// paper's with the score almost all SM (w_km 0.05, w_sm 5), where the footholds of best KM
// often do not win and the single window must give way to the whole walk: on that grid
// (above 64 footholds per workspace: the top-k rule) and on a 0.1 m one (about 50: every
// foothold may win, so an unread one must be proven worse). Every
// landing of a random walk, each feasible support state and step, is compared with the
// literal scan of brute_land; at least 200 of each kind go through the window (every leg
// to place has a threshold when land() is called).
TEST(FootholdWindow, LandingsThroughTheWindowAreTheWholeWalksOnADenseGrid) {
  const Robot robot;
  long compared = 0, windowed = 0, single_windowed = 0;
  Params sm_weighted = preset_params("paper");
  sm_weighted.w_km = 0.05;
  sm_weighted.w_sm = 5;
  struct Case {
    const char* name;
    Params params;
    double resolution;  // m, of the grid
  };
  for (const auto& [name, params, resolution] : {Case{"paper", preset_params("paper"), 0.05},
                                                 Case{"extended", preset_params("extended"), 0.05},
                                                 Case{"sm-weighted", sm_weighted, 0.05},
                                                 Case{"sm-weighted sparse", sm_weighted, 0.1}}) {
    MapSpec m = test::flat_field(resolution);
    Shape band;
    band.min = Vec2(1.0, 0.5);
    band.max = Vec2(1.6, 2.5);
    m.holes.push_back(band);
    const Terrain terrain(m, test::start_pad(robot, m));
    const TransitionModel model(robot, terrain, params, 0);
    Rng rng(7);
    HexState x = model.start_state();
    for (int walk = 0; walk < 40; ++walk) {
      std::vector<SupportOption> opts;
      model.feasible_supports(x, opts);
      for (const SupportOption& opt : opts) {
        const LegMask to_place = static_cast<LegMask>(kAllLegs & ~opt.support & ~x.broken);
        if (leg_count(to_place) < 1) continue;
        std::array<double, 3> steps;
        const int n_steps = TransitionModel::step_options(opt.max_step, steps);
        for (int j = 0; j < n_steps; ++j) {
          bool through_window = true;
          for (int i = 0; i < kLegs; ++i)
            through_window = through_window && (!has_leg(to_place, i) || model.window_threshold(i) > 0);
          std::vector<HexState> out;
          const bool ok = model.land(x, opt, steps[j], 1, out);
          // The best two, to tell a near tie (scores within 1e-9, which rounding may order
          // either way) from a landing that must be the same.
          const std::vector<Scored> want =
              brute_land(robot, terrain, params, x, opt, steps[j], 2, nullptr, model.headings().size() > 1);
          const std::string where = std::string(name) + " walk " + std::to_string(walk) + " s " +
                                    support_state_string(opt.support) + " step " + std::to_string(j);
          ASSERT_EQ(ok, !want.empty()) << where;
          ASSERT_EQ(out.size(), want.empty() ? 0u : 1u) << where;
          if (!want.empty()) {
            const bool tie = want.size() > 1 && want[0].keeps_next_lift == want[1].keeps_next_lift &&
                             want[0].score - want[1].score < 1e-9;
            if (!tie) {
              EXPECT_EQ(out[0].foot, want[0].foot) << where;
              EXPECT_NEAR(out[0].margin, want[0].sm, 1e-9) << where;
            }
          }
          ++compared;
          (leg_count(to_place) >= 2 ? windowed : single_windowed) += through_window;
        }
      }
      HexState next;
      if (!model.random_step(x, rng, next)) break;
      x = next;
    }
  }
  EXPECT_GT(compared, 600);
  EXPECT_GT(windowed, 200);
  EXPECT_GT(single_windowed, 200);
}

// The landing memo (land_at): a landing asked for again is answered from the memo, and it
// must be the same landing, while each input the result depends on must tell two landings
// apart. The memo has one entry here (0 bits), so each landing below meets the one before
// it in the same entry. On the flat 0.05 m grid from the start state, L6 breaking at step
// 3, the first feasible support state that moves the body, at its MS:
TEST(LandingMemo, ARepeatedLandingIsTheSameAndEachInputItDependsOnCounts) {
  const Robot robot;
  const Params params = preset_params("paper");
  const MapSpec m = test::flat_field(0.05);
  const Terrain terrain(m, test::start_pad(robot, m));
  FaultSchedule faults;
  faults.step[5] = 3;
  const TransitionModel model(robot, terrain, params, faults, /*landing_memo_bits=*/0);
  EXPECT_THROW(TransitionModel(robot, terrain, params, faults, TransitionModel::kMaxLandingMemoBits + 1),
               std::invalid_argument);
  const HexState x = model.start_state();
  std::vector<SupportOption> opts;
  model.feasible_supports(x, opts);
  const auto moving = std::find_if(opts.begin(), opts.end(), [](const SupportOption& o) { return o.max_step > 0.05; });
  ASSERT_NE(moving, opts.end());
  const SupportOption opt = *moving;
  const auto land_one = [&](const HexState& from, bool fault_tolerant = true) {
    std::vector<HexState> out;
    EXPECT_TRUE(model.land(from, opt, opt.max_step, 1, out, fault_tolerant));
    return out.empty() ? HexState{} : out[0];
  };
  const HexState first = land_one(x);
  int swing_leg = -1, support_leg = -1;
  for (int i = kLegs - 1; i >= 0; --i) (has_leg(opt.support, i) ? support_leg : swing_leg) = i;
  ASSERT_GE(swing_leg, 0);
  ASSERT_NE(first.foot[swing_leg], kNoFoothold);  // a free grid point in every workspace

  // The same landing again (now from the memo): every field the same.
  const HexState again = land_one(x);
  EXPECT_TRUE(again == first);
  EXPECT_EQ(again.margin, first.margin);
  EXPECT_EQ(again.advance, first.advance);
  EXPECT_EQ(again.index, 1);
  EXPECT_EQ(again.broken, 0);  // L6 is not broken yet after one transition

  // The index: from a state two transitions in, the landing is the state after 3, in
  // which L6 is broken (FaultSchedule::at(3)); the feet are the same (nothing else differs).
  HexState later = x;
  later.index = 2;
  const HexState third = land_one(later);
  EXPECT_EQ(third.index, 3);
  EXPECT_EQ(third.broken, leg_bit(5));
  EXPECT_EQ(third.foot, first.foot);

  // The broken legs of x: a broken swing leg is lifted for good and never lands (§7.3).
  HexState broken = x;
  broken.broken = leg_bit(swing_leg);
  EXPECT_EQ(land_one(broken).foot[swing_leg], kNoFoothold);

  // The feet of the support legs: one moved to the grid point nearest 0.05 m further along
  // x (within 0.05 / sqrt 2 m of it: closer than the pad point itself) stays there after
  // the landing (support feet do not move).
  EXPECT_TRUE(land_one(x) == first);  // (back in the memo's entry, for the next one)
  HexState moved = x;
  const Vec2 p = terrain.foothold(x.foot[support_leg]) + Vec2(0.05, 0);
  moved.foot[support_leg] = terrain.find(p, 0.05);
  ASSERT_NE(moved.foot[support_leg], kNoFoothold);
  ASSERT_NE(moved.foot[support_leg], x.foot[support_leg]);
  EXPECT_EQ(land_one(moved).foot[support_leg], moved.foot[support_leg]);

  // Fault tolerance: with the body 6 m to the side every workspace is off the grid (it
  // ends at y = 2.5 m, and no foot reaches 1.5 m from the body), so without fault tolerance
  // the landing is impossible, and with it every swing leg is held up; asked in turn.
  const Vec2 far = x.body + Vec2(0, 6);
  for (int i = 0; i < kLegs; ++i) {
    std::vector<FootholdId> ids;
    terrain.query(model.workspace(i, far), ids);
    ASSERT_TRUE(ids.empty());
  }
  for (int round = 0; round < 2; ++round) {
    std::vector<HexState> out;
    EXPECT_FALSE(model.land_at(x, opt.support, far, 0.0, 1, out, false)) << round;
    EXPECT_TRUE(out.empty());
    ASSERT_TRUE(model.land_at(x, opt.support, far, 0.0, 1, out, true)) << round;
    ASSERT_EQ(out.size(), 1u);
    for (int i = 0; i < kLegs; ++i)
      EXPECT_EQ(out[0].foot[i], has_leg(opt.support, i) ? x.foot[i] : kNoFoothold) << round << " leg " << i;
  }
}

}  // namespace
