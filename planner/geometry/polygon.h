#pragma once
// Convex support polygons and the stability quantities of docs/model.md §5.
// Units: metres. Polygons are convex, counter-clockwise, without repeated or collinear
// vertices. A support polygon has at most six vertices (one per leg); the fixed capacity
// keeps the hot path free of allocation.
#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>

namespace hexplan {

using Vec2 = Eigen::Vector2d;

inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

class ConvexPolygon {
public:
  static constexpr int kCapacity = 12;

  int size() const { return n_; }
  bool empty() const { return n_ == 0; }
  const Vec2& operator[](int i) const { return v_[i]; }
  const Vec2* begin() const { return v_.data(); }
  const Vec2* end() const { return v_.data() + n_; }
  void push_back(const Vec2& p) { v_[n_++] = p; }
  void clear() { n_ = 0; }
  // A polygon with fewer than three vertices (or zero area) bounds no region.
  bool degenerate() const;

private:
  std::array<Vec2, kCapacity> v_;
  int n_ = 0;
};

// Convex hull (Andrew's monotone chain), counter-clockwise, collinear points dropped.
// n <= ConvexPolygon::kCapacity.
ConvexPolygon convex_hull(const Vec2* points, int n);

// Signed area (eq. 3; positive for counter-clockwise) and centroid (eqs. 1-2).
double polygon_area(const ConvexPolygon& poly);
Vec2 polygon_centroid(const ConvexPolygon& poly);

// Stability margin SM of p: the signed distance to the nearest edge of the polygon,
// positive inside. For a degenerate polygon (a point or a segment) it is minus the
// distance from p to it, so it never exceeds zero.
double stability_margin(const ConvexPolygon& poly, const Vec2& p);

// The stability margin of p in the convex hull of n <= 6 points, without building the
// hull: the minimum signed distance to the lines through the hull's edges (point pairs with
// no point strictly to their right). Equals stability_margin(convex_hull(...), p) whenever
// the hull bounds a region; <= 0 for collinear points.
double hull_margin(const Vec2* pts, int n, const Vec2& p);
// Whether hull_margin(pts, n, p) >= need (n >= 3, need > 0), deciding most point pairs
// without a square root: a pair whose line lies at least `need` from p, on the inner side,
// cannot be the violating edge whether or not it is a hull edge, so only the pairs with p
// nearer (or outside) are tested for being one.
bool hull_margin_at_least(const Vec2* pts, int n, const Vec2& p, double need);

// star_hull_margin (below) that may stop early: after each hull edge, when give_up(the
// least distance so far) holds, it returns that distance, which is then at least the
// margin (every edge left can only lower it). Otherwise, the margin. The edges are taken
// in turn from the one at position `first_edge` of the hull (clamped to it), and
// first_edge is set to the position of the least distance found: a hint for the next
// call, so that the edge likeliest to give up comes first (the minimum does not depend on
// the order).
template <class GiveUp>
double star_hull_margin_until(const Vec2* pts, int n, const Vec2& p, GiveUp&& give_up, int& first_edge) {
  std::array<int, ConvexPolygon::kCapacity> idx;
  for (int i = 0; i < n; ++i) idx[i] = i;
  int m = n;
  for (bool removed = true; removed && m > 3;) {
    removed = false;
    for (int k = 0; k < m; ++k) {  // (neighbours by a wrap, not a division per vertex)
      const Vec2& a = pts[idx[k == 0 ? m - 1 : k - 1]];
      const Vec2& b = pts[idx[k]];
      const Vec2& c = pts[idx[k + 1 == m ? 0 : k + 1]];
      if (cross(b - a, c - b) <= 0) {  // not a left turn: b is inside the hull or on an edge
        for (int j = k; j + 1 < m; ++j) idx[j] = idx[j + 1];
        --m;
        removed = true;
        break;
      }
    }
  }
  double sm = std::numeric_limits<double>::infinity();
  int k = std::max(0, std::min(first_edge, m - 1));  // (no edge at all when n = 0: the loop does not run)
  for (int done = 0; done < m; ++done, k = k + 1 == m ? 0 : k + 1) {
    const Vec2& a = pts[idx[k]];
    const Vec2 e = pts[idx[k + 1 == m ? 0 : k + 1]] - a;
    const double d = cross(e, p - a) / e.norm();
    if (d < sm) {
      sm = d;
      first_edge = k;
    }
    if (give_up(sm)) break;
  }
  return sm;
}
// The same as hull_margin for n <= 6 points given in counter-clockwise angular order around
// p, with p strictly inside their hull (the star-shaped case: reflex vertices are dropped
// in one Graham-style pass). Identical to stability_margin(convex_hull(...), p) there.
inline double star_hull_margin(const Vec2* pts, int n, const Vec2& p) {
  int first_edge = 0;
  return star_hull_margin_until(pts, n, p, [](double) { return false; }, first_edge);
}

// Advance amount AA: the largest t >= 0 such that p + t * dir keeps a stability margin of
// at least `margin` (i.e. stays in the reduced polygon). dir is a unit vector. Returns 0
// when p is already outside the reduced polygon, +infinity when nothing bounds the motion.
double advance_amount(const ConvexPolygon& poly, const Vec2& p, const Vec2& dir, double margin);

// The reduced support polygon: the inward offset of a convex polygon by d >= 0, i.e. the
// points whose stability margin is >= d. Empty when the offset polygon vanishes.
ConvexPolygon inward_offset(const ConvexPolygon& poly, double d);

}  // namespace hexplan
