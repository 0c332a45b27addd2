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
    // (Non-short-circuit: one test without branches, the same truth value.)
    const double c_lo = cross(ray_lo, q), c_hi = cross(q, ray_hi);
    return (int{r2 >= lo * lo} & int{r2 <= hi * hi} & int{c_lo >= -tol} & int{c_hi >= -tol}) != 0;
  }

  // True only when every point of the axis-aligned box [lo, hi] passes contains(p) (whose
  // default tolerance absorbs the rounding): the box's farthest corner within r_max, its
  // nearest point beyond r_min and every corner on the inner side of both rays (the box,
  // the disc and each half-plane being convex). Conservative: false may be a box inside.
  bool contains_box(const Vec2& lo, const Vec2& hi) const {
    const Vec2 a = lo - apex, b = hi - apex;
    const double fx = std::max(-a.x(), b.x()), fy = std::max(-a.y(), b.y());
    if (fx * fx + fy * fy > r_max * r_max) return false;
    if (r_min > 0) {
      const double nx = a.x() > 0 ? a.x() : (b.x() < 0 ? -b.x() : 0.0);
      const double ny = a.y() > 0 ? a.y() : (b.y() < 0 ? -b.y() : 0.0);
      if (nx * nx + ny * ny < r_min * r_min) return false;
    }
    const Vec2 corners[4] = {a, b, Vec2(a.x(), b.y()), Vec2(b.x(), a.y())};
    for (const Vec2& q : corners)
      if (cross(ray_lo, q) < 0 || cross(q, ray_hi) < 0) return false;
    return true;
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

  // The support function: max over the sector of u.p, for a unit vector u (m). With
  // p = apex + r (cos t, sin t), u.p = u.apex + r cos(t - angle of u); the cosine's maximum
  // over the sector's bearings is 1 when u lies within them, else its value at a ray; a
  // positive maximum is taken at r_max, a negative one at r_min.
  double support(const Vec2& u) const {
    const Vec2 axis(std::cos(heading), std::sin(heading));
    const double m = u.dot(axis) >= std::cos(half_angle) ? 1.0 : std::max(u.dot(ray_lo), u.dot(ray_hi));
    return u.dot(apex) + (m >= 0 ? r_max : r_min) * m;
  }

  // Axis-aligned bounds of the sector: {min, max}.
  std::array<Vec2, 2> bounds() const { return {apex + box_lo, apex + box_hi}; }
};

// True only when no point lies within `margin` (m) of both sectors: some direction u (the
// normals of their rays, or one of 64 evenly spaced) separates them, a.support(u) + margin
// < -b.support(-u) or the same with a and b exchanged. Conservative: false may be disjoint.
inline bool sectors_disjoint(const AnnularSector& a, const AnnularSector& b, double margin) {
  auto separates = [&](const Vec2& u) {
    return a.support(u) + margin < -b.support(-u) || b.support(u) + margin < -a.support(-u);
  };
  for (const AnnularSector* s : {&a, &b})
    for (const Vec2& r : {s->ray_lo, s->ray_hi})
      if (separates(Vec2(-r.y(), r.x()))) return true;
  constexpr int kDirections = 64;
  for (int k = 0; k < kDirections; ++k) {
    const double t = 2 * M_PI * k / kDirections;
    if (separates(Vec2(std::cos(t), std::sin(t)))) return true;
  }
  return false;
}

}  // namespace hexplan
