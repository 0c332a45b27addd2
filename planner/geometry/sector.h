#pragma once
// The simplified single-leg workspace (docs/model.md §2): an annular sector in the ground plane.
#include "geometry/polygon.h"

#include <algorithm>
#include <cmath>

namespace hexplan {

// Points q with r_min <= |q - apex| <= r_max whose bearing from the apex lies within
// +-half_angle of `heading`. half_angle must be in (0, pi/2] so that the angular part is
// the intersection of two half-planes. Metres and radians, world frame.
struct AnnularSector {
  AnnularSector() = default;
  AnnularSector(const Vec2& apex_, double heading_, double r_min_, double r_max_, double half_angle_);

  Vec2 apex = Vec2::Zero();
  double heading = 0;     // rad, bearing of the sector's axis
  double r_min = 0;       // m
  double r_max = 0;       // m
  double half_angle = 0;  // rad
  Vec2 ray_lo = Vec2::UnitX(), ray_hi = Vec2::UnitX();  // unit bounding rays (derived)
  Vec2 box_lo = Vec2::Zero(), box_hi = Vec2::Zero();    // bounds relative to the apex (derived)

  // The same sector with its apex moved by d (the body translated by d).
  AnnularSector translated(const Vec2& d) const {
    AnnularSector s = *this;
    s.apex += d;
    return s;
  }

  // True when p lies in the sector, boundaries included (with tolerance tol, metres).
  bool contains(const Vec2& p, double tol = 1e-9) const {
    const Vec2 q = p - apex;
    const double r2 = q.squaredNorm();
    const double lo = std::max(0.0, r_min - tol), hi = r_max + tol;
    if (r2 < lo * lo || r2 > hi * hi) return false;
    return cross(ray_lo, q) >= -tol && cross(q, ray_hi) >= -tol;
  }

  // How far p can move along the unit vector dir, starting now, before it leaves the
  // sector: the kinematic margin when dir is minus the body's motion direction. 0 when p
  // is not in the sector (within tol).
  double exit_distance(const Vec2& p, const Vec2& dir, double tol = 1e-9) const {
    return contains(p, tol) ? exit_distance_inside(p, dir) : 0.0;
  }
  // exit_distance for a point already known to satisfy contains(p, tol) (the same number).
  double exit_distance_inside(const Vec2& p, const Vec2& dir) const {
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

  // Axis-aligned bounds of the sector: {min, max}.
  std::array<Vec2, 2> bounds() const { return {apex + box_lo, apex + box_hi}; }
};

}  // namespace hexplan
