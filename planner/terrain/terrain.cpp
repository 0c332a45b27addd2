#include "terrain/terrain.h"

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace hexplan {

namespace {
// Two footholds are the same point when they agree to 0.1 micrometre: the key is the
// quantised pair itself, compared exactly (a hash of it, as before, merged distinct points:
// 344 of the 6,426 of `flat`). The map's coordinates are bounded (map codec), far inside
// the range where llround is defined.
struct PointKey {
  std::int64_t qx, qy;  // 1e-7 m units
  bool operator==(const PointKey& o) const { return qx == o.qx && qy == o.qy; }
};
struct PointKeyHash {
  std::size_t operator()(const PointKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.qx) * 0x9e3779b97f4a7c15ULL;
    h ^= static_cast<std::uint64_t>(k.qy) + 0x7f4a7c159e3779b9ULL + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};
PointKey point_key(const Vec2& p) {
  return {static_cast<std::int64_t>(std::llround(p.x() * 1e7)), static_cast<std::int64_t>(std::llround(p.y() * 1e7))};
}

constexpr double kShapeTol = 1e-9;   // Shape::contains' default tolerance, m
constexpr double kSlack = 1e-7;      // m, widens candidate ranges past rounding

// One shape on one grid row y: answers Shape::contains(p, closed) for the points of that
// row, exactly (the same comparisons on the same numbers), in O(log E) per point for a
// polygon of E edges instead of O(E): the even-odd crossings of the row are computed once
// and sorted, and the boundary test (distance to an edge <= tol) runs only against the
// edges that pass within tol of the point's x (found by a pointer walking the row).
class RowShape {
public:
  RowShape(const Shape& shape, double y) : shape_(shape) {
    const auto [mn, mx] = shape.bounds();
    xlo_ = mn.x() - kShapeTol - kSlack;
    xhi_ = mx.x() + kShapeTol + kSlack;
    if (shape.kind != Shape::Kind::Polygon) return;
    const auto& v = shape.vertices;
    const std::size_t n = v.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
      const Vec2& a = v[i];
      const Vec2& b = v[j];
      // As Shape::contains: a = vertices[i], b = vertices[j], the same expression.
      if ((a.y() > y) != (b.y() > y)) crossings_.push_back((b.x() - a.x()) * (y - a.y()) / (b.y() - a.y()) + a.x());
    }
    std::sort(crossings_.begin(), crossings_.end());
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& a = v[i];
      const Vec2& b = v[(i + 1) % n];
      const double lo_y = std::min(a.y(), b.y()), hi_y = std::max(a.y(), b.y());
      if (y < lo_y - kShapeTol - kSlack || y > hi_y + kShapeTol + kSlack) continue;
      // The x-range of the part of the edge within tol of the row (a superset), widened by tol.
      double x0 = std::min(a.x(), b.x()), x1 = std::max(a.x(), b.x());
      if (b.y() != a.y()) {
        const double t0 = std::clamp((y - kShapeTol - kSlack - a.y()) / (b.y() - a.y()), 0.0, 1.0);
        const double t1 = std::clamp((y + kShapeTol + kSlack - a.y()) / (b.y() - a.y()), 0.0, 1.0);
        const double xa = a.x() + t0 * (b.x() - a.x()), xb = a.x() + t1 * (b.x() - a.x());
        x0 = std::min(xa, xb);
        x1 = std::max(xa, xb);
      }
      near_.push_back({x0 - kShapeTol - kSlack, x1 + kShapeTol + kSlack, static_cast<std::uint32_t>(i)});
    }
    std::sort(near_.begin(), near_.end(), [](const Near& p, const Near& q) { return p.lo < q.lo; });
  }

  // Points must come in increasing x (a row is scanned left to right; skipping is fine).
  bool contains(const Vec2& p, bool closed) {
    if (p.x() < xlo_ || p.x() > xhi_) return false;
    if (shape_.kind != Shape::Kind::Polygon) return shape_.contains(p, closed);
    // Boundary first, as Shape::contains: an edge within tol decides.
    while (next_ < near_.size() && near_[next_].lo <= p.x()) active_.push_back(near_[next_++]);
    for (std::size_t k = 0; k < active_.size();) {
      const Near& e = active_[k];
      if (e.hi < p.x()) {  // passed: never again on this row
        active_[k] = active_.back();
        active_.pop_back();
        continue;
      }
      const auto& v = shape_.vertices;
      const Vec2& a = v[e.edge];
      const Vec2& b = v[(e.edge + 1) % v.size()];
      const Vec2 ab = b - a;
      const double len2 = ab.squaredNorm();
      const double u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      if ((a + u * ab - p).norm() <= kShapeTol) return closed;
      ++k;
    }
    // Even-odd: the crossings to the right of p.
    const auto right = crossings_.end() - std::upper_bound(crossings_.begin(), crossings_.end(), p.x());
    return (right % 2) == 1;
  }

private:
  struct Near {
    double lo, hi;
    std::uint32_t edge;
  };
  const Shape& shape_;
  double xlo_ = 0, xhi_ = 0;
  std::vector<double> crossings_;
  std::vector<Near> near_;
  std::vector<Near> active_;
  std::size_t next_ = 0;
};

