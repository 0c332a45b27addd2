// The 3-D view: the robot on the terrain at one step, seen in perspective from behind
// and to the side (like the paper's Fig. 13 screenshots).
#include "plan/gait_chart.h"
#include "render/mesh.h"
#include "render/plan_scene.h"
#include "render/style.h"
#include "render/views.h"
#include "robot/robot.h"

#include <algorithm>
#include <cmath>

namespace hexplan::render {

namespace {

constexpr double kPitDepth = 0.35;        // m, drawn depth of a hole
constexpr double kStoneHeight = 0.02;     // m, explicit footholds drawn as low stones
const Rgba kVoid3d = rgb(150, 140, 128);  // ground without footholds
const Rgba kRegion3d = rgb(222, 214, 196);
const Rgba kPit = rgb(84, 74, 66);
const Rgba kStone = rgb(96, 110, 96);
const Rgba kLeg3d = rgb(128, 136, 152);
const Rgba kJoint3d = rgb(58, 62, 72);

// Swing-trajectory colour per leg: palette entries other than the path blue and fault red.
Rgba leg_color(int leg) {
  static constexpr int kIndex[kLegs] = {1, 2, 4, 5, 6, 9};
  return series_color(kIndex[leg]);
}

Vec3 at_z(const Vec2& p, double z) { return Vec3(p.x(), p.y(), z); }

std::vector<P> as_p(const std::vector<Vec2>& pts) {
  std::vector<P> out;
  for (const Vec2& v : pts) out.push_back({v.x(), v.y()});
  return out;
}

// Knee of a two-link leg from the coxa end c to the foot f (thigh a, shank b): in the
// vertical plane through c and f, bent upwards; a straight leg when out of reach.
Vec3 knee_position(const Vec3& c, const Vec3& f, double a, double b, const Vec3& outward) {
  const Vec3 cf = f - c;
  double d = cf.norm();
  if (d < 1e-9) return c + a * Vec3::UnitZ();
  const Vec3 u = cf / d;
  Vec3 w = Vec3::UnitZ() - Vec3::UnitZ().dot(u) * u;  // up, within the leg plane
  if (w.norm() < 1e-6) w = outward - outward.dot(u) * u;
  w.normalize();
  d = std::clamp(d, std::abs(a - b) + 1e-9, a + b);
  const double cos_alpha = std::clamp((a * a + d * d - b * b) / (2 * a * d), -1.0, 1.0);
  const double alpha = std::acos(cos_alpha);
  return c + a * (std::cos(alpha) * u + std::sin(alpha) * w);
}

void draw_terrain(Picture& pic, const Plan& plan) {
  const Bounds& b = plan.map.bounds;
  const double m = 1.0;  // m of ground drawn beyond the map bounds
  const std::vector<P> ground = {{b.xmin - m, b.ymin - m}, {b.xmax + m, b.ymin - m}, {b.xmax + m, b.ymax + m}, {b.xmin - m, b.ymax + m}};
  // 1. Mark the holes' footprints in the stencil.
  {
    Batch mark;
    mark.space = Space::Camera;
    mark.stencil = Stencil::Mark;
    Mesh mesh(mark);
    for (const Shape& h : plan.map.holes) mesh.ground_polygon(as_p(shape_outline(h)), 0, rgb(0, 0, 0));
    pic.batches.push_back(std::move(mark));
  }
  // 2. The ground outside the holes: the field, regions, a 1 m grid, explicit footholds.
  Batch g;
  g.space = Space::Camera;
  g.depth = true;
  g.stencil = Stencil::Outside;
  {
    Mesh mesh(g);
    mesh.ground_polygon(ground, -0.01, kVoid3d);
    for (const Shape& r : plan.map.regions) mesh.ground_polygon(as_p(shape_outline(r)), 0, kRegion3d);
    const double lw = 0.012;
    for (double x = std::ceil(b.xmin - m); x <= b.xmax + m; x += 1)
      mesh.ground_polygon({{x - lw, b.ymin - m}, {x + lw, b.ymin - m}, {x + lw, b.ymax + m}, {x - lw, b.ymax + m}}, 0.002, rgb(120, 112, 100));
    for (double y = std::ceil(b.ymin - m); y <= b.ymax + m; y += 1)
      mesh.ground_polygon({{b.xmin - m, y - lw}, {b.xmax + m, y - lw}, {b.xmax + m, y + lw}, {b.xmin - m, y + lw}}, 0.002, rgb(120, 112, 100));
    const int sides = plan.map.points.size() > 5000 ? 6 : 10;
    for (const Vec2& p : plan.map.points)
      mesh.cylinder(at_z(p, -0.01), at_z(p, kStoneHeight), 0.035, kStone, sides);
  }
  pic.batches.push_back(std::move(g));
  // 3. The pits, seen only through the hole footprints.
  Batch pit;
  pit.space = Space::Camera;
  pit.depth = true;
  pit.stencil = Stencil::Inside;
  {
    Mesh mesh(pit);
    for (const Shape& h : plan.map.holes) {
      const std::vector<Vec2> o = shape_outline(h);
      mesh.ground_polygon(as_p(o), -kPitDepth, kPit);
      for (std::size_t i = 0; i < o.size(); ++i) {
        const Vec2 a = o[i], c = o[(i + 1) % o.size()];
        const Vec3 inward = Vec3(-(c.y() - a.y()), c.x() - a.x(), 0).normalized();  // outline is counter-clockwise
        mesh.quad(at_z(a, 0), at_z(c, 0), at_z(c, -kPitDepth), at_z(a, -kPitDepth), mix(kPit, kRegion3d, 0.35), inward);
      }
    }
  }
  pic.batches.push_back(std::move(pit));
}

// The joints of one leg at a state, world metres.
struct LegPose {
  Vec3 hip, coxa_end, knee, foot;
  bool up = false;  // up at rest: broken (red) or held up for want of a foothold (grey)
};

LegPose leg_pose(const Plan& plan, const Robot& robot, const StateRecord& s, int leg) {
  const RobotGeometry& g = plan.robot;
  LegPose p;
  p.up = has_leg(legs_up(s), leg);
  const double b = robot.hip_bearing(leg);
  p.hip = at_z(robot.to_world(s.body, s.yaw, g.body_radius * Vec2(std::cos(b), std::sin(b))), g.body_height);
  p.coxa_end = at_z(robot.to_world(s.body, s.yaw, robot.coxa_end_body(leg)), g.body_height);
  // A leg held up hangs at its virtual foothold, lifted clear of the ground.
  p.foot = at_z(s.feet[static_cast<std::size_t>(leg)], p.up ? std::max(g.swing_clearance, 0.2) + g.foot_radius : g.foot_radius);
  p.knee = knee_position(p.coxa_end, p.foot, g.thigh, g.shank, Vec3(std::cos(b + s.yaw), std::sin(b + s.yaw), 0));
  return p;
}

void draw_robot(Mesh& mesh, const Plan& plan, int step) {
  const StateRecord& s = plan.states[static_cast<std::size_t>(step)];
  const LegPaint paint = leg_paint(plan, step);
  const Robot robot(plan.robot);
  const RobotGeometry& g = plan.robot;
  const double h = g.body_height;
  // Body: a hexagonal plate through the hips, with a marker at the front (+x of the body).
  std::vector<P> plate;
  for (int leg = 0; leg < kLegs; ++leg) {
    const double a = robot.hip_bearing(leg);
    const Vec2 p = robot.to_world(s.body, s.yaw, (g.body_radius + 0.03) * Vec2(std::cos(a), std::sin(a)));
    plate.push_back({p.x(), p.y()});
  }
  mesh.prism(plate, h - 0.06, h + 0.06, colors::body, mix(colors::body, rgb(255, 255, 255), 0.25));
  mesh.sphere(at_z(robot.to_world(s.body, s.yaw, Vec2(g.body_radius * 0.55, 0)), h + 0.07), 0.06, rgb(240, 200, 0));
  for (int leg = 0; leg < kLegs; ++leg) {
    const LegPose p = leg_pose(plan, robot, s, leg);
    // as the page and the gait chart: broken red, held up for want of a foothold grey
    const auto painted = [&](Rgba working) {
      return has_leg(paint.broken, leg) ? colors::fault : has_leg(paint.held, leg) ? colors::held : working;
    };
    const Rgba mark = painted(kJoint3d), link = painted(kLeg3d);
    mesh.cylinder(p.hip, p.coxa_end, 0.035, link);    // coxa
    mesh.cylinder(p.coxa_end, p.knee, 0.032, link);   // thigh
    mesh.cylinder(p.knee, p.foot, 0.024, link);       // shank
    mesh.sphere(p.hip, 0.045, kJoint3d);
    mesh.sphere(p.coxa_end, 0.045, kJoint3d);
    mesh.sphere(p.knee, 0.04, kJoint3d);
    mesh.sphere(p.foot, std::max(0.03, g.foot_radius * 1.4), mark);
  }
}

// Swing-foot trajectories of transitions 1..step: the swing legs of the planner's gait chart
// along its swing profile (plan/gait_chart.h), drawn 12 mm above the ground. One colour
// per leg. Returns the legs that swung (a leg landing where it lifted draws nothing).
LegMask draw_trajectories(Mesh& mesh, const Plan& plan, int step, const Vec3& eye) {
  const std::vector<GaitRow> chart = gait_chart(plan);
  const SwingProfile profile = swing_profile(plan.robot.swing_clearance);
  LegMask swung_legs = 0;
  for (int k = 1; k <= step; ++k) {
    const StateRecord& a = plan.states[static_cast<std::size_t>(k - 1)];
    const StateRecord& b = plan.states[static_cast<std::size_t>(k)];
    for (int leg = 0; leg < kLegs; ++leg) {
      const Vec2 p0 = a.feet[static_cast<std::size_t>(leg)], p1 = b.feet[static_cast<std::size_t>(leg)];
      // (a state without a support state has no transition, hence no swing)
      const bool swung = b.support && chart[static_cast<std::size_t>(k - 1)][static_cast<std::size_t>(leg)] == LegPhase::Swing;
      if (!swung || (p1 - p0).norm() < 1e-6) continue;
      swung_legs |= leg_bit(leg);
      std::vector<Vec3> pts;
      for (std::size_t i = 0; i < profile.t.size(); ++i) {
        const Vec2 xy = p0 + (p1 - p0) * profile.along[i];
        pts.push_back(at_z(xy, 0.012 + profile.height[i]));
      }
      mesh.ribbon(pts, 0.018, eye, with_alpha(leg_color(leg), 230));
    }
  }
  std::vector<Vec3> path;
  for (int k = 0; k <= step; ++k) path.push_back(at_z(plan.states[static_cast<std::size_t>(k)].body, 0.015));
  mesh.ribbon(path, 0.035, eye, colors::path);
  return swung_legs;
}

}  // namespace

void draw_3d(Picture& pic, const Plan& plan, int step, const Style& st, const std::string& title) {
  const StateRecord& s = plan.states[static_cast<std::size_t>(step)];
  // Sky.
  Canvas cv(pic);
  cv.fill_rect_gradient({0, 0, static_cast<double>(pic.width), static_cast<double>(pic.height)}, rgb(196, 212, 232), rgb(238, 241, 245));
  // Camera behind the robot and to its right, looking slightly ahead of the body.
  CameraSetup cs;
  const double yaw = s.yaw, az = yaw + M_PI + 0.72, el = 0.66, dist = 5.0;
  cs.target = Vec3(s.body.x() + 0.45 * std::cos(yaw), s.body.y() + 0.45 * std::sin(yaw), 0.22);
  cs.eye = cs.target + dist * Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  cs.fovy_deg = 38;
  pic.viewport = {0, 0, static_cast<double>(pic.width), static_cast<double>(pic.height)};
  pic.camera = make_camera(cs, pic.viewport.w / pic.viewport.h);
  draw_terrain(pic, plan);
  Batch scene;
  scene.space = Space::Camera;
  scene.depth = true;
  LegMask swung = 0;
  {
    Mesh mesh(scene);
    swung = draw_trajectories(mesh, plan, step, cs.eye);
    draw_robot(mesh, plan, step);
  }
  pic.batches.push_back(std::move(scene));

  // Overlay: leg names above the knees (the highest joints, rarely hidden), title, legend.
  const Robot robot(plan.robot);
  const LegPaint paint = leg_paint(plan, step);
  for (int leg = 0; leg < kLegs; ++leg) {
    const LegPose lp = leg_pose(plan, robot, s, leg);
    const auto p = project(pic.camera, pic.viewport, lp.knee + Vec3(0, 0, 0.13));
    if (!p) continue;
    const std::string name = "L" + std::to_string(leg + 1);
    const double w = text_width(name, st.px) + st.px_of(8);
    cv.fill_rect({p->x - w / 2, p->y - st.px * 0.75, w, st.px * 1.5}, rgb(255, 255, 255, 200));
    cv.text(name, *p, {st.px, has_leg(paint.broken, leg) ? colors::fault : has_leg(paint.held, leg) ? colors::muted : colors::ink, Align::Center, VAlign::Middle});
  }
  cv.fill_rect({0, 0, static_cast<double>(pic.width), st.px_title * 1.75}, rgb(255, 255, 255, 170));
  cv.text(title, {st.px_of(10), st.px_title * 0.88}, {st.px_title, colors::ink, Align::Left, VAlign::Middle});
  std::vector<LegendEntry> legend;
  for (int leg = 0; leg < kLegs; ++leg)
    if (has_leg(swung, leg)) legend.push_back({"L" + std::to_string(leg + 1) + " swing", leg_color(leg), LegendMark::Line});
  legend.push_back({"body path", colors::path, LegendMark::Line});
  legend.push_back({"broken leg", colors::fault, LegendMark::Box});
  legend.push_back({"held up (no foothold)", colors::held, LegendMark::Box});
  draw_legend_box(cv, legend, pic.width - st.px_of(10), st.px_title * 1.75 + st.px_of(8), st);
}

}  // namespace hexplan::render
