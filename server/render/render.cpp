#include "render/render.h"

#include "io/json_codec.h"
#include "render/gl_raster.h"
#include "render/image.h"
#include "render/plan_scene.h"
#include "render/top_view.h"
#include "render/views.h"

namespace hexplan::render {

namespace {

std::string step_text(const Plan& plan, int k) {
  return "step " + std::to_string(k) + " of " + std::to_string(static_cast<int>(plan.states.size()) - 1);
}

// Sheet: a title band, the top view across the full width, and below it the gait chart
// (left) beside the metrics (right).
void draw_sheet(Canvas& cv, const Plan& plan, int k, const Style& st) {
  const double W = cv.width(), H = cv.height();
  const int big = static_cast<int>(std::lround(st.px_title * 1.4));
  const double band = big * 1.6 + st.px * 1.5;
  cv.fill_rect({0, 0, W, band}, rgb(243, 245, 248));
  cv.fill_rect({0, band - std::max(1.0, st.scale), W, std::max(1.0, st.scale)}, colors::grid);
  const double text_w = W - st.px_of(24);
  cv.text(ellipsize(plan_title(plan), big, text_w), {st.px_of(12), big * 1.05}, {big, colors::ink, Align::Left, VAlign::Middle});
  const PlanResult& r = plan.result;
  const std::string summary = std::string(status_name(r.status)) + ": advance " + fixed(r.advance, 2) + " m in " +
                              std::to_string(r.steps) + " steps" + (r.reason.empty() ? "" : " \u2014 " + r.reason);
  cv.text(ellipsize(summary, st.px, text_w), {st.px_of(12), big * 1.6 + st.px * 0.55}, {st.px, colors::muted, Align::Left, VAlign::Middle});
  const double rest = H - band;
  const Rect top{0, band, W, rest * 0.62};
  draw_top_view(cv, plan, k, top, st, "Top view, " + step_text(plan, k));
  const Rect bottom{0, top.bottom(), W, H - top.bottom()};
  const double split = std::round(W * 0.63);
  draw_gait_chart(cv, plan, k, {0, bottom.y, split, bottom.h}, st, "Gait chart");
  cv.fill_rect({split, bottom.y + st.px_of(8), std::max(1.0, st.scale), bottom.h - st.px_of(16)}, colors::grid);
  draw_metrics(cv, plan, k, {split + st.px_of(6), bottom.y, W - split - st.px_of(6), bottom.h}, st);
}

}  // namespace

std::string render_plan_png(const Plan& plan, const std::vector<TreeNodeRecord>* tree, View view, int step, int width,
                            int height) {
  check_size(width, height);
  const int k = resolve_step(plan, step);
  if (view == View::Tree && (!tree || tree->empty()))
    throw io::InputError("tree", "the plan carries no search tree: plan with `hexplan plan --tree` (search methods only)");
  Picture pic;
  pic.width = width;
  pic.height = height;
  pic.background = colors::background;
  const Style st = Style::for_size(width, height);
  Canvas cv(pic);
  const Rect all{0, 0, static_cast<double>(width), static_cast<double>(height)};
  const std::string title = plan_title(plan);
  switch (view) {
    case View::Top:
      draw_top_view(cv, plan, k, all, st, title + " \u2014 " + step_text(plan, k));
      break;
    case View::ThreeD:
      draw_3d(pic, plan, k, st, title + " \u2014 " + step_text(plan, k));
      break;
    case View::Gait:
      draw_gait_chart(cv, plan, k, all, st, title + " \u2014 gait chart");
      break;
    case View::Tree:
      draw_tree(cv, *tree, all, st, title + " \u2014 search tree");
      break;
    case View::Sheet:
      draw_sheet(cv, plan, k, st);
      break;
  }
  return encode_png(rasterize(pic));
}

}  // namespace hexplan::render