// The work of resolving a region's grid against its holes, in shape-row and point-shape
// tests: bounded by kMaxTerrainWork so that no map takes much more than a second to build.
double region_work(const Shape& region, const std::vector<const Shape*>& holes, double res, long i0, long i1, long j0,
                   long j1) {
  const double rows = static_cast<double>(j1 - j0 + 1);
  const double cols = static_cast<double>(i1 - i0 + 1);
  const auto edges = [](const Shape& s) { return s.kind == Shape::Kind::Polygon ? static_cast<double>(s.vertices.size()) : 1.0; };
  double work = rows * edges(region) + rows * cols;
  for (const Shape* h : holes) {
    const auto [mn, mx] = h->bounds();
    const double hr = std::min(rows, (mx.y() - mn.y()) / res + 2);
    const double hc = std::min(cols, (mx.x() - mn.x()) / res + 2);
    work += hr * edges(*h) + hr * hc;  // its rows, then the points in its bounds
  }
  return work;
}
}  // namespace

Terrain::Terrain(MapSpec spec, const std::vector<Vec2>& start_pad) : spec_(std::move(spec)) {
  expand_random(spec_);
  std::unordered_map<PointKey, FootholdId, PointKeyHash> seen;
  auto add = [&](const Vec2& p) {
    const PointKey key = point_key(p);
    auto it = seen.find(key);
    if (it != seen.end()) return it->second;
    if (points_.size() >= kMaxMapPoints)
      throw std::invalid_argument("the map resolves to more than " + std::to_string(kMaxMapPoints) +
                                  " footholds; use a coarser resolution or smaller regions");
    points_.push_back(p);
    const auto id = static_cast<FootholdId>(points_.size() - 1);
    seen.emplace(key, id);
    return id;
  };
  for (const Vec2& p : spec_.points) add(p);
  const double res = spec_.resolution;
  // Region grid points, minus holes, scanned row by row (RowShape): a polygon costs its
  // edges once per row, not once per point, and a hole only the rows and points within
  // its bounds. Points are added in the order of the old point-by-point scan (columns
  // outer, rows inner), so foothold ids do not depend on how the holes are tested.
  double work = 0;
  for (const Shape& region : spec_.regions) {
    const auto [mn, mx] = region.bounds();
    const long i0 = std::lround(std::ceil(mn.x() / res - 1e-9)), i1 = std::lround(std::floor(mx.x() / res + 1e-9));
    const long j0 = std::lround(std::ceil(mn.y() / res - 1e-9)), j1 = std::lround(std::floor(mx.y() / res + 1e-9));
    if (i1 < i0 || j1 < j0) continue;
    if (static_cast<double>(i1 - i0 + 1) * static_cast<double>(j1 - j0 + 1) > 4.0 * kMaxMapPoints)
      throw std::invalid_argument("a region spans more than " + std::to_string(4 * kMaxMapPoints) +
                                  " grid points; use a coarser resolution");
    std::vector<const Shape*> holes;  // the holes whose bounds meet the region's
    for (const Shape& hole : spec_.holes) {
      const auto [hn, hx] = hole.bounds();
      if (hx.x() + kSlack >= mn.x() && hn.x() - kSlack <= mx.x() && hx.y() + kSlack >= mn.y() && hn.y() - kSlack <= mx.y())
        holes.push_back(&hole);
    }
    work += region_work(region, holes, res, i0, i1, j0, j1);
    if (work > kMaxTerrainWork)
      throw std::invalid_argument("the map's regions and holes need more than " +
                                  std::to_string(static_cast<long long>(kMaxTerrainWork)) +
                                  " shape tests to resolve (the limit, about a second of work); use fewer or smaller "
                                  "holes, fewer polygon vertices or a coarser resolution");
    std::vector<std::vector<long>> kept(static_cast<std::size_t>(i1 - i0 + 1));  // rows kept, per column
    for (long j = j0; j <= j1; ++j) {
      const double y = static_cast<double>(j) * res;
      RowShape row_region(region, y);
      std::vector<RowShape> row_holes;
      for (const Shape* h : holes) {
        const auto [hn, hx] = h->bounds();
        if (y >= hn.y() - kShapeTol - kSlack && y <= hx.y() + kShapeTol + kSlack) row_holes.emplace_back(*h, y);
      }
      for (long i = i0; i <= i1; ++i) {
        const Vec2 p(static_cast<double>(i) * res, y);
        if (!row_region.contains(p, true)) continue;
        bool in_hole = false;
        for (RowShape& h : row_holes)
          if (h.contains(p, false)) {
            in_hole = true;
            break;
          }
        if (!in_hole) kept[static_cast<std::size_t>(i - i0)].push_back(j);
      }
    }
    for (long i = i0; i <= i1; ++i)
      for (long j : kept[static_cast<std::size_t>(i - i0)])
        add(Vec2(static_cast<double>(i) * res, static_cast<double>(j) * res));
  }
  for (const Vec2& p : start_pad) start_pad_ids_.push_back(add(p));
  build_index();
}

