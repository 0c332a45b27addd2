#include "io/json_codec.h"

#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

namespace hexplan::io {

namespace {

std::string at(const std::string& field, const std::string& key) { return field.empty() ? key : field + "." + key; }
std::string at(const std::string& field, std::size_t i) { return field + "[" + std::to_string(i) + "]"; }

const json& require(const json& obj, const std::string& field, const char* key) {
  auto it = obj.find(key);
  if (it == obj.end()) throw InputError(at(field, key), "is required");
  return *it;
}

void expect_object(const json& j, const std::string& field) {
  if (!j.is_object()) throw InputError(field, "must be an object");
}

double number(const json& j, const std::string& field, double lo = -kCoordinateLimit, double hi = kCoordinateLimit) {
  if (!j.is_number()) throw InputError(field, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw InputError(field, "must be a finite number");
  if (v < lo || v > hi) {
    std::ostringstream msg;
    msg << "must be in [" << lo << ", " << hi << "], got " << v;
    throw InputError(field, msg.str());
  }
  return v;
}

double number_or(const json& obj, const std::string& field, const char* key, double fallback, double lo, double hi) {
  auto it = obj.find(key);
  return it == obj.end() ? fallback : number(*it, at(field, key), lo, hi);
}

std::int64_t integer(const json& j, const std::string& field, std::int64_t lo, std::int64_t hi) {
  if (!j.is_number_integer() && !(j.is_number_float() && std::isfinite(j.get<double>()) &&
                                   j.get<double>() == std::floor(j.get<double>())))
    throw InputError(field, "must be a whole number");
  if (j.is_number_float() && std::abs(j.get<double>()) > 9e15) throw InputError(field, "is out of range");
  const std::int64_t v = j.is_number_unsigned()
                             ? static_cast<std::int64_t>(std::min<std::uint64_t>(j.get<std::uint64_t>(), INT64_MAX))
                             : (j.is_number_integer() ? j.get<std::int64_t>() : static_cast<std::int64_t>(j.get<double>()));
  if (v < lo || v > hi)
    throw InputError(field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
  return v;
}

std::string string(const json& j, const std::string& field, std::size_t max_len = 200) {
  if (!j.is_string()) throw InputError(field, "must be a string");
  const std::string s = j.get<std::string>();
  if (s.size() > max_len) throw InputError(field, "is longer than " + std::to_string(max_len) + " characters");
  return s;
}

// Every field name of a map object is checked: an unknown one is an error naming it (a
// typo must not silently become a default, e.g. an empty map replacing a saved one).
void known_fields(const json& obj, const std::string& field, std::initializer_list<const char*> known) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool ok = false;
    std::string list;
    for (const char* k : known) {
      ok = ok || it.key() == k;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    if (!ok) throw InputError(at(field, it.key()), "is not a known field (known: " + list + ")");
  }
}

Vec2 point(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != 2) throw InputError(field, "must be a point [x, y]");
  return {number(j[0], field + "[0]"), number(j[1], field + "[1]")};
}

Vec2 xy(const json& j, const std::string& field, bool with_yaw = false) {
  expect_object(j, field);
  if (with_yaw) known_fields(j, field, {"x", "y", "yaw"});
  else known_fields(j, field, {"x", "y"});
  return {number(require(j, field, "x"), at(field, "x")), number(require(j, field, "y"), at(field, "y"))};
}

json point_json(const Vec2& p) { return json::array({p.x(), p.y()}); }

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

json parse_json(const std::string& text, const std::string& what, int max_depth) {
  try {
    return json::parse(text, [max_depth, &what](int depth, json::parse_event_t, json&) {
      if (depth > max_depth) throw InputError(what, "is nested deeper than " + std::to_string(max_depth) + " levels");
      return true;
    });
  } catch (const InputError&) {
    throw;
  } catch (const json::exception& e) {
    std::string msg = e.what();
    const auto p = msg.find("] ");
    throw InputError(what, "is not valid JSON (" + (p == std::string::npos ? msg : msg.substr(p + 2)) + ")");
  }
}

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
    m.start_yaw = number_or(*it, at(field, "start"), "yaw", 0.0, -2 * M_PI, 2 * M_PI);
  }
  if (auto it = j.find("goal"); it != j.end()) m.goal = xy(*it, at(field, "goal"));
  if (!m.bounds.contains(m.start)) throw InputError(at(field, "start"), "lies outside the bounds");
  if (!m.bounds.contains(m.goal)) throw InputError(at(field, "goal"), "lies outside the bounds");
  if ((m.goal - m.start).norm() < 0.01) throw InputError(at(field, "goal"), "must be at least 0.01 m from the start");
  m.resolution = number_or(j, field, "resolution", m.resolution, kMinResolution, 1.0);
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

RobotGeometry robot_from_json(const json& j, const std::string& field) {
  expect_object(j, field);
  RobotGeometry g;
  if (auto it = j.find("name"); it != j.end()) g.name = string(*it, at(field, "name"), 100);
  g.body_radius = number_or(j, field, "body_radius", g.body_radius, 0.01, 10);
  g.body_height = number_or(j, field, "body_height", g.body_height, 0.01, 10);
  g.coxa = number_or(j, field, "coxa", g.coxa, 0.0, 10);
  g.thigh = number_or(j, field, "thigh", g.thigh, 0.01, 10);
  g.shank = number_or(j, field, "shank", g.shank, 0.01, 10);
  g.foot_radius = number_or(j, field, "foot_radius", g.foot_radius, 0.0, 1);
  g.workspace_r_min = number_or(j, field, "workspace_r_min", g.workspace_r_min, 0.0, 10);
  g.workspace_r_max = number_or(j, field, "workspace_r_max", g.workspace_r_max, 0.01, 10);
  g.workspace_half_angle_deg = number_or(j, field, "workspace_half_angle_deg", g.workspace_half_angle_deg, 1, 90);
  g.nominal_reach = number_or(j, field, "nominal_reach", g.nominal_reach, 0.0, 10);
  g.swing_clearance = number_or(j, field, "swing_clearance", g.swing_clearance, 0.0, 10);
  if (auto it = j.find("hip_bearing_deg"); it != j.end()) {
    const std::string f = at(field, "hip_bearing_deg");
    if (!it->is_array() || it->size() != kLegs) throw InputError(f, "must be an array of six angles (degrees)");
    for (int i = 0; i < kLegs; ++i) g.hip_bearing_deg[i] = number((*it)[static_cast<std::size_t>(i)], at(f, static_cast<std::size_t>(i)), -360, 360);
  }
  if (!(g.workspace_r_min < g.workspace_r_max)) throw InputError(at(field, "workspace_r_max"), "must exceed workspace_r_min");
  if (g.nominal_reach < g.workspace_r_min || g.nominal_reach > g.workspace_r_max)
    throw InputError(at(field, "nominal_reach"), "must lie within [workspace_r_min, workspace_r_max]");
  return g;
}

json robot_to_json(const RobotGeometry& g) {
  return {{"name", g.name},
          {"body_radius", g.body_radius},
          {"body_height", g.body_height},
          {"coxa", g.coxa},
          {"thigh", g.thigh},
          {"shank", g.shank},
          {"foot_radius", g.foot_radius},
          {"hip_bearing_deg", g.hip_bearing_deg},
          {"workspace_r_min", g.workspace_r_min},
          {"workspace_r_max", g.workspace_r_max},
          {"workspace_half_angle_deg", g.workspace_half_angle_deg},
          {"nominal_reach", g.nominal_reach},
          {"swing_clearance", g.swing_clearance}};
}

Params preset_from_text(const std::string& name, const std::string& field) {
  for (const std::string& p : preset_names())
    if (name == p) return preset_params(p);
  throw InputError(field, "unknown preset \"" + name + "\" (known: paper, extended)");
}

Params params_from_json(const json& j, Params base, const std::string& field) {
  if (j.is_null()) return base;
  expect_object(j, field);
  if (auto it = j.find("preset"); it != j.end()) base = preset_from_text(string(*it, at(field, "preset"), 40), at(field, "preset"));
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "preset") continue;
    const std::string f = at(field, it.key());
    if (!find_param(it.key())) throw InputError(f, "is not a known parameter (see GET /api/params)");
    if (!it->is_number()) throw InputError(f, "must be a number");
    const std::string err = set_param(base, it.key(), it->get<double>());
    if (!err.empty()) throw InputError(f, err);
  }
  return base;
}

