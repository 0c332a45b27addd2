#include "render/top_view.h"

#include "geometry/polygon.h"
#include "plan/gait_chart.h"
#include "render/plan_scene.h"
#include "robot/robot.h"

#include <algorithm>
#include <cmath>

namespace hexplan::render {

namespace {

std::vector<LegendEntry> legend_entries() {
  return {{"body path", colors::path, LegendMark::Line},
          {"support polygon", colors::support_poly, LegendMark::Box},
          {"reduced polygon", colors::reduced_poly, LegendMark::Line},
          {"workspace", colors::sector, LegendMark::Band},
          {"COG", colors::cog, LegendMark::Dot},
          {"broken leg", colors::fault, LegendMark::Ring},
          {"held up (no foothold)", colors::held, LegendMark::Ring},
          {"goal", colors::goal, LegendMark::Ring}};
}

struct Extent {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  void add(const Vec2& p) {
    x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
  }
};

// The largest equal-scale frame for the plan's extent inside `avail`, centred across and
// at the top of `avail` (so that the title stays next to the map).
PlotFrame frame_for(const Plan& plan, const Rect& avail) {
  Extent e;
  const Bounds& b = plan.map.bounds;
  e.add(Vec2(b.xmin, b.ymin)), e.add(Vec2(b.xmax, b.ymax));
  e.add(plan.map.goal);
  const double reach = plan.robot.body_radius + plan.robot.coxa + plan.robot.workspace_r_max;
  for (const StateRecord& s : plan.states) {
    e.add(s.body - Vec2(reach, reach)), e.add(s.body + Vec2(reach, reach));
    for (const Vec2& f : s.feet) e.add(f);
  }
  const double pad = 0.15;  // m
  e.x0 -= pad, e.x1 += pad, e.y0 -= pad, e.y1 += pad;
  PlotFrame f;
  const double dx = e.x1 - e.x0, dy = e.y1 - e.y0;
  const double scale = std::max(1e-9, std::min(avail.w / dx, avail.h / dy));  // px per metre
  f.plot = {avail.cx() - dx * scale / 2, avail.y, dx * scale, dy * scale};
  f.x0 = e.x0, f.x1 = e.x1, f.y0 = e.y0, f.y1 = e.y1;
  return f;
}

std::vector<P> to_px(const PlotFrame& f, const std::vector<Vec2>& pts) {
  std::vector<P> out;
  out.reserve(pts.size());
  for (const Vec2& p : pts) out.push_back(f.to_px(p.x(), p.y()));
  return out;
}

std::vector<P> hull_px(const PlotFrame& f, const ConvexPolygon& hull) {
  std::vector<P> out;
  for (const Vec2& p : hull) out.push_back(f.to_px(p.x(), p.y()));
  return out;
}

// Outline of an annular sector (outer arc, then the inner arc back).
std::vector<Vec2> sector_outline(const AnnularSector& s) {
  std::vector<Vec2> out;
  const int n = 24;
  for (int i = 0; i <= n; ++i) {
    const double a = s.heading - s.half_angle + 2 * s.half_angle * i / n;
    out.push_back(s.apex + s.r_max * Vec2(std::cos(a), std::sin(a)));
  }
  for (int i = n; i >= 0; --i) {
    const double a = s.heading - s.half_angle + 2 * s.half_angle * i / n;
    out.push_back(s.apex + s.r_min * Vec2(std::cos(a), std::sin(a)));
  }
  return out;
}

void draw_terrain(Canvas& cv, const Plan& plan, const PlotFrame& f, const Style& st) {
  cv.fill_rect(f.plot, colors::void_ground);
  for (const Shape& r : plan.map.regions) cv.fill_polygon(to_px(f, shape_outline(r)), colors::region);
  for (const Shape& h : plan.map.holes) cv.fill_polygon(to_px(f, shape_outline(h)), colors::void_ground);
  const double ppm = f.plot.w / (f.x1 - f.x0);
  const Terrain terrain = plan_terrain(plan);
  // Region grid points only when they are far enough apart to read as points.
  if (!plan.map.regions.empty() && plan.map.resolution * ppm >= 4.5) {
    const double r = std::max(0.7, 0.08 * plan.map.resolution * ppm);
    for (const Vec2& p : terrain.footholds()) cv.disc(f.to_px(p.x(), p.y()), r, colors::region_dot);
  }
  const double r = std::max(1.6 * st.scale, plan.robot.foot_radius * ppm);
  for (const Vec2& p : plan.map.points) cv.disc(f.to_px(p.x(), p.y()), r, colors::foothold);
  for (FootholdId id : terrain.start_pad()) {
    const Vec2& p = terrain.foothold(id);
    cv.disc(f.to_px(p.x(), p.y()), r, colors::foothold);
  }
}

void draw_goal(Canvas& cv, const Plan& plan, const PlotFrame& f, const Style& st) {
  const P g = f.to_px(plan.map.goal.x(), plan.map.goal.y());
  const double r = st.px_of(9);
  cv.ring(g, r, 2 * st.line, colors::goal);
  cv.line({g.x - r * 0.6, g.y}, {g.x + r * 0.6, g.y}, st.line, colors::goal);
  cv.line({g.x, g.y - r * 0.6}, {g.x, g.y + r * 0.6}, st.line, colors::goal);
  const double d = r * 0.75 + st.px_of(3);
  cv.text("goal", {g.x + d, g.y + d}, {st.px_small, colors::goal, Align::Left, VAlign::Top});
}

void draw_history(Canvas& cv, const Plan& plan, const PlotFrame& f, const Style& st) {
  // Every stance's support polygon, faintly (the support feet of each transition).
  for (std::size_t k = 1; k < plan.states.size(); ++k) {
    const StateRecord& s = plan.states[k];
    if (!s.support) continue;
    const std::vector<Vec2> feet = feet_of(s, *s.support);
    const ConvexPolygon hull = convex_hull(feet.data(), static_cast<int>(feet.size()));
    if (hull.size() < 3) continue;
    const std::vector<P> px = hull_px(f, hull);
    cv.fill_convex(px, with_alpha(colors::support_poly, 14));
    cv.polyline(px, std::max(1.0, 0.7 * st.scale), with_alpha(colors::support_poly, 70), true);
  }
  std::vector<P> path;
  for (const StateRecord& s : plan.states) path.push_back(f.to_px(s.body.x(), s.body.y()));
  cv.polyline(path, 2 * st.line, colors::path);
  for (const P& p : path) cv.disc(p, 1.6 * st.line, colors::path);
}

void draw_robot(Canvas& cv, const Plan& plan, int step, const PlotFrame& f, const Style& st) {
  const Robot robot(plan.robot);
  const StateRecord& s = plan.states[static_cast<std::size_t>(step)];
  const double ppm = f.plot.w / (f.x1 - f.x0);
  const LegPaint paint = leg_paint(plan, step);
  for (int leg = 0; leg < kLegs; ++leg) {
    const std::vector<P> px = to_px(f, sector_outline(robot.workspace(leg, s.body, s.yaw)));
    cv.fill_polygon(px, with_alpha(colors::sector, 20));
    cv.polyline(px, std::max(1.0, 0.8 * st.scale), with_alpha(colors::sector, 150), true);
  }
  const std::vector<Vec2> down = feet_of(s, s.contact);
  const ConvexPolygon hull = convex_hull(down.data(), static_cast<int>(down.size()));
  if (hull.size() >= 3) {
    const std::vector<P> px = hull_px(f, hull);
    cv.fill_convex(px, with_alpha(colors::support_poly, 60));
    cv.polyline(px, 1.4 * st.line, colors::support_poly, true);
    const ConvexPolygon reduced = inward_offset(hull, plan.params.bm_min);
    if (reduced.size() >= 3) cv.dashed_polyline(hull_px(f, reduced), st.line, st.px_of(6), st.px_of(4), colors::reduced_poly, true);
  }
  std::vector<Vec2> hips;
  for (int leg = 0; leg < kLegs; ++leg) {
    const double a = robot.hip_bearing(leg);
    hips.push_back(robot.to_world(s.body, s.yaw, plan.robot.body_radius * Vec2(std::cos(a), std::sin(a))));
  }
  const ConvexPolygon body = convex_hull(hips.data(), kLegs);
  const std::vector<P> body_px = hull_px(f, body);
  cv.fill_convex(body_px, with_alpha(colors::body, 150));
  cv.polyline(body_px, st.line, colors::body, true);
  const double foot_r = std::max(3.0 * st.scale, plan.robot.foot_radius * ppm);
  for (int leg = 0; leg < kLegs; ++leg) {
    // broken: red; held up for want of a foothold: grey (as the page and the gait chart);
    // both drawn up, a hollow foot
    const bool broken = has_leg(paint.broken, leg), held = has_leg(paint.held, leg);
    const bool bad = broken || held;
    const Rgba c = broken ? colors::fault : held ? colors::held : colors::leg;
    const Vec2 ce = robot.to_world(s.body, s.yaw, robot.coxa_end_body(leg));
    const Vec2& foot = s.feet[static_cast<std::size_t>(leg)];
    const P hip = f.to_px(hips[static_cast<std::size_t>(leg)].x(), hips[static_cast<std::size_t>(leg)].y());
    const P c_px = f.to_px(ce.x(), ce.y()), foot_px = f.to_px(foot.x(), foot.y());
    cv.polyline({hip, c_px, foot_px}, 1.8 * st.line, c);
    if (bad) {
      cv.disc(foot_px, foot_r, rgb(255, 255, 255));
      cv.ring(foot_px, foot_r, 1.4 * st.line, c);
    } else {
      cv.disc(foot_px, foot_r, c);
    }
    // Leg name beyond the foot, along the hip bearing.
    const double a = robot.hip_bearing(leg) + s.yaw;
    const P label{foot_px.x + std::cos(a) * (foot_r + st.px_small * 0.9), foot_px.y - std::sin(a) * (foot_r + st.px_small * 0.9)};
    cv.text("L" + std::to_string(leg + 1), label, {st.px_small, c, Align::Center, VAlign::Middle});
  }
}

// The COG (the body centre, docs/model.md §2) on top of everything.
void draw_cog(Canvas& cv, const Plan& plan, int step, const PlotFrame& f, const Style& st) {
  const Vec2& b = plan.states[static_cast<std::size_t>(step)].body;
  const P cog = f.to_px(b.x(), b.y());
  cv.disc(cog, st.px_of(5.5), rgb(255, 255, 255));
  cv.disc(cog, st.px_of(4), colors::cog);
}

}  // namespace

TopLayout top_view_layout(const Plan& plan, const Rect& area, const Style& st) {
  TopLayout lay;
  const double title_h = st.px_title * 1.7;
  const double left = axes_left_margin(st, true), right = st.px_of(12), bottom = axes_bottom_margin(st, true);
  Rect avail = area.inset(left, title_h, right, bottom);
  lay.frame = frame_for(plan, avail);
  // Legend beside the map when the map leaves room on the right, else as a row under the title.
  Picture scratch;
  Canvas measure(scratch);
  const Rect box = draw_legend_box(measure, legend_entries(), 0, 0, st);
  const double gap = st.px_of(16);
  if (avail.w - lay.frame.plot.w >= box.w + gap) {
    lay.legend_box = true;
    const Rect map_area{avail.x, avail.y, avail.w - box.w - gap, avail.h};
    lay.frame = frame_for(plan, map_area);
    lay.legend_at = {lay.frame.plot.right() + gap + box.w, lay.frame.plot.y};
  } else {
    const double row_h = st.px_small * 1.8;
    avail = area.inset(left, title_h + row_h, right, bottom);
    lay.frame = frame_for(plan, avail);
    lay.legend_at = {area.right() - right, area.y + title_h + row_h / 2 - st.px_of(2)};
  }
  return lay;
}

void draw_top_view(Canvas& cv, const Plan& plan, int step, const Rect& area, const Style& st, const std::string& title) {
  const TopLayout lay = top_view_layout(plan, area, st);
  const PlotFrame& f = lay.frame;
  if (f.plot.w < 2 || f.plot.h < 2) return;
  cv.clip(f.plot);
  draw_terrain(cv, plan, f, st);
  draw_history(cv, plan, f, st);
  draw_robot(cv, plan, step, f, st);
  draw_goal(cv, plan, f, st);
  draw_cog(cv, plan, step, f, st);
  cv.unclip();
  AxesSpec axes;
  axes.x_label = "x (m)";
  axes.y_label = "y (m)";
  axes.grid = false;
  axes.x_ticks = std::max(2, static_cast<int>(f.plot.w / (st.px_small * 8.0)));
  axes.y_ticks = std::max(2, static_cast<int>(f.plot.h / (st.px_small * 6.0)));
  draw_frame(cv, f, axes, st);
  cv.text(title, {area.x + st.px_of(8), area.y + st.px_title * 0.85}, {st.px_title, colors::ink, Align::Left, VAlign::Middle});
  if (lay.legend_box)
    draw_legend_box(cv, legend_entries(), lay.legend_at.x, lay.legend_at.y, st);
  else
    draw_legend_row(cv, legend_entries(), lay.legend_at.x, lay.legend_at.y, st);
}

}  // namespace hexplan::render
