#pragma once
// A terrain as authored (docs/model.md §3): explicit foothold points plus regions minus holes.
// This is the plain value the application's map codec fills; Terrain resolves it.
#include "core/random.h"
#include "geometry/polygon.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hexplan {

// A region or hole outline. Regions are closed sets, holes open.
struct Shape {
  enum class Kind { Rect, Polygon, Circle };
  Kind kind = Kind::Rect;
  Vec2 min = Vec2::Zero(), max = Vec2::Zero();  // Rect corners, m
  std::vector<Vec2> vertices;                    // Polygon outline (any orientation), m
  Vec2 center = Vec2::Zero();                    // Circle centre, m
  double radius = 0;                             // Circle radius, m

  // Closed: boundary included (with tolerance tol, m); open: boundary excluded.
  bool contains(const Vec2& p, bool closed, double tol = 1e-9) const;
  // Axis-aligned bounds {min, max}.
  std::array<Vec2, 2> bounds() const;
};

struct Bounds {
  double xmin = -2, xmax = 10.5, ymin = -2.5, ymax = 2.5;  // m
  bool contains(const Vec2& p) const {
    return p.x() >= xmin && p.x() <= xmax && p.y() >= ymin && p.y() <= ymax;
  }
};

struct RandomField {
  int count = 300;         // points drawn uniformly in the bounds
  std::uint64_t seed = 1;  // generator seed
};

struct MapSpec {
  std::string name = "unnamed";
  std::string description;
  Bounds bounds;
  Vec2 start = Vec2::Zero();
  double start_yaw = 0;      // rad
  Vec2 goal = Vec2(8, 0);
  double resolution = 0.05;  // m, grid of region candidate points
  std::vector<Vec2> points;  // explicit footholds, m
  std::vector<Shape> regions;
  std::vector<Shape> holes;
  std::optional<RandomField> random;  // expanded into points by expand_random()
};

// Limits that keep a map's resolved size bounded (documented in the README).
constexpr std::size_t kMaxMapPoints = 200000;
constexpr double kMinResolution = 0.01;  // m

// The paper's random field: `count` points uniform in the bounds, from `seed`.
std::vector<Vec2> random_field_points(const Bounds& bounds, int count, std::uint64_t seed);
// The same from a generator the caller holds (x then y for each point, as above).
std::vector<Vec2> random_field_points(const Bounds& bounds, int count, Rng& rng);

// Replace `random` by the points it describes (appended to `points`).
void expand_random(MapSpec& map);

}  // namespace hexplan
