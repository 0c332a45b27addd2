// The gait chart (paper Fig. 13) and the metrics panel of the sheet.
#include "plan/gait_chart.h"
#include "render/axes.h"
#include "render/plan_scene.h"
#include "render/views.h"

#include <algorithm>
#include <cmath>

namespace hexplan::render {

namespace {

// Paper Fig. 13's colours for the planner's leg phases (plan/gait_chart.h), as the page's
// gait chart draws them (web/js/gaitchart.js): a leg carrying the body is support (yellow),
// broken or not; a lifted broken leg is red; a healthy leg held up for want of a foothold
// is grey (not a fault of the leg: the terrain offers it no foothold).
Rgba cell_color(LegPhase p) {
  switch (p) {
    case LegPhase::Support:
    case LegPhase::BrokenSupport: return colors::gait_support;
    case LegPhase::Swing: return colors::gait_swing;
    case LegPhase::Held: return colors::gait_held;
    case LegPhase::Broken: return colors::gait_fault;
  }
  return colors::gait_fault;
}

std::vector<LegendEntry> gait_legend() {
  return {{"support", colors::gait_support, LegendMark::Box},
          {"swing", colors::gait_swing, LegendMark::Box},
          {"broken", colors::gait_fault, LegendMark::Box},
          {"held up (no foothold)", colors::gait_held, LegendMark::Box}};
}

}  // namespace

GaitLayout gait_layout(const Plan& plan, const Rect& area, const Style& st) {
  GaitLayout g;
  const int n = std::max(1, static_cast<int>(plan.states.size()) - 1);
  const double left = st.px * 2.6, top = st.px_title * 1.9, right = st.px_of(14), bottom = axes_bottom_margin(st, true);
  g.cells = area.inset(left, top, right, bottom);
  g.cell_w = g.cells.w / n;
  g.cell_h = g.cells.h / kLegs;
  return g;
}

void draw_gait_chart(Canvas& cv, const Plan& plan, int step, const Rect& area, const Style& st, const std::string& title) {
  const GaitLayout g = gait_layout(plan, area, st);
  cv.text(title, {area.x + st.px_of(8), area.y + st.px_title * 0.85}, {st.px_title, colors::ink, Align::Left, VAlign::Middle});
  draw_legend_row(cv, gait_legend(), area.right() - st.px_of(14), area.y + st.px_title * 0.85, st);
  if (g.cells.w < 2 || g.cells.h < 2) return;
  const int n = static_cast<int>(plan.states.size()) - 1;
  const TextStyle leg_style{st.px, colors::ink, Align::Right, VAlign::Middle};
  for (int leg = 0; leg < kLegs; ++leg) {
    const Rect r = g.cell(1, leg);
    const bool broken = has_leg(plan.faults.ever(), leg);  // broken at the start or mid-walk
    cv.text("L" + std::to_string(leg + 1), {g.cells.x - st.px_of(8), r.cy()},
            {leg_style.px, broken ? colors::fault : colors::ink, Align::Right, VAlign::Middle});
  }
  if (n <= 0) {
    cv.fill_rect(g.cells, rgb(245, 245, 245));
    cv.text("no transitions: the run ended at its start state", {g.cells.cx(), g.cells.cy()},
            {st.px, colors::muted, Align::Center, VAlign::Middle});
    return;
  }
  // Cells, with a white gap between them when they are wide enough to afford one.
  const double gap_x = g.cell_w >= 6 ? std::max(1.0, std::round(st.scale)) : 0;
  const double gap_y = std::max(1.0, std::round(st.scale));
  cv.fill_rect(g.cells, rgb(255, 255, 255));
  const std::vector<GaitRow> chart = gait_chart(plan);
  for (int k = 1; k <= n; ++k) {
    const GaitRow& row = chart[static_cast<std::size_t>(k - 1)];
    for (int leg = 0; leg < kLegs; ++leg) {
      const Rect r = g.cell(k, leg);
      cv.fill_rect({r.x + gap_x / 2, r.y + gap_y / 2, r.w - gap_x, r.h - gap_y}, cell_color(row[static_cast<std::size_t>(leg)]));
    }
  }
  // The step shown in the other views.
  if (step >= 1 && step <= n) {
    const Rect c = g.cell(step, 0);
    const double w = std::max(2.0, 2 * st.scale);
    cv.stroke_rect({c.x - w, g.cells.y - w, c.w + 2 * w, g.cells.h + 2 * w}, w, colors::path);
  }
  // Transition numbers under the columns.
  const double target = std::max(1.0, g.cells.w / (st.px_small * 3.2));
  const int every = std::max(1, static_cast<int>(std::lround(nice_step(0, n, static_cast<int>(target)))));
  const TextStyle num{st.px_small, colors::ink, Align::Center, VAlign::Top};
  const double tick = st.px_of(4), lw = std::max(1.0, std::round(st.scale));
  for (int k = 1; k <= n; ++k) {
    if (k != 1 && k % every != 0) continue;
    const double x = g.cell(k, 0).cx();
    cv.fill_rect({x - lw / 2, g.cells.bottom(), lw, tick}, colors::ink);
    cv.text(std::to_string(k), {x, g.cells.bottom() + tick + st.px_of(2)}, num);
  }
  cv.text("transition (step) k", {g.cells.cx(), g.cells.bottom() + axes_bottom_margin(st, true) - st.px_of(2)},
          {st.px, colors::ink, Align::Center, VAlign::Bottom});
}

void draw_metrics(Canvas& cv, const Plan& plan, int step, const Rect& area, const Style& st) {
  const PlanResult& r = plan.result;
  const StateRecord& s = plan.states[static_cast<std::size_t>(step)];
  const double goal_dist = (plan.map.goal - plan.map.start).norm();
  std::vector<std::pair<std::string, std::string>> rows = {
      {"status", std::string(status_name(r.status)) + (r.reason.empty() ? "" : " (" + r.reason + ")")},
      {"advance", fixed(r.advance, 3) + " m of " + fixed(goal_dist, 2) + " m"},
      {"steps", std::to_string(r.steps) + ", " + fixed(r.avg_step_length, 3) + " m per step"},
      {"mean margin", fixed(r.mean_margin, 3) + " m (BM_min " + fixed(plan.params.bm_min, 2) + " m)"},
      {"planning time", fixed(r.planning_time_s, 3) + " s, " + fixed(r.time_per_step_ms, 1) + " ms per step"},
      {"search", std::to_string(r.nodes) + " nodes, " + std::to_string(r.rollouts) + " rollouts"},
      {"broken legs", plan.faults.ever() ? plan.faults.describe() : std::string("none")},
      {"state " + std::to_string(step),
       "SM " + fixed(s.margin, 3) + " m, step " + fixed(s.step, 3) + " m" +
           (s.support ? ", support " + support_state_string(*s.support) : std::string())},
  };
  if (const LegMask up = legs_up(s)) rows.push_back({"legs up", leg_list(up)});
  cv.text("Metrics", {area.x + st.px_of(8), area.y + st.px_title * 0.85}, {st.px_title, colors::ink, Align::Left, VAlign::Middle});
  double key_w = 0;
  for (const auto& row : rows) key_w = std::max(key_w, text_width(row.first, st.px));
  const double line_h = st.px * 1.55;
  const double value_x = area.x + st.px_of(18) + key_w, value_w = area.right() - st.px_of(8) - value_x;
  double y = area.y + st.px_title * 1.9 + line_h / 2;
  cv.clip(area);
  for (const auto& row : rows) {
    if (y > area.bottom()) break;
    cv.text(row.first, {area.x + st.px_of(8) + key_w, y}, {st.px, colors::muted, Align::Right, VAlign::Middle});
    for (const std::string& line : wrap_text(row.second, st.px, value_w)) {
      cv.text(line, {value_x, y}, {st.px, colors::ink, Align::Left, VAlign::Middle});
      y += line_h;
    }
  }
  cv.unclip();
}

}  // namespace hexplan::render
