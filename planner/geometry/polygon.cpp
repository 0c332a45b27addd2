#include "geometry/polygon.h"

#include <algorithm>
#include <cmath>

namespace hexplan {

namespace {
constexpr double kAreaEps = 1e-12;

double segment_distance(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - p).norm();
}
}  // namespace

bool ConvexPolygon::degenerate() const { return n_ < 3 || polygon_area(*this) <= kAreaEps; }

ConvexPolygon convex_hull(const Vec2* points, int n) {
  std::array<Vec2, ConvexPolygon::kCapacity> pts;
  for (int i = 0; i < n; ++i) pts[i] = points[i];
  std::sort(pts.begin(), pts.begin() + n, [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  // Remove exact duplicates.
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (m == 0 || pts[i] != pts[m - 1])
      pts[m++] = pts[i];
  ConvexPolygon hull;
  if (m <= 2) {
    for (int i = 0; i < m; ++i) hull.push_back(pts[i]);
    return hull;
  }
  std::array<Vec2, 2 * ConvexPolygon::kCapacity> h;
  int k = 0;
  auto turn = [&](const Vec2& o, const Vec2& a, const Vec2& b) { return cross(a - o, b - o); };
  for (int i = 0; i < m; ++i) {  // lower hull
    const Vec2& p = pts[i];
    while (k >= 2 && turn(h[k - 2], h[k - 1], p) <= 0) --k;
    h[k++] = p;
  }
  for (int i = m - 2, lower = k + 1; i >= 0; --i) {  // upper hull
    const Vec2& p = pts[i];
    while (k >= lower && turn(h[k - 2], h[k - 1], p) <= 0) --k;
    h[k++] = p;
  }
  for (int i = 0; i < k - 1; ++i) hull.push_back(h[i]);
  return hull;
}

double polygon_area(const ConvexPolygon& poly) {
  const int n = poly.size();
  double twice = 0;
  for (int i = 0; i < n; ++i) twice += cross(poly[i], poly[(i + 1) % n]);
  return 0.5 * twice;
}

Vec2 polygon_centroid(const ConvexPolygon& poly) {
  const int n = poly.size();
  const double a = polygon_area(poly);
  if (n == 0) return Vec2::Zero();
  if (std::abs(a) <= kAreaEps) {  // degenerate: mean of the vertices
    Vec2 s = Vec2::Zero();
    for (const Vec2& v : poly) s += v;
    return s / n;
  }
  double cx = 0, cy = 0;
  for (int i = 0; i < n; ++i) {
    const Vec2& p = poly[i];
    const Vec2& q = poly[(i + 1) % n];
    const double c = cross(p, q);
    cx += (p.x() + q.x()) * c;
    cy += (p.y() + q.y()) * c;
  }
  return {cx / (6 * a), cy / (6 * a)};
}

double stability_margin(const ConvexPolygon& poly, const Vec2& p) {
  const int n = poly.size();
  if (n == 0) return -std::numeric_limits<double>::infinity();
  if (poly.degenerate()) {
    double d = (poly[0] - p).norm();
    for (int i = 0; i + 1 < n; ++i) d = std::min(d, segment_distance(poly[i], poly[i + 1], p));
    return -d;
  }
  double sm = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const Vec2& a = poly[i];
    const Vec2 e = poly[(i + 1) % n] - a;
    sm = std::min(sm, cross(e, p - a) / e.norm());
  }
  return sm;
}

double hull_margin(const Vec2* pts, int n, const Vec2& p) {
  constexpr double kOnLine = 1e-9;  // m: a point this close to a line counts as on it
  double sm = std::numeric_limits<double>::infinity();
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      if (a == b) continue;
      const Vec2 e = pts[b] - pts[a];
      if (e.squaredNorm() == 0) continue;  // coincident points add no edge
      const double inv_len = 1.0 / e.norm();
      bool edge = true;
      for (int c = 0; c < n && edge; ++c)
        edge = c == a || c == b || cross(e, pts[c] - pts[a]) * inv_len >= -kOnLine;
      if (edge) sm = std::min(sm, cross(e, p - pts[a]) * inv_len);
    }
  return n < 2 ? -std::numeric_limits<double>::infinity() : sm;
}

bool hull_margin_at_least(const Vec2* pts, int n, const Vec2& p, double need) {
  constexpr double kOnLine = 1e-9;  // as hull_margin
  if (n < 3) return false;
  bool distinct = false;  // coincident points bound no region
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      if (a == b) continue;
      const Vec2 e = pts[b] - pts[a];
      const double len2 = e.squaredNorm();
      if (len2 == 0) continue;
      distinct = true;
      const double d = cross(e, p - pts[a]);  // |e| times p's signed distance to the line
      if (d >= 0 && d * d >= need * need * len2) continue;  // at least `need` inside this line
      const double inv_len = 1.0 / std::sqrt(len2);
      bool edge = true;
      for (int c = 0; c < n && edge; ++c)
        edge = c == a || c == b || cross(e, pts[c] - pts[a]) * inv_len >= -kOnLine;
      if (edge && d * inv_len < need) return false;
    }
  return distinct;
}

double advance_amount(const ConvexPolygon& poly, const Vec2& p, const Vec2& dir, double margin) {
  if (poly.degenerate()) return 0.0;
  const int n = poly.size();
  double t_max = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const Vec2& a = poly[i];
    const Vec2 e = poly[(i + 1) % n] - a;
    const double len = e.norm();
    const double dist = cross(e, p - a) / len;  // signed distance to this edge's line
    const double rate = cross(e, dir) / len;    // its change per metre along dir
    if (dist < margin - 1e-9) return 0.0;  // outside the reduced polygon (beyond rounding)
    if (rate < 0) t_max = std::min(t_max, (dist - margin) / -rate);
  }
  return std::max(0.0, t_max);
}

ConvexPolygon inward_offset(const ConvexPolygon& poly, double d) {
  if (poly.degenerate()) return {};
  // Sutherland-Hodgman: clip the polygon by every edge's half-plane moved inwards by d.
  std::array<Vec2, 2 * ConvexPolygon::kCapacity + 2> cur, next;
  int nc = poly.size();
  for (int i = 0; i < nc; ++i) cur[i] = poly[i];
  const int n = poly.size();
  for (int i = 0; i < n && nc > 0; ++i) {
    const Vec2& a = poly[i];
    const Vec2 e = poly[(i + 1) % n] - a;
    const double len = e.norm();
    auto side = [&](const Vec2& q) { return cross(e, q - a) / len - d; };
    int nn = 0;
    for (int j = 0; j < nc; ++j) {
      const Vec2& s = cur[j];
      const Vec2& t = cur[(j + 1) % nc];
      const double fs = side(s), ft = side(t);
      if (fs >= 0) next[nn++] = s;
      if ((fs >= 0) != (ft >= 0)) next[nn++] = s + (t - s) * (fs / (fs - ft));
    }
    cur = next;
    nc = nn;
  }
  // Drop the near-duplicate vertices that clipping leaves, then re-hull (also orders CCW).
  ConvexPolygon out;
  if (nc == 0) return out;
  std::array<Vec2, ConvexPolygon::kCapacity> kept;
  int nk = 0;
  for (int j = 0; j < nc && nk < ConvexPolygon::kCapacity; ++j) {
    const Vec2& q = cur[j];
    bool dup = false;
    for (int m = 0; m < nk; ++m) dup = dup || (kept[m] - q).norm() < 1e-12;
    if (!dup) kept[nk++] = q;
  }
  return convex_hull(kept.data(), nk);
}

}  // namespace hexplan
