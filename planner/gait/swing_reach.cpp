// Every working leg can swing again (docs/model.md §7.5): the reachability constraint over
// stances that keeps a robot with a broken leg out of states from which some working leg
// could only be lifted by moves the model does not have.
#include "gait/transition.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

namespace hexplan {

bool TransitionModel::swing_reach_applies(const HexState& x) const {
  return x.broken && headings_.size() >= 2 && params_.replacement;
}

bool TransitionModel::every_leg_liftable(const HexState& z, int j, FootholdId at) const {
  const LegMask ground = z.contact();
  const LegMask working = static_cast<LegMask>(ground & ~z.broken);
  const double need = params_.bm_min - kMarginTolerance;
  std::array<Vec2, kLegs> pts;
  // Legs in turn from the one that failed last: most calls fail, and fail on the same leg
  // (the order changes only how soon the answer is known).
  for (int k = 0; k < kLegs; ++k) {
    const int r = (last_unliftable_ + k) % kLegs;
    if (!has_leg(working, r)) continue;
    // The COG's margin in the polygon of the ground feet without r (j standing at `at`).
    int n = 0;
    for (int i = 0; i < kLegs; ++i)
      if (i != r && has_leg(ground, i)) pts[n++] = terrain_.foothold(i == j ? at : z.foot[i]);
    if (!hull_margin_at_least(pts.data(), n, z.body, need)) {
      last_unliftable_ = r;
      return false;
    }
  }
  return true;
}

bool TransitionModel::every_leg_can_swing(const HexState& z) const {
  if (swing_reach_memo_.empty()) swing_reach_memo_.resize(std::size_t{1} << kSwingReachMemoBits);
  std::uint64_t bx, by;
  std::memcpy(&bx, &z.body.x(), 8);
  std::memcpy(&by, &z.body.y(), 8);
  constexpr std::uint64_t kMix = 0x9E3779B97F4A7C15ull;
  std::uint64_t h = (std::uint64_t{z.broken} << 1 | (z.replaced ? 1u : 0u)) * kMix;
  for (int i = 0; i < kLegs; ++i) h = (h ^ static_cast<std::uint32_t>(z.foot[i])) * kMix;
  h = (h ^ bx) * kMix;
  h = (h ^ by) * kMix;
  SwingReachMemo& m = swing_reach_memo_[h >> (64 - kSwingReachMemoBits)];
  const std::uint8_t replaced = z.replaced ? 2 : 0;
  if ((m.flags & 1) && (m.flags & 2) == replaced && m.broken == z.broken && m.body_x == bx && m.body_y == by &&
      m.foot == z.foot)
    return (m.flags & 4) != 0;
  const bool can = every_leg_can_swing_uncached(z);
  m.foot = z.foot;
  m.body_x = bx;
  m.body_y = by;
  m.broken = z.broken;
  m.flags = static_cast<std::uint8_t>(1 | replaced | (can ? 4 : 0));
  return can;
}

bool TransitionModel::lift_reachable(const HexState& z, int r, int j, FootholdId at) const {
  // The ground feet (j standing at `at`), their legs, and r's place among them.
  const LegMask ground = z.contact();
  const double need = params_.bm_min - kMarginTolerance;
  std::array<int, kLegs> legs;
  std::array<Vec2, kLegs> p;
  int n = 0;
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(ground, i)) {
      legs[n] = i;
      p[n++] = terrain_.foothold(i == j ? at : z.foot[i]);
    }
  // The polygon of the others, counter-clockwise: per edge the COG's signed distance d
  // (positive inside) and the unit edge direction e; along a body move u, d changes by
  // cross(e, u) per metre.
  std::array<Vec2, kLegs> rest;
  int m = 0;
  for (int k = 0; k < n; ++k)
    if (legs[k] != r) rest[m++] = p[k];
  const ConvexPolygon hull = convex_hull(rest.data(), m);
  if (hull.degenerate()) return false;
  std::array<double, ConvexPolygon::kCapacity> d;
  std::array<Vec2, ConvexPolygon::kCapacity> e;
  double now = std::numeric_limits<double>::infinity();
  for (int k = 0; k < hull.size(); ++k) {
    const Vec2 edge = hull[(k + 1) % hull.size()] - hull[k];
    e[k] = edge / edge.norm();
    d[k] = cross(e[k], z.body - hull[k]);
    now = std::min(now, d[k]);
  }
  if (now >= need) return true;
  // One sway: along a heading of H, up to where the first ground foot leaves its workspace.
  const Vec2 md = motion_direction(z.body);
  for (std::size_t h = 0; h < headings_.size(); ++h) {
    const double ch = std::cos(headings_[h]), sh = std::sin(headings_[h]);
    const Vec2 u(ch * md.x() - sh * md.y(), sh * md.x() + ch * md.y());
    double limit = std::numeric_limits<double>::infinity();
    for (int k = 0; k < n; ++k) limit = std::min(limit, workspace(legs[k], z.body).exit_distance(p[k], -u));
    if (!(limit >= params_.progress_eps)) continue;
    // The margin along the move, min_k (d_k + l c_k), is concave in l: its largest value on
    // [0, limit] is at an end or where two edges' lines cross.
    std::array<double, ConvexPolygon::kCapacity> c;
    for (int k = 0; k < hull.size(); ++k) c[k] = cross(e[k], u);
    auto margin_at = [&](double l) {
      double v = std::numeric_limits<double>::infinity();
      for (int k = 0; k < hull.size(); ++k) v = std::min(v, d[k] + l * c[k]);
      return v;
    };
    if (margin_at(limit) >= need) return true;
    for (int a = 0; a < hull.size(); ++a)
      for (int b = a + 1; b < hull.size(); ++b) {
        if (std::abs(c[a] - c[b]) < 1e-12) continue;
        const double l = (d[b] - d[a]) / (c[a] - c[b]);
        if (l > 0 && l < limit && margin_at(l) >= need) return true;
      }
  }
  return false;
}