json params_to_json(const Params& p) {
  json j = json::object();
  j["preset"] = p.preset;
  for (const ParamInfo& info : param_registry()) {
    const double v = info.get(p);
    if (info.integer) j[info.name] = static_cast<std::int64_t>(v);
    else j[info.name] = v;
  }
  return j;
}

json param_registry_json() {
  json arr = json::array();
  for (const ParamInfo& p : param_registry())
    arr.push_back({{"name", p.name},
                   {"default", p.default_value},
                   {"paper", p.paper_value},
                   {"min", p.min_value},
                   {"max", p.max_value},
                   {"integer", p.integer},
                   {"unit", p.unit},
                   {"methods", p.methods},
                   {"help", p.help}});
  return arr;
}

json method_registry_json() {
  json arr = json::array();
  for (const MethodInfo& m : method_registry())
    arr.push_back({{"name", m.name}, {"title", m.title}, {"search", m.search}, {"help", m.help}});
  return arr;
}

LegMask broken_from_json(const json& j, const std::string& field) {
  if (j.is_null()) return 0;
  if (!j.is_array()) throw InputError(field, "must be an array of leg numbers 1-6");
  if (j.size() > kLegs) throw InputError(field, "lists more than six legs");
  LegMask m = 0;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const auto leg = integer(j[i], at(field, i), 1, 6);
    if (has_leg(m, static_cast<int>(leg - 1))) throw InputError(at(field, i), "leg " + std::to_string(leg) + " is listed twice");
    m |= leg_bit(static_cast<int>(leg - 1));
  }
  return m;
}

