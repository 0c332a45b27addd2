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

double AnnularSector::exit_distance_inside(const Vec2& p, const Vec2& dir) const {
  const Vec2 q = p - apex;
  const double qd = q.dot(dir), qq = q.squaredNorm();
  // Position q + t dir. Outer circle: the larger root of |q + t dir| = r_max.
  double t = -qd + std::sqrt(std::max(0.0, qd * qd - qq + r_max * r_max));
  // Inner circle: entered at the smaller root when moving towards the apex.
  const double disc_in = qd * qd - qq + r_min * r_min;
  if (r_min > 0 && disc_in > 0 && qd < 0) t = std::min(t, -qd - std::sqrt(disc_in));
  // The two bounding rays through the apex (inside: cross(lo, q) >= 0, cross(q, hi) >= 0).
  const double rate_lo = cross(ray_lo, dir);
  if (rate_lo < 0) t = std::min(t, cross(ray_lo, q) / -rate_lo);
  const double rate_hi = cross(dir, ray_hi);
  if (rate_hi < 0) t = std::min(t, cross(q, ray_hi) / -rate_hi);
  return std::max(0.0, t);
}

}  // namespace hexplan