bool TransitionModel::every_leg_can_swing_uncached(const HexState& z) const {
  // With four working feet on the ground no stance lets each of them lift (the four
  // triangles of three of them meet only on the diagonals): that walk alternates a sway and
  // a lift, and the test asks nothing of it (§7.5). Its own question, lift_reachable, is
  // asked where the walk chooses: the re-placement towards the next lift, the free gait.
  const LegMask ground = z.contact();
  const LegMask working = static_cast<LegMask>(ground & ~z.broken);
  if (leg_count(working) < 5) return true;
  if (every_leg_liftable(z)) return true;
  // Re-placements are offered only from a state not reached by one (§7.2).
  if (z.replaced) return false;
  const int r0 = last_unliftable_;  // a working leg that cannot be lifted now
  const double need = params_.bm_min - kMarginTolerance;
  // Legs in turn from the one whose re-placement answered last (an order only).
  for (int t = 0; t < kLegs; ++t) {
    const int j = (last_replaced_helper_ + t) % kLegs;
    if (j == r0 || !has_leg(working, j) ||
        support_margin(z, static_cast<LegMask>(ground & ~leg_bit(j)), z.body) < need)
      continue;  // j cannot be lifted with the body still
    // A foothold f of j can let r0 lift only from beyond every edge of the hull of the other
    // feet (without r0 and j) that lies nearer the COG than BM_min: with f on or inside
    // such an edge's line, that edge stays an edge of the polygon with f. A half-plane test
    // per such edge spares the full test for most footholds.
    std::array<Vec2, kLegs> rest;
    int n = 0;
    for (int i = 0; i < kLegs; ++i)
      if (i != r0 && i != j && has_leg(ground, i)) rest[n++] = terrain_.foothold(z.foot[i]);
    const ConvexPolygon hull = convex_hull(rest.data(), n);
    std::array<Vec2, 2 * kLegs> near_a, near_e;  // the near edges: a point and the direction
    int n_near = 0;
    const bool filter = !hull.degenerate();
    for (int k = 0; filter && k < hull.size(); ++k) {
      const Vec2& a = hull[k];
      const Vec2 e = hull[(k + 1) % hull.size()] - a;
      if (cross(e, z.body - a) < need * e.norm()) {
        near_a[n_near] = a;
        near_e[n_near++] = e;
      }
    }
    // Whether some such foothold exists: the answer does not depend on the order in which
    // they are tried, so the walk stops at the first (in cell order, unsorted).
    const bool helps = terrain_.any_in(workspace(j, z.body), [&](FootholdId id, const Vec2& f) {
      for (int k = 0; k < n_near; ++k)
        if (cross(near_e[k], f - near_a[k]) >= 0) return false;
      return !z.foot_on(id, ground) && every_leg_liftable(z, j, id);
    });
    if (helps) {
      last_replaced_helper_ = j;
      return true;
    }
  }
  return false;
}

}  // namespace hexplan
