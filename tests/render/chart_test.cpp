// The benchmark charts: baselines, and pixels where the data puts them.
#include "golden.h"
#include "io/json_codec.h"
#include "render/chart.h"
#include "render/render.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hexplan::render::testing {
namespace {

// Fig. 10-like data: mean advance per density for seven methods, with bands.
LineChart passability() {
  LineChart c;
  c.title = "Passability: mean advance";
  c.x_label = "footholds on the field";
  c.y_label = "advance (m)";
  const char* names[] = {"Tripod", "Wave", "Free gait", "Fast-MCTS (Random)", "Fast-MCTS (Expert)", "Sliding-MCTS", "MCTS"};
  for (int i = 0; i < 7; ++i) {
    ChartSeries s;
    s.name = names[i];
    for (int d = 0; d < 3; ++d) {
      const double y = 1.5 + 0.7 * i + 0.5 * d;
      s.x.push_back(300 + 50 * d);
      s.y.push_back(y);
      s.lo.push_back(y - 0.4 + 0.1 * d);
      s.hi.push_back(y + 0.4 - 0.1 * d);
    }
    c.series.push_back(s);
  }
  return c;
}

BarChart speed() {
  BarChart c;
  c.title = "Speed: average step length";
  c.y_label = "step (m)";
  c.groups = {"300", "350", "400"};
  c.x_label = "footholds on the field";
  for (int i = 0; i < 3; ++i) {
    ChartSeries s;
    s.name = i == 0 ? "Tripod" : i == 1 ? "Free gait" : "Sliding-MCTS";
    s.y = {0.3 - 0.05 * i, 0.32 - 0.05 * i, 0.34 - 0.05 * i};
    s.lo = {s.y[0] - 0.02, s.y[1] - 0.02, s.y[2] - 0.02};
    s.hi = {s.y[0] + 0.02, s.y[1] + 0.02, s.y[2] + 0.02};
    c.series.push_back(s);
  }
  return c;
}

TEST(Chart, LineChartMatchesBaseline) {
  const std::string problem = check_golden("chart-line", render_line_chart_png(passability(), 720, 420));
  EXPECT_TRUE(problem.empty()) << problem;
}

TEST(Chart, BarChartMatchesBaseline) {
  const std::string problem = check_golden("chart-bar", render_bar_chart_png(speed(), 640, 400));
  EXPECT_TRUE(problem.empty()) << problem;
}

TEST(Chart, PaletteHasSevenDistinguishableColours) {
  for (int i = 0; i < 7; ++i)
    for (int j = i + 1; j < 7; ++j) {
      const Rgba a = series_color(i), b = series_color(j);
      const int d = std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
      EXPECT_GT(d, 60) << "series " << i << " and " << j;
    }
  EXPECT_TRUE(series_color(kSeriesColors) == series_color(0));  // wraps around
}

// One tall bar: its middle has the series colour, the plot above it does not.
TEST(Chart, BarsStandWhereTheirValuesSay) {
  BarChart c;
  c.title = "one bar";
  c.groups = {"a"};
  ChartSeries s;
  s.name = "only";
  s.y = {10};
  c.series = {s};
  const int w = 400, h = 300;
  Picture pic;
  pic.width = w, pic.height = h;
  Canvas cv(pic);
  const Rect area{0, 0, static_cast<double>(w), static_cast<double>(h)};
  draw_bar_chart(cv, c, area, Style::for_size(w, h));
  const Image img = decode_png(render_bar_chart_png(c, w, h));
  // The bar's quad is the first one in the colour of series 0.
  float x0 = 1e9f, x1 = -1e9f, y0 = 1e9f, y1 = -1e9f;
  int seen = 0;
  for (const Batch& b : pic.batches)
    for (const Vertex& v : b.triangles)
      if (v.color == series_color(0) && seen++ < 6)
        x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  ASSERT_LT(x0, x1);
  const Rgba mid = img.at(static_cast<int>((x0 + x1) / 2), static_cast<int>((y0 + y1) / 2));
  EXPECT_TRUE(mid == series_color(0));
  const Rgba above = img.at(static_cast<int>((x0 + x1) / 2), static_cast<int>(y0) - 4);
  EXPECT_FALSE(above == series_color(0));
  // The bar grows from zero: its bottom is on the x axis, its top near the top of the range.
  EXPECT_GT(y1 - y0, 150);
}

TEST(Chart, MismatchedSeriesAreRejectedByName) {
  LineChart c = passability();
  c.series[2].y.pop_back();
  try {
    render_line_chart_png(c, 400, 300);
    FAIL() << "expected an error";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.field(), "series[2] (\"Free gait\")");
  }
  BarChart b = speed();
  b.series[1].y.push_back(1);
  EXPECT_THROW(render_bar_chart_png(b, 400, 300), io::InputError);
  b = speed();
  b.series[0].lo = {0.1};
  EXPECT_THROW(render_bar_chart_png(b, 400, 300), io::InputError);
  EXPECT_THROW(render_line_chart_png(passability(), 8, 300), io::InputError);
}

TEST(Chart, GapsAndEmptyChartsDrawWithoutError) {
  LineChart c = passability();
  c.series[0].y[1] = std::nan("");
  c.series[1].hi[0] = INFINITY;
  const Image img = decode_png(render_line_chart_png(c, 400, 300));
  EXPECT_EQ(img.width, 400);
  LineChart empty;
  empty.title = "nothing";
  EXPECT_EQ(decode_png(render_line_chart_png(empty, 300, 200)).height, 200);
  BarChart none;
  none.groups = {"a", "b"};
  EXPECT_EQ(decode_png(render_bar_chart_png(none, 300, 200)).width, 300);
}

}  // namespace
}  // namespace hexplan::render::testing
