#pragma once
// The resolved terrain: every place a foot may land, as one indexed list of points, with a
// uniform-grid spatial index for workspace-sector queries (docs/model.md §3).
#include "geometry/sector.h"
#include "terrain/map_spec.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace hexplan {

using FootholdId = std::int32_t;
constexpr FootholdId kNoFoothold = -1;  // a leg held up

// The most shape tests resolving a map's regions and holes may take (rows of each shape
// times its edges, plus the grid points within each shape's bounds): about a second of
// work. A map past it is refused (std::invalid_argument naming the limit).
constexpr double kMaxTerrainWork = 5e7;

class Terrain {
public:
  // Resolves the map: explicit points, then the region grid points (multiples of the
  // resolution inside a region and in no hole), then the start pad; coincident points
  // (closer than 1e-7 m) are kept once. Throws std::invalid_argument when the resolved map
  // exceeds kMaxMapPoints or its regions and holes exceed kMaxTerrainWork. Holes and
  // polygon regions are tested row by row of the grid (O(log edges) per point).
  Terrain(MapSpec spec, const std::vector<Vec2>& start_pad);

  const MapSpec& spec() const { return spec_; }
  const std::vector<Vec2>& footholds() const { return points_; }
  const Vec2& foothold(FootholdId id) const { return points_[static_cast<std::size_t>(id)]; }
  std::size_t size() const { return points_.size(); }
  // Index of the start-pad point of each leg (the six nominal start footholds).
  const std::vector<FootholdId>& start_pad() const { return start_pad_ids_; }

