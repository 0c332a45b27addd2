#include "render/chart.h"

#include "io/json_codec.h"
#include "render/gl_raster.h"
#include "render/image.h"
#include "render/render.h"

#include <algorithm>
#include <cmath>

namespace hexplan::render {

namespace {

std::string series_field(std::size_t i, const ChartSeries& s) {
  return "series[" + std::to_string(i) + "] (\"" + s.name + "\")";
}

void check_series(const std::vector<ChartSeries>& series, std::size_t points, bool need_x) {
  for (std::size_t i = 0; i < series.size(); ++i) {
    const ChartSeries& s = series[i];
    const std::size_t n = points ? points : s.y.size();
    if (s.y.size() != n)
      throw io::InputError(series_field(i, s), "has " + std::to_string(s.y.size()) + " values for " + std::to_string(n) + " groups");
    if (need_x && s.x.size() != n) throw io::InputError(series_field(i, s), "x and y must be equally long");
    if (!s.lo.empty() && s.lo.size() != n) throw io::InputError(series_field(i, s), "lo must be empty or as long as y");
    if (!s.hi.empty() && s.hi.size() != n) throw io::InputError(series_field(i, s), "hi must be empty or as long as y");
  }
}

Rgba color_of(const ChartSeries& s, std::size_t i) { return series_color(s.color >= 0 ? s.color : static_cast<int>(i)); }

struct Range {
  double lo = 1e300, hi = -1e300;
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
  // Padded by 5% (or +-1 when flat) so nothing sits on the frame.
  void pad() {
    if (empty()) lo = 0, hi = 1;
    const double d = hi - lo;
    if (d < 1e-12) {
      lo -= 1, hi += 1;
      return;
    }
    lo -= 0.05 * d, hi += 0.05 * d;
  }
};

// Plot rectangle inside the area: title above, numbers and labels left and below, the
// legend to the right.
Rect plot_rect(Canvas& cv, const std::vector<ChartSeries>& series, const Rect& area, const Style& st, bool x_label,
               bool y_label, double* legend_right) {
  std::vector<LegendEntry> entries;
  for (const auto& s : series) entries.push_back({s.name, rgb(0, 0, 0), LegendMark::Line});
  Picture scratch;
  Canvas measure(scratch);
  const double legend_w = series.empty() ? 0 : draw_legend_box(measure, entries, 0, 0, st).w + st.px_of(16);
  (void)cv;
  *legend_right = area.right() - st.px_of(10);
  return area.inset(axes_left_margin(st, y_label), st.px_title * 2.2, st.px_of(12) + legend_w, axes_bottom_margin(st, x_label));
}

void draw_title_and_legend(Canvas& cv, const std::string& title, const std::vector<ChartSeries>& series, const Rect& area,
                           const Rect& plot, double legend_right, const Style& st, LegendMark mark) {
  cv.text(title, {area.x + st.px_of(10), area.y + st.px_title * 1.0}, {st.px_title, colors::ink, Align::Left, VAlign::Middle});
  std::vector<LegendEntry> entries;
  for (std::size_t i = 0; i < series.size(); ++i) entries.push_back({series[i].name, color_of(series[i], i), mark});
  if (!entries.empty()) draw_legend_box(cv, entries, legend_right, plot.y, st);
}

void no_data(Canvas& cv, const Rect& plot, const Style& st) {
  cv.text("no data", {plot.cx(), plot.cy()}, {st.px, colors::muted, Align::Center, VAlign::Middle});
}

}  // namespace

void draw_line_chart(Canvas& cv, const LineChart& c, const Rect& area, const Style& st) {
  check_series(c.series, 0, true);
  double legend_right = 0;
  PlotFrame f;
  f.plot = plot_rect(cv, c.series, area, st, !c.x_label.empty(), !c.y_label.empty(), &legend_right);
  Range xr, yr;
  for (const auto& s : c.series)
    for (std::size_t j = 0; j < s.y.size(); ++j) {
      if (!std::isfinite(s.x[j]) || !std::isfinite(s.y[j])) continue;
      xr.add(s.x[j]), yr.add(s.y[j]);
      if (!s.lo.empty()) yr.add(s.lo[j]);
      if (!s.hi.empty()) yr.add(s.hi[j]);
    }
  const bool empty = xr.empty();
  if (xr.empty()) xr.lo = 0, xr.hi = 1;
  if (xr.hi - xr.lo < 1e-12) xr.lo -= 1, xr.hi += 1;
  yr.pad();
  f.x0 = xr.lo, f.x1 = xr.hi, f.y0 = yr.lo, f.y1 = yr.hi;
  if (f.plot.w < 2 || f.plot.h < 2) return;
  AxesSpec axes;
  axes.x_label = c.x_label, axes.y_label = c.y_label;
  axes.x_ticks = std::max(2, static_cast<int>(f.plot.w / (st.px_small * 7.0)));
  axes.y_ticks = std::max(2, static_cast<int>(f.plot.h / (st.px_small * 4.5)));
  draw_grid(cv, f, axes, st);
  cv.clip(f.plot.inset(-st.px_of(6)));
  for (std::size_t i = 0; i < c.series.size(); ++i) {
    const ChartSeries& s = c.series[i];
    const Rgba col = color_of(s, i);
    // Error band or bars.
    if (!s.lo.empty() && !s.hi.empty()) {
      std::vector<P> upper, lower;
      for (std::size_t j = 0; j < s.y.size(); ++j) {
        if (!std::isfinite(s.x[j]) || !std::isfinite(s.lo[j]) || !std::isfinite(s.hi[j])) continue;
        upper.push_back(f.to_px(s.x[j], s.hi[j]));
        lower.push_back(f.to_px(s.x[j], s.lo[j]));
      }
      if (c.bands) {
        for (std::size_t j = 0; j + 1 < upper.size(); ++j)
          cv.fill_convex({upper[j], upper[j + 1], lower[j + 1], lower[j]}, with_alpha(col, 48));
      } else {
        for (std::size_t j = 0; j < upper.size(); ++j) {
          const double cap = st.px_of(4);
          cv.line(upper[j], lower[j], st.line, col);
          cv.line({upper[j].x - cap, upper[j].y}, {upper[j].x + cap, upper[j].y}, st.line, col);
          cv.line({lower[j].x - cap, lower[j].y}, {lower[j].x + cap, lower[j].y}, st.line, col);
        }
      }
    }
    // The line, broken at non-finite points.
    std::vector<P> run;
    auto flush = [&]() {
      if (run.size() >= 2) cv.polyline(run, 1.4 * st.line, col);
      run.clear();
    };
    for (std::size_t j = 0; j < s.y.size(); ++j) {
      if (!std::isfinite(s.x[j]) || !std::isfinite(s.y[j])) {
        flush();
        continue;
      }
      run.push_back(f.to_px(s.x[j], s.y[j]));
    }
    flush();
    if (c.markers)
      for (std::size_t j = 0; j < s.y.size(); ++j)
        if (std::isfinite(s.x[j]) && std::isfinite(s.y[j])) cv.disc(f.to_px(s.x[j], s.y[j]), st.px_of(3.2), col);
  }
  cv.unclip();
  draw_frame(cv, f, axes, st);
  if (empty) no_data(cv, f.plot, st);
  draw_title_and_legend(cv, c.title, c.series, area, f.plot, legend_right, st, LegendMark::Line);
}

void draw_bar_chart(Canvas& cv, const BarChart& c, const Rect& area, const Style& st) {
  check_series(c.series, c.groups.size(), false);
  double legend_right = 0;
  PlotFrame f;
  f.plot = plot_rect(cv, c.series, area, st, !c.x_label.empty(), !c.y_label.empty(), &legend_right);
  f.plot.h = std::max(0.0, f.plot.h - st.px_small * 0.2);
  Range yr;
  yr.add(0);  // bars grow from zero
  bool any = false;
  for (const auto& s : c.series)
    for (std::size_t j = 0; j < s.y.size(); ++j) {
      any = any || std::isfinite(s.y[j]);
      yr.add(s.y[j]);
      if (!s.lo.empty()) yr.add(s.lo[j]);
      if (!s.hi.empty()) yr.add(s.hi[j]);
    }
  if (yr.hi - yr.lo < 1e-12) yr.hi = yr.lo + 1;
  const double span = yr.hi - yr.lo;
  if (yr.hi > 0) yr.hi += 0.06 * span;
  if (yr.lo < 0) yr.lo -= 0.06 * span;
  const std::size_t G = std::max<std::size_t>(1, c.groups.size());
  f.x0 = 0, f.x1 = static_cast<double>(G), f.y0 = yr.lo, f.y1 = yr.hi;
  if (f.plot.w < 2 || f.plot.h < 2) return;
  AxesSpec axes;
  axes.y_label = c.y_label;
  axes.x_label = c.x_label;
  axes.x_numbers = false;
  axes.x_ticks = 0;  // the group names label the x axis
  axes.y_ticks = std::max(2, static_cast<int>(f.plot.h / (st.px_small * 4.5)));
  // Grid: horizontal lines only.
  for (double y : nice_ticks(f.y0, f.y1, axes.y_ticks)) cv.fill_rect({f.plot.x, f.to_px(0, y).y - 0.5, f.plot.w, std::max(1.0, st.scale)}, colors::grid);
  const std::size_t S = std::max<std::size_t>(1, c.series.size());
  const double group_w = f.plot.w / G, bar_w = group_w * 0.8 / S;
  const double zero = f.to_px(0, std::clamp(0.0, f.y0, f.y1)).y;
  for (std::size_t i = 0; i < c.series.size(); ++i) {
    const ChartSeries& s = c.series[i];
    const Rgba col = color_of(s, i);
    for (std::size_t g = 0; g < c.groups.size(); ++g) {
      if (!std::isfinite(s.y[g])) continue;
      const double x = f.plot.x + g * group_w + group_w * 0.1 + i * bar_w;
      const double y = f.to_px(0, s.y[g]).y;
      cv.fill_rect({x + bar_w * 0.06, std::min(y, zero), bar_w * 0.88, std::abs(zero - y)}, col);
      if (!s.lo.empty() && !s.hi.empty() && std::isfinite(s.lo[g]) && std::isfinite(s.hi[g])) {
        const double cx = x + bar_w / 2, y0 = f.to_px(0, s.lo[g]).y, y1 = f.to_px(0, s.hi[g]).y;
        const double cap = std::min(bar_w * 0.3, st.px_of(5));
        cv.line({cx, y0}, {cx, y1}, st.line, colors::ink);
        cv.line({cx - cap, y0}, {cx + cap, y0}, st.line, colors::ink);
        cv.line({cx - cap, y1}, {cx + cap, y1}, st.line, colors::ink);
      }
    }
  }
  draw_frame(cv, f, axes, st);
  const TextStyle gs{st.px_small, colors::ink, Align::Center, VAlign::Top};
  for (std::size_t g = 0; g < c.groups.size(); ++g)
    cv.text(c.groups[g], {f.plot.x + (g + 0.5) * group_w, f.plot.bottom() + st.px_of(6)}, gs);
  if (!any) no_data(cv, f.plot, st);
  draw_title_and_legend(cv, c.title, c.series, area, f.plot, legend_right, st, LegendMark::Box);
}

namespace {

template <typename Chart, typename Draw>
std::string render_chart(const Chart& chart, int width, int height, Draw draw) {
  check_size(width, height);
  Picture pic;
  pic.width = width;
  pic.height = height;
  pic.background = colors::background;
  Canvas cv(pic);
  draw(cv, chart, Rect{0, 0, static_cast<double>(width), static_cast<double>(height)}, Style::for_size(width, height));
  return encode_png(rasterize(pic));
}

}  // namespace

std::string render_line_chart_png(const LineChart& chart, int width, int height) {
  return render_chart(chart, width, height, draw_line_chart);
}

std::string render_bar_chart_png(const BarChart& chart, int width, int height) {
  return render_chart(chart, width, height, draw_bar_chart);
}

}  // namespace hexplan::render