LegMask broken_from_text(const std::string& text, const std::string& field) {
  LegMask m = 0;
  if (text.empty()) return 0;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.size() != 1 || item[0] < '1' || item[0] > '6')
      throw InputError(field, "leg numbers are 1-6 separated by commas, got \"" + item + "\"");
    const int leg = item[0] - '1';
    if (has_leg(m, leg)) throw InputError(field, "leg " + item + " is listed twice");
    m |= leg_bit(leg);
  }
  return m;
}

namespace {
void add_fault(FaultSchedule& f, std::int64_t leg, std::int64_t step, const std::string& field) {
  if (f.step[static_cast<std::size_t>(leg - 1)] != FaultSchedule::kNever)
    throw InputError(field, "leg " + std::to_string(leg) + " is listed twice");
  f.step[static_cast<std::size_t>(leg - 1)] = static_cast<int>(step);
}
}  // namespace

FaultSchedule faults_from_json(const json& j, const std::string& field, FaultSchedule base) {
  if (j.is_null()) return base;
  if (!j.is_array()) throw InputError(field, "must be an array of {\"leg\": 1-6, \"step\": k}");
  if (j.size() > kLegs) throw InputError(field, "lists more than six faults");
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string f = at(field, i);
    expect_object(j[i], f);
    for (auto it = j[i].begin(); it != j[i].end(); ++it)
      if (it.key() != "leg" && it.key() != "step") throw InputError(at(f, it.key()), "is not a field of a fault (leg, step)");
    const auto leg = integer(require(j[i], f, "leg"), at(f, "leg"), 1, 6);
    const auto step = j[i].contains("step") ? integer(j[i]["step"], at(f, "step"), 0, 10000) : 0;
    add_fault(base, leg, step, f);
  }
  return base;
}