void Terrain::build_index() {
  Vec2 mn = Vec2::Constant(std::numeric_limits<double>::infinity()), mx = -mn;
  for (const Vec2& p : points_) {
    mn = mn.cwiseMin(p);
    mx = mx.cwiseMax(p);
  }
  if (points_.empty()) mn = mx = Vec2::Zero();
  origin_ = mn;
  nx_ = std::max(1, static_cast<int>(std::floor((mx.x() - mn.x()) / cell_)) + 1);
  ny_ = std::max(1, static_cast<int>(std::floor((mx.y() - mn.y()) / cell_)) + 1);
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  std::vector<std::uint32_t> cell_index(points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const auto [cx, cy] = cell_of(points_[i]);
    cell_index[i] = static_cast<std::uint32_t>(cy * nx_ + cx);
    ++cell_start_[cell_index[i] + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cell_items_.resize(points_.size());
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < points_.size(); ++i)  // ascending ids within each cell
    cell_items_[fill[cell_index[i]]++] = static_cast<FootholdId>(i);
  cell_points_.resize(points_.size());
  for (std::size_t k = 0; k < cell_items_.size(); ++k) cell_points_[k] = points_[static_cast<std::size_t>(cell_items_[k])];
}

void Terrain::query(const AnnularSector& sector, std::vector<FootholdId>& out) const {
  const auto [mn, mx] = sector.bounds();
  const auto [x0, y0] = cell_of(mn);
  const auto [x1, y1] = cell_of(mx);
  const std::size_t first = out.size();
  for (int cy = y0; cy <= y1; ++cy)
    for (int cx = x0; cx <= x1; ++cx) {
      const std::size_t c = static_cast<std::size_t>(cy * nx_ + cx);
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const FootholdId id = cell_items_[k];
        if (sector.contains(points_[static_cast<std::size_t>(id)])) out.push_back(id);
      }
    }
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
}

