#pragma once
// Plot frames shared by the top view and the charts: a data rectangle mapped to a pixel
// rectangle, "nice" ticks (1, 2, 5 x 10^k), numbered axes, grids and legends.
#include "render/canvas.h"
#include "render/style.h"

#include <string>
#include <vector>

namespace hexplan::render {

// Data [x0, x1] x [y0, y1] shown in `plot`; y grows upwards on screen.
struct PlotFrame {
  Rect plot;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  P to_px(double x, double y) const {
    return {plot.x + (x - x0) / (x1 - x0) * plot.w, plot.bottom() - (y - y0) / (y1 - y0) * plot.h};
  }
};

// Tick values inside [lo, hi], spaced 1, 2 or 5 x 10^k apart, about `target` of them
// (none when target <= 0).
std::vector<double> nice_ticks(double lo, double hi, int target);
// The spacing nice_ticks uses.
double nice_step(double lo, double hi, int target);
// A tick number with as many decimals as the spacing needs ("-0" printed as "0").
std::string format_tick(double value, double step);
// "%.*f" with the given decimals, as a std::string.
std::string fixed(double value, int decimals);

struct AxesSpec {
  std::string x_label, y_label;
  int x_ticks = 8, y_ticks = 6;  // about this many (0: no ticks)
  bool grid = true;
  bool x_numbers = true, y_numbers = true;
};
// Grid lines (under the data: call first), then frame(), which draws the frame, ticks,
// numbers and labels around frame.plot (outside it: leave margins).
void draw_grid(Canvas& canvas, const PlotFrame& frame, const AxesSpec& spec, const Style& style);
void draw_frame(Canvas& canvas, const PlotFrame& frame, const AxesSpec& spec, const Style& style);
// Margins (left, bottom) that draw_frame needs for numbers and labels.
double axes_left_margin(const Style& style, bool y_label);
double axes_bottom_margin(const Style& style, bool x_label);

enum class LegendMark { Line, Box, Dot, Ring, Band };
struct LegendEntry {
  std::string label;
  Rgba color;
  LegendMark mark = LegendMark::Box;
};
// A legend row (entries side by side), right-aligned at `right`, vertically centred at y.
// Returns its width; with `measure_only` nothing is drawn.
double draw_legend_row(Canvas& canvas, const std::vector<LegendEntry>& entries, double right, double y,
                       const Style& style, bool measure_only = false);
// A boxed legend (one entry per line) with its top-right corner at (right, top); returns its rect.
Rect draw_legend_box(Canvas& canvas, const std::vector<LegendEntry>& entries, double right, double top, const Style& style);

}  // namespace hexplan::render