FaultSchedule faults_from_text(const std::vector<std::string>& items, const std::string& field, FaultSchedule base) {
  for (const std::string& item : items) {
    const auto atpos = item.find('@');
    const std::string leg_text = item.substr(0, atpos);
    if (leg_text.size() != 1 || leg_text[0] < '1' || leg_text[0] > '6')
      throw InputError(field, "expects LEG or LEG@STEP with a leg 1-6, got \"" + item + "\"");
    long step = 0;
    if (atpos != std::string::npos) {
      const std::string st = item.substr(atpos + 1);
      char* end = nullptr;
      step = st.empty() ? -1 : std::strtol(st.c_str(), &end, 10);
      if (st.empty() || *end != '\0' || step < 0 || step > 10000)
        throw InputError(field, "expects LEG@STEP with a step 0-10000, got \"" + item + "\"");
    }
    add_fault(base, leg_text[0] - '0', step, field);
  }
  return base;
}

json faults_to_json(const FaultSchedule& faults) {
  json arr = json::array();
  for (int i = 0; i < kLegs; ++i)
    if (faults.step[i] != FaultSchedule::kNever) arr.push_back({{"leg", i + 1}, {"step", faults.step[i]}});
  return arr;
}

json broken_to_json(LegMask broken) {
  json arr = json::array();
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(broken, i)) arr.push_back(i + 1);
  return arr;
}

json state_to_json(const StateRecord& s) {
  json feet = json::array(), contact = json::array(), fault = json::array();
  for (int i = 0; i < kLegs; ++i) {
    feet.push_back(point_json(s.feet[i]));
    contact.push_back(has_leg(s.contact, i));
    fault.push_back(has_leg(s.fault, i));
  }
  json support = nullptr;
  if (s.support) {
    support = json::array();
    for (int i = 0; i < kLegs; ++i) support.push_back(has_leg(*s.support, i));
  }
  return {{"body", {s.body.x(), s.body.y(), s.yaw}}, {"feet", feet}, {"contact", contact},
          {"fault", fault}, {"support", support}, {"step", s.step}, {"margin", s.margin}};
}

json result_to_json(const PlanResult& r) {
  return {{"status", status_name(r.status)},
          {"stop", stop_code(r.stop)},
          {"reason", r.reason},
          {"reached_goal", r.reached_goal},
          {"advance", r.advance},
          {"steps", r.steps},
          {"avg_step_length", r.avg_step_length},
          {"mean_margin", r.mean_margin},
          {"planning_time_s", r.planning_time_s},
          {"time_per_step_ms", r.time_per_step_ms},
          {"nodes", r.nodes},
          {"rollouts", r.rollouts},
          {"iterations", r.iterations}};
}

json plan_to_json(const Plan& plan) {
  json states = json::array();
  for (const StateRecord& s : plan.states) states.push_back(state_to_json(s));
  return {{"format", "hexplan.plan/1"},
          {"method", method_info(plan.method).name},
          {"seed", plan.seed},
          {"params", params_to_json(plan.params)},
          {"robot", robot_to_json(plan.robot)},
          {"map", map_to_json(plan.map)},
          {"broken_legs", broken_to_json(plan.broken)},
          {"faults", faults_to_json(plan.faults)},
          {"result", result_to_json(plan.result)},
          {"states", states}};
}

namespace {
LegMask bools(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != kLegs) throw InputError(field, "must be an array of six booleans (L1..L6)");
  LegMask m = 0;
  for (int i = 0; i < kLegs; ++i) {
    const json& b = j[static_cast<std::size_t>(i)];
    if (!b.is_boolean()) throw InputError(at(field, static_cast<std::size_t>(i)), "must be true or false");
    if (b.get<bool>()) m |= leg_bit(i);
  }
  return m;
}
}  // namespace