  // The footholds inside the sector, appended to `out` in ascending id order.
  void query(const AnnularSector& sector, std::vector<FootholdId>& out) const;
  // The same footholds, each passed to visit(id, point) once, in no particular order (no
  // sort, no buffer): for callers whose result does not depend on the order.
  template <class Visit>
  void for_each_in(const AnnularSector& sector, Visit&& visit) const {
    visit_until(sector, [&](FootholdId id, const Vec2& p) {
      visit(id, p);
      return false;
    });
  }
  // A foothold and its id, as collect_in lists them.
  struct Hit {
    Hit() {}  // left uninitialised: collect_in sizes its output ahead and writes each element
    Hit(const Vec2& p_, FootholdId id_) : p(p_), id(id_) {}
    Vec2 p;
    FootholdId id;
  };
  // The footholds inside the sector (contains(), as for_each_in) that also lie in the box
  // [lo, hi] (closed; pass infinite bounds for the whole sector), into `out` in cell order.
  // The same set as for_each_in with a filter, without a branch per point: for land().
  void collect_in(const AnnularSector& sector, const Vec2& lo, const Vec2& hi, std::vector<Hit>& out) const;
  // Whether some foothold inside the sector passes accept(id, point); stops at the first.
  template <class Accept>
  bool any_in(const AnnularSector& sector, Accept&& accept) const {
    return visit_until(sector, accept);
  }
  // The foothold nearest p within tol (m), or kNoFoothold.
  FootholdId find(const Vec2& p, double tol) const;

private:
  // Passes each foothold inside the sector to stop(id, point), in cell order, until it
  // returns true; returns whether it did.
  template <class Stop>
  bool visit_until(const AnnularSector& sector, Stop&& stop) const {
    const auto [mn, mx] = sector.bounds();
    const Vec2 far = Vec2::Constant(std::numeric_limits<double>::infinity());
    return visit_cells(sector, mn, mx, -far, far, [&](std::uint32_t first, std::uint32_t last, bool inside) {
      for (std::uint32_t k = first; k < last; ++k) {
        const Vec2& p = cell_points_[k];
        if ((inside || sector.contains(p)) && stop(cell_items_[k], p)) return true;
      }
      return false;
    });
  }
  // The grid walk behind visit_until and collect_in: calls cell(first, last, inside) for
  // the points [first, last) of cell_points_ of each grid cell that meets [mn, mx] and
  // holds any, row by row, until it returns true; returns whether it did. The cell tests
  // pay for themselves only on cells of many points (kCellTestsFrom): such a cell wholly
  // outside the sector is skipped, and `inside` says that its box lies wholly inside the
  // sector and the box [in_lo, in_hi] (no test per point needed).
  template <class Cell>
  bool visit_cells(const AnnularSector& sector, const Vec2& mn, const Vec2& mx, const Vec2& in_lo, const Vec2& in_hi,
                   Cell&& cell) const {
    if (!(mn.x() <= mx.x() && mn.y() <= mx.y())) return false;  // an empty window
    const auto [x0, y0] = cell_of(mn);
    const auto [x1, y1] = cell_of(mx);
    for (int cy = y0; cy <= y1; ++cy) {
      const std::size_t row = static_cast<std::size_t>(cy) * static_cast<std::size_t>(nx_);
      for (int cx = x0; cx <= x1; ++cx) {
        const std::size_t c = row + static_cast<std::size_t>(cx);
        const std::uint32_t first = cell_start_[c], last = cell_start_[c + 1];
        if (first == last) continue;
        bool inside = false;
        if (last - first >= kCellTestsFrom) {
          const Vec2 box_lo = cell_lo(cx, cy), box_hi = cell_hi(cx, cy);
          if (cell_outside(sector, box_lo, box_hi)) continue;
          inside = (box_lo.array() >= in_lo.array()).all() && (box_hi.array() <= in_hi.array()).all() &&
                   sector.contains_box(box_lo, box_hi);  // (the cheap test first: a window's box seldom holds a cell)
        }
        if (cell(first, last, inside)) return true;
      }
    }
    return false;
  }
  // The fewest points a cell needs for visit_cells' cell tests. Below it they cost more than
  // they save: with cells of 4 points and more tested, bricks took about 10% more CPU in all
  // (branches that are hard to predict, against points tested two at a time). 32 keeps
  // them for maps denser than 0.05 m (25 points to a full cell).
  static constexpr std::uint32_t kCellTestsFrom = 32;
  void build_index();
  // True only when no point of a cell can pass sector.contains (default tolerance): its box
  // [box_lo, box_hi] (cell_lo, cell_hi: widened against rounding in cell_of) lies beyond
  // the outer circle, inside the inner one, or wholly outside one of the bounding rays. A
  // cheap skip that never drops a point contains() would keep.
  static bool cell_outside(const AnnularSector& sector, const Vec2& box_lo, const Vec2& box_hi) {
    constexpr double kWiden = kCellWiden, kTol = 1e-9;  // m
    const double x0 = box_lo.x() - sector.apex.x(), x1 = box_hi.x() - sector.apex.x();
    const double y0 = box_lo.y() - sector.apex.y(), y1 = box_hi.y() - sector.apex.y();
    const double nx = x0 > 0 ? x0 : (x1 < 0 ? -x1 : 0.0), ny = y0 > 0 ? y0 : (y1 < 0 ? -y1 : 0.0);
    const double out = sector.r_max + kTol + kWiden;
    if (nx * nx + ny * ny > out * out) return true;  // beyond the outer circle
    const double fx = std::max(-x0, x1), fy = std::max(-y0, y1);
    const double in = sector.r_min - kTol - kWiden;
    if (in > 0 && fx * fx + fy * fy < in * in) return true;  // inside the inner circle
    const double lim = -kTol - kWiden;
    const Vec2 &lo = sector.ray_lo, &hi = sector.ray_hi;
    auto right_of_lo = [&](double x, double y) { return lo.x() * y - lo.y() * x < lim; };
    auto left_of_hi = [&](double x, double y) { return x * hi.y() - y * hi.x() < lim; };
    if (right_of_lo(x0, y0) && right_of_lo(x1, y0) && right_of_lo(x0, y1) && right_of_lo(x1, y1)) return true;
    return left_of_hi(x0, y0) && left_of_hi(x1, y0) && left_of_hi(x0, y1) && left_of_hi(x1, y1);
  }
  // Cell (cx, cy)'s box widened by 1e-6 m: every point filed in it lies inside, whatever
  // the rounding in cell_of (as cell_outside assumes).
  static constexpr double kCellWiden = 1e-6;  // m
  Vec2 cell_lo(int cx, int cy) const {
    return {origin_.x() + cx * cell_ - kCellWiden, origin_.y() + cy * cell_ - kCellWiden};
  }
  Vec2 cell_hi(int cx, int cy) const {
    return {origin_.x() + (cx + 1) * cell_ + kCellWiden, origin_.y() + (cy + 1) * cell_ + kCellWiden};
  }
  std::pair<int, int> cell_of(const Vec2& p) const {
    const int cx = std::clamp(static_cast<int>(std::floor((p.x() - origin_.x()) / cell_)), 0, nx_ - 1);
    const int cy = std::clamp(static_cast<int>(std::floor((p.y() - origin_.y()) / cell_)), 0, ny_ - 1);
    return {cx, cy};
  }

  MapSpec spec_;
  std::vector<Vec2> points_;
  std::vector<FootholdId> start_pad_ids_;
  // Grid index: CSR layout, cells row-major over the points' bounding box.
  double cell_ = 0.25;  // m
  Vec2 origin_ = Vec2::Zero();
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> cell_start_;
  std::vector<FootholdId> cell_items_;
  std::vector<Vec2> cell_points_;  // the points of cell_items_, in the same order (no indirection)
};

}  // namespace hexplan