void Terrain::collect_in(const AnnularSector& sector, const Vec2& lo, const Vec2& hi, std::vector<Hit>& out) const {
  out.clear();
  const auto [smin, smax] = sector.bounds();
  std::size_t n = 0;  // hits so far; out is sized ahead, each point written, n advanced when it is in
#ifdef __SSE2__
  // contains()'s constants (default tolerance) and the box, in both lanes.
  constexpr double kTol = 1e-9;
  const double r_lo = std::max(0.0, sector.r_min - kTol), r_hi = sector.r_max + kTol;
  const struct {
    __m128d ax, ay, r2_lo, r2_hi, lo_x, lo_y, hi_x, hi_y, neg_tol, box_lo_x, box_lo_y, box_hi_x, box_hi_y;
  } sse{_mm_set1_pd(sector.apex.x()), _mm_set1_pd(sector.apex.y()), _mm_set1_pd(r_lo * r_lo), _mm_set1_pd(r_hi * r_hi),
        _mm_set1_pd(sector.ray_lo.x()), _mm_set1_pd(sector.ray_lo.y()), _mm_set1_pd(sector.ray_hi.x()),
        _mm_set1_pd(sector.ray_hi.y()), _mm_set1_pd(-kTol), _mm_set1_pd(lo.x()), _mm_set1_pd(lo.y()),
        _mm_set1_pd(hi.x()), _mm_set1_pd(hi.y())};
#endif
  visit_cells(sector, smin.cwiseMax(lo), smax.cwiseMin(hi), lo, hi, [&](std::uint32_t first, std::uint32_t last, bool inside) {
    if (out.size() < n + (last - first)) out.resize(std::max<std::size_t>(2 * out.size(), n + (last - first)));
    if (inside) {
      for (std::uint32_t k = first; k < last; ++k, ++n) out[n] = {cell_points_[k], cell_items_[k]};
      return false;
    }
    std::uint32_t k = first;
#ifdef __SSE2__
    // Two points at a time: the same operations as contains() and the box test, lane by lane
    // (IEEE arithmetic, no contraction), so the same truth values.
    for (; k + 1 < last; k += 2) {
      const __m128d p0 = _mm_loadu_pd(cell_points_[k].data()), p1 = _mm_loadu_pd(cell_points_[k + 1].data());
      const __m128d px = _mm_unpacklo_pd(p0, p1), py = _mm_unpackhi_pd(p0, p1);
      const __m128d qx = _mm_sub_pd(px, sse.ax), qy = _mm_sub_pd(py, sse.ay);
      const __m128d r2 = _mm_add_pd(_mm_mul_pd(qx, qx), _mm_mul_pd(qy, qy));
      const __m128d c_lo = _mm_sub_pd(_mm_mul_pd(sse.lo_x, qy), _mm_mul_pd(sse.lo_y, qx));  // cross(ray_lo, q)
      const __m128d c_hi = _mm_sub_pd(_mm_mul_pd(qx, sse.hi_y), _mm_mul_pd(qy, sse.hi_x));  // cross(q, ray_hi)
      __m128d in = _mm_and_pd(_mm_cmpge_pd(r2, sse.r2_lo), _mm_cmple_pd(r2, sse.r2_hi));
      in = _mm_and_pd(in, _mm_and_pd(_mm_cmpge_pd(c_lo, sse.neg_tol), _mm_cmpge_pd(c_hi, sse.neg_tol)));
      in = _mm_and_pd(in, _mm_and_pd(_mm_cmpge_pd(px, sse.box_lo_x), _mm_cmple_pd(px, sse.box_hi_x)));
      in = _mm_and_pd(in, _mm_and_pd(_mm_cmpge_pd(py, sse.box_lo_y), _mm_cmple_pd(py, sse.box_hi_y)));
      const int mask = _mm_movemask_pd(in);
      out[n] = {cell_points_[k], cell_items_[k]};
      n += static_cast<std::size_t>(mask & 1);
      out[n] = {cell_points_[k + 1], cell_items_[k + 1]};
      n += static_cast<std::size_t>(mask >> 1);
    }
#endif
    for (; k < last; ++k) {
      const Vec2& p = cell_points_[k];
      out[n] = {p, cell_items_[k]};
      const int in_box = int{p.x() >= lo.x()} & int{p.x() <= hi.x()} & int{p.y() >= lo.y()} & int{p.y() <= hi.y()};
      n += static_cast<std::size_t>(int{sector.contains(p)} & in_box);
    }
    return false;
  });
  out.resize(n);
}

FootholdId Terrain::find(const Vec2& p, double tol) const {
  const auto [x0, y0] = cell_of(p - Vec2::Constant(tol));
  const auto [x1, y1] = cell_of(p + Vec2::Constant(tol));
  FootholdId best = kNoFoothold;
  double best_d = tol;
  for (int cy = y0; cy <= y1; ++cy)
    for (int cx = x0; cx <= x1; ++cx) {
      const std::size_t c = static_cast<std::size_t>(cy * nx_ + cx);
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const FootholdId id = cell_items_[k];
        const double d = (points_[static_cast<std::size_t>(id)] - p).norm();
        if (d <= best_d && (best == kNoFoothold || d < best_d || id < best)) {
          best = id;
          best_d = d;
        }
      }
    }
  return best;
}

}  // namespace hexplan