Plan plan_from_json(const json& j) {
  expect_object(j, "plan");
  Plan p;
  if (auto it = j.find("format"); it != j.end() && string(*it, "format") != "hexplan.plan/1")
    throw InputError("format", "must be \"hexplan.plan/1\"");
  const std::string method = string(require(j, "", "method"), "method");
  const auto m = method_from_name(method);
  if (!m) throw InputError("method", "unknown method \"" + method + "\"");
  p.method = *m;
  if (auto it = j.find("seed"); it != j.end()) p.seed = static_cast<std::uint64_t>(integer(*it, "seed", 0, INT64_MAX));
  if (auto it = j.find("params"); it != j.end()) p.params = params_from_json(*it, {}, "params");
  if (auto it = j.find("robot"); it != j.end()) p.robot = robot_from_json(*it, "robot");
  p.map = map_from_json(require(j, "", "map"), "map");
  expand_random(p.map);
  if (auto it = j.find("broken_legs"); it != j.end()) p.broken = broken_from_json(*it, "broken_legs");
  if (auto it = j.find("faults"); it != j.end()) {
    p.faults = faults_from_json(*it, "faults");
    if ((p.faults.at(0) | p.broken) != p.faults.at(0))
      throw InputError("broken_legs", "lists a leg that faults does not break at step 0");
  } else {
    p.faults = FaultSchedule::from_mask(p.broken);
  }
  p.broken = p.faults.at(0);
  if (auto it = j.find("result"); it != j.end() && it->is_object()) {
    const json& r = *it;
    if (auto s = r.find("status"); s != r.end() && s->is_string()) {
      const std::string st = s->get<std::string>();
      for (PlanStatus cand : {PlanStatus::Goal, PlanStatus::Stuck, PlanStatus::Budget, PlanStatus::Cancelled, PlanStatus::Running})
        if (st == status_name(cand)) p.result.status = cand;
    }
    if (auto s = r.find("stop"); s != r.end()) {  // absent in plans written before it existed: "none"
      if (!s->is_string() || !stop_from_code(s->get<std::string>(), p.result.stop))
        throw InputError("result.stop", "must be a stop code such as \"reached_goal\" or \"time_limit\" (docs/api.md)");
    }
    if (auto s = r.find("reason"); s != r.end() && s->is_string()) p.result.reason = s->get<std::string>();
    if (auto g = r.find("reached_goal"); g != r.end()) {
      // a checked type: json::value() would throw json's own type_error for "yes" or 1
      if (!g->is_boolean()) throw InputError("result.reached_goal", "must be true or false");
      p.result.reached_goal = g->get<bool>();
    }
    p.result.advance = number_or(r, "result", "advance", 0, -1e6, 1e6);
    p.result.steps = static_cast<int>(number_or(r, "result", "steps", 0, 0, 1e9));
    p.result.avg_step_length = number_or(r, "result", "avg_step_length", 0, -1e6, 1e6);
    p.result.mean_margin = number_or(r, "result", "mean_margin", 0, -1e6, 1e6);
    p.result.planning_time_s = number_or(r, "result", "planning_time_s", 0, 0, 1e9);
    p.result.time_per_step_ms = number_or(r, "result", "time_per_step_ms", 0, 0, 1e12);
    p.result.nodes = static_cast<std::uint64_t>(number_or(r, "result", "nodes", 0, 0, 1e15));
    p.result.rollouts = static_cast<std::uint64_t>(number_or(r, "result", "rollouts", 0, 0, 1e15));
    p.result.iterations = static_cast<std::uint64_t>(number_or(r, "result", "iterations", 0, 0, 1e15));
  }
  const json& states = require(j, "", "states");
  if (!states.is_array()) throw InputError("states", "must be an array");
  for (std::size_t k = 0; k < states.size(); ++k) {
    const std::string f = at("states", k);
    const json& s = states[k];
    expect_object(s, f);
    StateRecord r;
    const json& body = require(s, f, "body");
    if (!body.is_array() || body.size() < 2 || body.size() > 3) throw InputError(at(f, "body"), "must be [x, y, yaw]");
    r.body = {number(body[0], at(f, "body") + "[0]"), number(body[1], at(f, "body") + "[1]")};
    r.yaw = body.size() == 3 ? number(body[2], at(f, "body") + "[2]", -2 * M_PI, 2 * M_PI) : 0.0;
    const json& feet = require(s, f, "feet");
    if (!feet.is_array() || feet.size() != kLegs) throw InputError(at(f, "feet"), "must hold six points (L1..L6)");
    for (int i = 0; i < kLegs; ++i) r.feet[i] = point(feet[static_cast<std::size_t>(i)], at(at(f, "feet"), static_cast<std::size_t>(i)));
    r.contact = bools(require(s, f, "contact"), at(f, "contact"));
    if (auto it = s.find("fault"); it != s.end()) r.fault = bools(*it, at(f, "fault"));
    else r.fault = static_cast<LegMask>(kAllLegs & ~r.contact);
    if (auto it = s.find("support"); it != s.end() && !it->is_null()) r.support = bools(*it, at(f, "support"));
    r.step = number_or(s, f, "step", 0, 0, kCoordinateLimit);
    r.margin = number_or(s, f, "margin", 0, -kCoordinateLimit, kCoordinateLimit);
    p.states.push_back(r);
  }
  return p;
}

