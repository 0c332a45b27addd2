#include "io/map_codec.h"

#include <cmath>

namespace hexplan::io {

using namespace field;

namespace {

Vec2 xy(const json& j, const std::string& field, bool with_yaw = false) {
  expect_object(j, field);
  if (with_yaw) known_fields(j, field, {"x", "y", "yaw"});
  else known_fields(j, field, {"x", "y"});
  return {number(require(j, field, "x"), at(field, "x")), number(require(j, field, "y"), at(field, "y"))};
}

Shape shape_from_json(const json& j, const std::string& field) {
  expect_object(j, field);
  const std::string kind = string(require(j, field, "shape"), at(field, "shape"));
  Shape s;
  if (kind == "rect") known_fields(j, field, {"shape", "min", "max"});
  if (kind == "polygon") known_fields(j, field, {"shape", "vertices"});
  if (kind == "circle") known_fields(j, field, {"shape", "center", "radius"});
  if (kind == "rect") {
    s.kind = Shape::Kind::Rect;
    s.min = point(require(j, field, "min"), at(field, "min"));
    s.max = point(require(j, field, "max"), at(field, "max"));
    if (!(s.min.x() <= s.max.x() && s.min.y() <= s.max.y())) throw InputError(at(field, "max"), "must not be below min");
  } else if (kind == "polygon") {
    s.kind = Shape::Kind::Polygon;
    const json& v = require(j, field, "vertices");
    if (!v.is_array() || v.size() < 3 || v.size() > kMaxPolygonVertices)
      throw InputError(at(field, "vertices"), "must be an array of 3 to " + std::to_string(kMaxPolygonVertices) + " points");
    for (std::size_t i = 0; i < v.size(); ++i) s.vertices.push_back(point(v[i], at(at(field, "vertices"), i)));
  } else if (kind == "circle") {
    s.kind = Shape::Kind::Circle;
    s.center = point(require(j, field, "center"), at(field, "center"));
    s.radius = number(require(j, field, "radius"), at(field, "radius"), 0.0, kCoordinateLimit);
  } else {
    throw InputError(at(field, "shape"), "must be \"rect\", \"polygon\" or \"circle\", got \"" + kind + "\"");
  }
  return s;
}

json shape_to_json(const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::Rect: return {{"shape", "rect"}, {"min", point_json(s.min)}, {"max", point_json(s.max)}};
    case Shape::Kind::Circle: return {{"shape", "circle"}, {"center", point_json(s.center)}, {"radius", s.radius}};
    case Shape::Kind::Polygon: {
      json v = json::array();
      for (const Vec2& p : s.vertices) v.push_back(point_json(p));
      return {{"shape", "polygon"}, {"vertices", v}};
    }
  }
  return {};
}

std::vector<Shape> shapes(const json& obj, const std::string& field, const char* key) {
  std::vector<Shape> out;
  auto it = obj.find(key);
  if (it == obj.end()) return out;
  const std::string f = at(field, key);
  if (!it->is_array()) throw InputError(f, "must be an array");
  if (it->size() > kMaxShapes) throw InputError(f, "holds more than " + std::to_string(kMaxShapes) + " shapes");
  for (std::size_t i = 0; i < it->size(); ++i) out.push_back(shape_from_json((*it)[i], at(f, i)));
  return out;
}

}  // namespace

