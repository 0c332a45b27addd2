#include "render/axes.h"

#include <cmath>
#include <cstdio>

namespace hexplan::render {

double nice_step(double lo, double hi, int target) {
  const double span = hi - lo;
  if (!(span > 0) || !std::isfinite(span)) return 1;
  const double raw = span / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> out;
  if (target <= 0) return out;
  if (!(hi > lo)) {
    out.push_back(lo);
    return out;
  }
  const double step = nice_step(lo, hi, target);
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (int i = 0; i < 1000; ++i) {
    const double v = first + i * step;
    if (v > hi + step * 1e-9) break;
    out.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  }
  return out;
}

std::string fixed(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", std::max(0, decimals), value);
  std::string s = buf;
  if (s.rfind("-", 0) == 0 && s.find_first_not_of("-0.") == std::string::npos) s = s.substr(1);  // "-0.0" -> "0.0"
  return s;
}

std::string format_tick(double value, double step) {
  int decimals = 0;
  for (double s = step; decimals < 6 && std::abs(s - std::round(s)) > 1e-6 * std::max(1.0, std::abs(s)); s *= 10) ++decimals;
  std::string t = fixed(value, decimals);
  if (t.rfind("-", 0) == 0) t = "\u2212" + t.substr(1);  // a real minus sign
  return t;
}

double axes_left_margin(const Style& st, bool y_label) { return st.px_of(8) + st.px_small * 3.2 + (y_label ? st.px * 1.6 : 0); }
double axes_bottom_margin(const Style& st, bool x_label) { return st.px_of(6) + st.px_small * 1.5 + (x_label ? st.px * 1.6 : 0); }

void draw_grid(Canvas& cv, const PlotFrame& f, const AxesSpec& spec, const Style& st) {
  if (!spec.grid || f.plot.empty()) return;
  const double w = std::max(1.0, st.scale);
  for (double x : nice_ticks(f.x0, f.x1, spec.x_ticks)) {
    const double px = f.to_px(x, f.y0).x;
    cv.fill_rect({px - w / 2, f.plot.y, w, f.plot.h}, colors::grid);
  }
  for (double y : nice_ticks(f.y0, f.y1, spec.y_ticks)) {
    const double py = f.to_px(f.x0, y).y;
    cv.fill_rect({f.plot.x, py - w / 2, f.plot.w, w}, colors::grid);
  }
}

void draw_frame(Canvas& cv, const PlotFrame& f, const AxesSpec& spec, const Style& st) {
  if (f.plot.empty()) return;
  const double w = std::max(1.0, std::round(st.scale));
  const double tick = st.px_of(5);
  cv.stroke_rect({f.plot.x - w, f.plot.y - w, f.plot.w + 2 * w, f.plot.h + 2 * w}, w, colors::ink);
  TextStyle num{st.px_small, colors::ink, Align::Center, VAlign::Top};
  const double xs = nice_step(f.x0, f.x1, spec.x_ticks);
  for (double x : nice_ticks(f.x0, f.x1, spec.x_ticks)) {
    const double px = f.to_px(x, f.y0).x;
    cv.fill_rect({px - w / 2, f.plot.bottom() + w, w, tick}, colors::ink);
    if (spec.x_numbers) cv.text(format_tick(x, xs), {px, f.plot.bottom() + w + tick + st.px_of(2)}, num);
  }
  const double ys = nice_step(f.y0, f.y1, spec.y_ticks);
  num.align = Align::Right;
  num.valign = VAlign::Middle;
  double widest = 0;
  for (double y : nice_ticks(f.y0, f.y1, spec.y_ticks)) {
    const double py = f.to_px(f.x0, y).y;
    cv.fill_rect({f.plot.x - w - tick, py - w / 2, tick, w}, colors::ink);
    if (spec.y_numbers) widest = std::max(widest, cv.text(format_tick(y, ys), {f.plot.x - w - tick - st.px_of(3), py}, num));
  }
  TextStyle label{st.px, colors::ink, Align::Center, VAlign::Bottom};
  if (!spec.x_label.empty()) cv.text(spec.x_label, {f.plot.cx(), f.plot.bottom() + axes_bottom_margin(st, true) - st.px_of(2)}, label);
  if (!spec.y_label.empty()) {
    label.vertical = true;
    label.valign = VAlign::Bottom;
    const double x = f.plot.x - w - tick - st.px_of(6) - std::max(widest, st.px_small * 1.5);
    cv.text(spec.y_label, {x, f.plot.cy()}, label);
  }
}

namespace {

void draw_mark(Canvas& cv, LegendMark mark, Rgba c, double x, double y, double size, const Style& st) {
  switch (mark) {
    case LegendMark::Line:
      cv.fill_rect({x, y - st.line, size * 1.6, 2 * st.line}, c);
      break;
    case LegendMark::Box:
      cv.fill_rect({x, y - size / 2, size * 1.6, size}, c);
      break;
    case LegendMark::Band:
      cv.fill_rect({x, y - size / 2, size * 1.6, size}, with_alpha(c, 70));
      cv.fill_rect({x, y - st.line / 2, size * 1.6, st.line}, c);
      break;
    case LegendMark::Dot:
      cv.disc({x + size * 0.8, y}, size * 0.38, c);
      break;
    case LegendMark::Ring:
      cv.ring({x + size * 0.8, y}, size * 0.32, std::max(1.0, st.line), c);
      break;
  }
}

}  // namespace

double draw_legend_row(Canvas& cv, const std::vector<LegendEntry>& entries, double right, double y, const Style& st,
                       bool measure_only) {
  const double size = st.px_small * 0.9, gap = st.px_of(14), pad = st.px_of(5);
  double total = 0;
  for (const auto& e : entries) total += size * 1.6 + pad + text_width(e.label, st.px_small) + gap;
  total -= entries.empty() ? 0 : gap;
  if (measure_only) return total;
  double x = right - total;
  const TextStyle ts{st.px_small, colors::ink, Align::Left, VAlign::Middle};
  for (const auto& e : entries) {
    draw_mark(cv, e.mark, e.color, x, y, size, st);
    x += size * 1.6 + pad;
    x += cv.text(e.label, {x, y}, ts) + gap;
  }
  return total;
}

Rect draw_legend_box(Canvas& cv, const std::vector<LegendEntry>& entries, double right, double top, const Style& st) {
  const double size = st.px_small * 0.9, pad = st.px_of(6), line_h = st.px_small * 1.45;
  double tw = 0;
  for (const auto& e : entries) tw = std::max(tw, text_width(e.label, st.px_small));
  const double w = pad * 3 + size * 1.6 + tw, h = pad * 2 + line_h * static_cast<double>(entries.size());
  const Rect box{right - w, top, w, h};
  cv.fill_rect(box, rgb(255, 255, 255, 225));
  cv.stroke_rect(box, std::max(1.0, std::round(st.scale)), colors::grid);
  const TextStyle ts{st.px_small, colors::ink, Align::Left, VAlign::Middle};
  double y = top + pad + line_h / 2;
  for (const auto& e : entries) {
    draw_mark(cv, e.mark, e.color, box.x + pad, y, size, st);
    cv.text(e.label, {box.x + pad * 2 + size * 1.6, y}, ts);
    y += line_h;
  }
  return box;
}

}  // namespace hexplan::render