json tree_to_json(const std::vector<TreeNodeRecord>& tree) {
  // Columns rather than objects: a 100,000-node tree stays a few megabytes.
  json id = json::array(), parent = json::array(), depth = json::array(), visits = json::array(),
       value = json::array(), step = json::array(), advance = json::array(), support = json::array(),
       on_plan = json::array(), x = json::array(), y = json::array();
  for (const TreeNodeRecord& n : tree) {
    id.push_back(n.id);
    parent.push_back(n.parent == 0xFFFFFFFFu ? json(nullptr) : json(n.parent));
    depth.push_back(n.depth);
    visits.push_back(n.visits);
    value.push_back(n.value);
    step.push_back(n.step);
    advance.push_back(n.advance);
    x.push_back(n.x);
    y.push_back(n.y);
    support.push_back(support_state_string(n.support));
    on_plan.push_back(n.on_plan);
  }
  return {{"id", id}, {"parent", parent}, {"depth", depth}, {"visits", visits}, {"value", value},
          {"step", step}, {"advance", advance}, {"x", x}, {"y", y}, {"support", support}, {"on_plan", on_plan}};
}

std::vector<TreeNodeRecord> tree_from_json(const json& j, const std::string& field) {
  expect_object(j, field);
  const json& id = require(j, field, "id");
  if (!id.is_array()) throw InputError(at(field, "id"), "must be an array");
  const std::size_t n = id.size();
  auto column = [&](const char* key) -> const json& {
    const json& c = require(j, field, key);
    if (!c.is_array() || c.size() != n) throw InputError(at(field, key), "must be an array as long as id");
    return c;
  };
  const json &parent = column("parent"), &depth = column("depth"), &visits = column("visits"),
             &value = column("value"), &step = column("step"), &advance = column("advance"),
             &on_plan = column("on_plan");
  std::vector<TreeNodeRecord> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    TreeNodeRecord& r = out[i];
    r.id = static_cast<std::uint32_t>(integer(id[i], at(at(field, "id"), i), 0, UINT32_MAX - 1));
    r.parent = parent[i].is_null() ? 0xFFFFFFFFu
                                   : static_cast<std::uint32_t>(integer(parent[i], at(at(field, "parent"), i), 0, UINT32_MAX - 1));
    r.depth = static_cast<std::uint32_t>(integer(depth[i], at(at(field, "depth"), i), 0, UINT32_MAX - 1));
    r.visits = static_cast<std::uint32_t>(integer(visits[i], at(at(field, "visits"), i), 0, UINT32_MAX - 1));
    r.value = number(value[i], at(at(field, "value"), i), -1e9, 1e9);
    r.step = number(step[i], at(at(field, "step"), i));
    r.advance = number(advance[i], at(at(field, "advance"), i));
    r.on_plan = on_plan[i].is_boolean() && on_plan[i].get<bool>();
    if (auto it = j.find("x"); it != j.end() && it->is_array() && it->size() == n) r.x = number((*it)[i], at(at(field, "x"), i));
    if (auto it = j.find("y"); it != j.end() && it->is_array() && it->size() == n) r.y = number((*it)[i], at(at(field, "y"), i));
    if (auto it = j.find("support"); it != j.end() && it->is_array() && it->size() == n && (*it)[i].is_string()) {
      const std::string s = (*it)[i].get<std::string>();
      for (int leg = 0; leg < kLegs && leg < static_cast<int>(s.size()); ++leg)
        if (s[static_cast<std::size_t>(leg)] == '1') r.support |= leg_bit(leg);
    }
  }
  return out;
}

}  // namespace hexplan::io