MapSpec map_from_json(const json& j, const std::string& field) {
  expect_object(j, field);
  known_fields(j, field, {"format", "name", "description", "bounds", "start", "goal", "resolution", "points", "regions",
                          "holes", "random"});
  MapSpec m;
  if (auto it = j.find("format"); it != j.end() && string(*it, at(field, "format")) != "hexplan.map/1")
    throw InputError(at(field, "format"), "must be \"hexplan.map/1\"");
  if (auto it = j.find("name"); it != j.end()) m.name = string(*it, at(field, "name"), 100);
  if (auto it = j.find("description"); it != j.end()) m.description = string(*it, at(field, "description"), 2000);
  if (auto it = j.find("bounds"); it != j.end()) {
    const std::string f = at(field, "bounds");
    expect_object(*it, f);
    known_fields(*it, f, {"xmin", "xmax", "ymin", "ymax"});
    m.bounds.xmin = number(require(*it, f, "xmin"), at(f, "xmin"));
    m.bounds.xmax = number(require(*it, f, "xmax"), at(f, "xmax"));
    m.bounds.ymin = number(require(*it, f, "ymin"), at(f, "ymin"));
    m.bounds.ymax = number(require(*it, f, "ymax"), at(f, "ymax"));
    if (!(m.bounds.xmin < m.bounds.xmax)) throw InputError(at(f, "xmax"), "must be greater than xmin");
    if (!(m.bounds.ymin < m.bounds.ymax)) throw InputError(at(f, "ymax"), "must be greater than ymin");
  }
  if (auto it = j.find("start"); it != j.end()) {
    m.start = xy(*it, at(field, "start"), true);
    m.start_yaw = optional_number(*it, at(field, "start"), "yaw", 0.0, -2 * M_PI, 2 * M_PI);
  }
  if (auto it = j.find("goal"); it != j.end()) m.goal = xy(*it, at(field, "goal"));
  if (!m.bounds.contains(m.start)) throw InputError(at(field, "start"), "lies outside the bounds");
  if (!m.bounds.contains(m.goal)) throw InputError(at(field, "goal"), "lies outside the bounds");
  if ((m.goal - m.start).norm() < 0.01) throw InputError(at(field, "goal"), "must be at least 0.01 m from the start");
  m.resolution = optional_number(j, field, "resolution", m.resolution, kMinResolution, 1.0);
  if (auto it = j.find("points"); it != j.end()) {
    const std::string f = at(field, "points");
    if (!it->is_array()) throw InputError(f, "must be an array of points [x, y]");
    if (it->size() > kMaxMapPoints) throw InputError(f, "holds more than " + std::to_string(kMaxMapPoints) + " points");
    m.points.reserve(it->size());
    for (std::size_t i = 0; i < it->size(); ++i) {
      const Vec2 p = point((*it)[i], at(f, i));
      if (!m.bounds.contains(p)) throw InputError(at(f, i), "lies outside the bounds");
      m.points.push_back(p);
    }
  }
  m.regions = shapes(j, field, "regions");
  m.holes = shapes(j, field, "holes");
  if (auto it = j.find("random"); it != j.end() && !it->is_null()) {
    const std::string f = at(field, "random");
    expect_object(*it, f);
    known_fields(*it, f, {"count", "seed"});
    RandomField r;
    r.count = static_cast<int>(integer(require(*it, f, "count"), at(f, "count"), 0, kMaxRandomCount));
    r.seed = static_cast<std::uint64_t>(integer(require(*it, f, "seed"), at(f, "seed"), 0, INT64_MAX));
    m.random = r;
  }
  // Bound the resolved size before anything is built: the region grids at this resolution.
  double grid_points = 0;
  for (const Shape& s : m.regions) {
    const auto [mn, mx] = s.bounds();
    grid_points += ((mx.x() - mn.x()) / m.resolution + 1) * ((mx.y() - mn.y()) / m.resolution + 1);
  }
  const double total = grid_points + static_cast<double>(m.points.size()) + (m.random ? m.random->count : 0);
  if (total > static_cast<double>(kMaxMapPoints))
    throw InputError(at(field, "regions"), "resolve to more than " + std::to_string(kMaxMapPoints) +
                                               " footholds at this resolution; use a coarser resolution or smaller regions");
  return m;
}

json map_to_json(const MapSpec& m) {
  json pts = json::array();
  for (const Vec2& p : m.points) pts.push_back(point_json(p));
  json regions = json::array(), holes = json::array();
  for (const Shape& s : m.regions) regions.push_back(shape_to_json(s));
  for (const Shape& s : m.holes) holes.push_back(shape_to_json(s));
  json j = {{"format", "hexplan.map/1"},
            {"name", m.name},
            {"bounds", {{"xmin", m.bounds.xmin}, {"xmax", m.bounds.xmax}, {"ymin", m.bounds.ymin}, {"ymax", m.bounds.ymax}}},
            {"start", {{"x", m.start.x()}, {"y", m.start.y()}, {"yaw", m.start_yaw}}},
            {"goal", {{"x", m.goal.x()}, {"y", m.goal.y()}}},
            {"resolution", m.resolution},
            {"points", pts},
            {"regions", regions},
            {"holes", holes}};
  if (!m.description.empty()) j["description"] = m.description;
  if (m.random) j["random"] = {{"count", m.random->count}, {"seed", m.random->seed}};
  return j;
}

}  // namespace hexplan::io
