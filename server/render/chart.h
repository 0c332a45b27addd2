#pragma once
// Charts for the benchmark figures (paper Figs. 10-12): line charts with optional error
// bands and grouped bar charts with optional error bars, rendered off-screen to PNG like
// the plan views (same thread-safety and determinism guarantees as render.h).
//
// Every chart has numbered axes with "nice" ticks, a title, axis labels and a legend (one
// entry per series, right of the plot). Series take colours from a fixed palette of ten
// distinguishable colours in order (series_color in style.h): keep the methods in the same
// order in every figure, or set ChartSeries::color, and a method keeps its colour.
//
// Example (passability, Fig. 10):
//   LineChart c{"Mean advance", "footholds", "advance (m)", {}};
//   c.series.push_back({"Sliding-MCTS", {300, 350, 400}, {5.1, 5.9, 6.4}, {4.2, 5.3, 6.0}, {6.0, 6.5, 6.8}});
//   std::string png = render_line_chart_png(c, 960, 600);
#include "render/axes.h"

#include <string>
#include <vector>

namespace hexplan::render {

struct ChartSeries {
  std::string name;            // legend entry
  std::vector<double> x, y;    // line chart: the points; bar chart: y per group, x unused
  std::vector<double> lo, hi;  // optional (empty, or as long as y): error band / error bar
  int color = -1;              // index into series_color(); -1: the series' position
};

struct LineChart {
  std::string title, x_label, y_label;
  std::vector<ChartSeries> series;
  bool bands = true;    // draw lo..hi as a translucent band (else as error bars)
  bool markers = true;  // a dot at every point
};

struct BarChart {
  std::string title, y_label;
  std::vector<std::string> groups;  // one group of bars per entry (e.g. foothold densities)
  std::vector<ChartSeries> series;  // one bar per group each (e.g. one per method)
  std::string x_label;              // optional, under the group names
};

// PNG bytes. Sizes as for plan pictures (kMinImageSide..kMaxImageSide, io::InputError
// field "size"). A series whose x, y, lo or hi lengths disagree (or, for a bar chart, whose
// y length differs from the number of groups) throws io::InputError naming the series.
// Non-finite values are left out (a gap in a line; no bar). A chart without data draws its
// axes and says so.
std::string render_line_chart_png(const LineChart& chart, int width, int height);
std::string render_bar_chart_png(const BarChart& chart, int width, int height);

// The same charts as draw data into a rectangle of a larger picture.
void draw_line_chart(Canvas& canvas, const LineChart& chart, const Rect& area, const Style& style);
void draw_bar_chart(Canvas& canvas, const BarChart& chart, const Rect& area, const Style& style);

}  // namespace hexplan::render
