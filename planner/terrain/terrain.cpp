#include "terrain/terrain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace hexplan {

namespace {
std::uint64_t point_key(const Vec2& p) {
  const auto qx = static_cast<std::int64_t>(std::llround(p.x() * 1e7));
  const auto qy = static_cast<std::int64_t>(std::llround(p.y() * 1e7));
  return static_cast<std::uint64_t>(qx) * 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(qy);
}
}  // namespace

Terrain::Terrain(MapSpec spec, const std::vector<Vec2>& start_pad) : spec_(std::move(spec)) {
  expand_random(spec_);
  std::unordered_map<std::uint64_t, FootholdId> seen;
  auto add = [&](const Vec2& p) {
    const std::uint64_t key = point_key(p);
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
  for (const Shape& region : spec_.regions) {
    const auto [mn, mx] = region.bounds();
    const long i0 = std::lround(std::ceil(mn.x() / res - 1e-9)), i1 = std::lround(std::floor(mx.x() / res + 1e-9));
    const long j0 = std::lround(std::ceil(mn.y() / res - 1e-9)), j1 = std::lround(std::floor(mx.y() / res + 1e-9));
    if (i1 >= i0 && j1 >= j0 &&
        static_cast<double>(i1 - i0 + 1) * static_cast<double>(j1 - j0 + 1) > 4.0 * kMaxMapPoints)
      throw std::invalid_argument("a region spans more than " + std::to_string(4 * kMaxMapPoints) +
                                  " grid points; use a coarser resolution");
    for (long i = i0; i <= i1; ++i)
      for (long j = j0; j <= j1; ++j) {
        const Vec2 p(static_cast<double>(i) * res, static_cast<double>(j) * res);
        if (!region.contains(p, true)) continue;
        bool in_hole = false;
        for (const Shape& hole : spec_.holes) in_hole = in_hole || hole.contains(p, false);
        if (!in_hole) add(p);
      }
  }
  for (const Vec2& p : start_pad) start_pad_ids_.push_back(add(p));
  build_index();
}

std::pair<int, int> Terrain::cell_of(const Vec2& p) const {
  const int cx = std::clamp(static_cast<int>(std::floor((p.x() - origin_.x()) / cell_)), 0, nx_ - 1);
  const int cy = std::clamp(static_cast<int>(std::floor((p.y() - origin_.y()) / cell_)), 0, ny_ - 1);
  return {cx, cy};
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
