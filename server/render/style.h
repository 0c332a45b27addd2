#pragma once
// Sizes and colours shared by every picture. Sizes scale with the picture from a
// 1280x800 reference so that a thumbnail and a poster have the same proportions; colours
// are fixed so that the same thing looks the same in every view.
#include "render/draw.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace hexplan::render {

struct Style {
  double scale = 1;    // 1 at 1280x800
  int px_small = 11;   // tick numbers, legend entries
  int px = 13;         // labels
  int px_title = 16;   // panel titles
  double line = 1.5;   // px, a standard stroke

  static Style for_size(int width, int height) {
    Style s;
    s.scale = std::clamp(std::sqrt(static_cast<double>(width) * height / (1280.0 * 800.0)), 0.5, 4.0);
    s.px_small = std::max(9, static_cast<int>(std::lround(11 * s.scale)));
    s.px = std::max(10, static_cast<int>(std::lround(13 * s.scale)));
    s.px_title = std::max(11, static_cast<int>(std::lround(16 * s.scale)));
    s.line = std::max(1.0, 1.5 * s.scale);
    return s;
  }
  double px_of(double reference_px) const { return reference_px * scale; }
};

namespace colors {
constexpr Rgba background = rgb(255, 255, 255);
constexpr Rgba ink = rgb(33, 37, 41);          // text, axes
constexpr Rgba muted = rgb(108, 117, 125);     // secondary text
constexpr Rgba grid = rgb(222, 226, 230);
// Terrain
constexpr Rgba void_ground = rgb(214, 218, 224);  // no foothold
constexpr Rgba region = rgb(247, 243, 232);       // foothold region
constexpr Rgba region_dot = rgb(196, 186, 160);   // grid points of a region
constexpr Rgba foothold = rgb(74, 74, 74);        // explicit foothold points
// Plan
constexpr Rgba path = rgb(31, 102, 204);
constexpr Rgba support_poly = rgb(240, 170, 0);
constexpr Rgba reduced_poly = rgb(0, 140, 140);
constexpr Rgba sector = rgb(46, 139, 87);
constexpr Rgba body = rgb(72, 84, 110);
constexpr Rgba leg = rgb(40, 44, 52);
constexpr Rgba fault = rgb(214, 39, 40);      // a broken leg
constexpr Rgba cog = rgb(200, 0, 200);
constexpr Rgba goal = rgb(0, 150, 60);
// Gait chart (paper Fig. 13)
constexpr Rgba gait_support = rgb(245, 200, 0);
constexpr Rgba gait_swing = rgb(20, 20, 20);
constexpr Rgba gait_fault = rgb(214, 39, 40);  // broken and up (the page's #d32f2f family)
constexpr Rgba gait_held = rgb(158, 158, 158);  // held up for want of a foothold: grey, as on the page (#9e9e9e)
constexpr Rgba held = gait_held;  // the views' held-up leg: the gait chart's grey
}  // namespace colors

// One colour per series (method) in charts: the ten "tab10" colours, distinguishable and
// in a fixed order; series i takes series_color(i) unless it names its own.
inline Rgba series_color(int i) {
  static constexpr std::array<Rgba, 10> kPalette = {
      rgb(31, 119, 180), rgb(255, 127, 14), rgb(44, 160, 44),  rgb(214, 39, 40),  rgb(148, 103, 189),
      rgb(140, 86, 75),  rgb(227, 119, 194), rgb(127, 127, 127), rgb(188, 189, 34), rgb(23, 190, 207)};
  const int n = static_cast<int>(kPalette.size());
  return kPalette[static_cast<std::size_t>(((i % n) + n) % n)];
}
constexpr int kSeriesColors = 10;

}  // namespace hexplan::render
