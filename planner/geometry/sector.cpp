#include "geometry/sector.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hexplan {

namespace {
Vec2 unit(double angle) { return {std::cos(angle), std::sin(angle)}; }
}  // namespace

AnnularSector::AnnularSector(const Vec2& apex_, double heading_, double r_min_, double r_max_,
                             double half_angle_)
    : apex(apex_), heading(heading_), r_min(r_min_), r_max(r_max_), half_angle(half_angle_),
      ray_lo(unit(heading_ - half_angle_)), ray_hi(unit(heading_ + half_angle_)) {
  Vec2 mn = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 mx = -mn;
  auto add = [&](const Vec2& v) {
    mn = mn.cwiseMin(v);
    mx = mx.cwiseMax(v);
  };
  for (double a : {heading - half_angle, heading + half_angle}) {
    add(r_min * unit(a));
    add(r_max * unit(a));
  }
  // Axis directions inside the angular range reach the outer arc's extremes.
  for (int k = -4; k <= 4; ++k) {
    const double a = k * M_PI / 2;
    if (std::abs(std::remainder(a - heading, 2 * M_PI)) <= half_angle) add(r_max * unit(a));
  }
  box_lo = mn;
  box_hi = mx;
}

}  // namespace hexplan
