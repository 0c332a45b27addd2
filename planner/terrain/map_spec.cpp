#include "terrain/map_spec.h"

#include "core/random.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hexplan {

bool Shape::contains(const Vec2& p, bool closed, double tol) const {
  const double t = closed ? tol : -tol;  // closed sets grow by tol, open ones shrink
  switch (kind) {
    case Kind::Rect:
      return p.x() >= min.x() - t && p.x() <= max.x() + t && p.y() >= min.y() - t &&
             p.y() <= max.y() + t;
    case Kind::Circle:
      return (p - center).norm() <= radius + t;
    case Kind::Polygon: {
      // Boundary first (distance to edges), then even-odd crossing for the interior.
      const std::size_t n = vertices.size();
      for (std::size_t i = 0; i < n; ++i) {
        const Vec2& a = vertices[i];
        const Vec2& b = vertices[(i + 1) % n];
        const Vec2 ab = b - a;
        const double len2 = ab.squaredNorm();
        const double u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        if ((a + u * ab - p).norm() <= tol) return closed;
      }
      bool inside = false;
      for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const Vec2& a = vertices[i];
        const Vec2& b = vertices[j];
        if ((a.y() > p.y()) != (b.y() > p.y()) &&
            p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
          inside = !inside;
      }
      return inside;
    }
  }
  return false;
}

std::array<Vec2, 2> Shape::bounds() const {
  switch (kind) {
    case Kind::Rect:
      return {min, max};
    case Kind::Circle:
      return {center - Vec2::Constant(radius), center + Vec2::Constant(radius)};
    case Kind::Polygon: {
      Vec2 mn = Vec2::Constant(std::numeric_limits<double>::infinity()), mx = -mn;
      for (const Vec2& v : vertices) {
        mn = mn.cwiseMin(v);
        mx = mx.cwiseMax(v);
      }
      return {mn, mx};
    }
  }
  return {Vec2::Zero(), Vec2::Zero()};
}

std::vector<Vec2> random_field_points(const Bounds& b, int count, std::uint64_t seed) {
  Rng rng(seed);
  return random_field_points(b, count, rng);
}

std::vector<Vec2> random_field_points(const Bounds& b, int count, Rng& rng) {
  std::vector<Vec2> pts;
  pts.reserve(static_cast<std::size_t>(std::max(count, 0)));
  for (int i = 0; i < count; ++i) {
    const double x = rng.uniform(b.xmin, b.xmax);
    const double y = rng.uniform(b.ymin, b.ymax);
    pts.emplace_back(x, y);
  }
  return pts;
}

void expand_random(MapSpec& map) {
  if (!map.random) return;
  const std::vector<Vec2> pts = random_field_points(map.bounds, map.random->count, map.random->seed);
  map.points.insert(map.points.end(), pts.begin(), pts.end());
  map.random.reset();
}

}  // namespace hexplan
