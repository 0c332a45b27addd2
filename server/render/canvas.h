#pragma once
// A 2-D drawing surface over Picture: shapes, lines and text in pixel coordinates (origin
// top-left, y down) become triangles in Pixels batches. Consecutive calls with the same
// texture and clip share one batch, so painter's order is call order.
#include "render/draw.h"
#include "render/text.h"

#include <string>
#include <vector>

namespace hexplan::render {

struct P {
  double x = 0, y = 0;
};

enum class Align { Left, Center, Right };
enum class VAlign { Top, Middle, Baseline, Bottom };  // Middle centres the cap height

struct TextStyle {
  int px = 12;  // em height, pixels
  Rgba color = rgb(30, 30, 30);
  Align align = Align::Left;
  VAlign valign = VAlign::Baseline;
  bool vertical = false;  // rotated 90 degrees counter-clockwise (reads bottom to top)
};

class Canvas {
public:
  explicit Canvas(Picture& picture) : pic_(picture) {}
  Picture& picture() { return pic_; }
  int width() const { return pic_.width; }
  int height() const { return pic_.height; }

  // Everything drawn after clip(r) is cut to r; unclip() ends that.
  void clip(const Rect& r);
  void unclip();

  void triangle(P a, P b, P c, Rgba color);
  void fill_rect(const Rect& r, Rgba color);
  void fill_rect_gradient(const Rect& r, Rgba top, Rgba bottom);
  void stroke_rect(const Rect& r, double width, Rgba color);  // the stroke lies inside r
  void fill_convex(const std::vector<P>& points, Rgba color);
  // A simple polygon of any orientation (not self-intersecting), by ear clipping.
  void fill_polygon(const std::vector<P>& points, Rgba color);
  void line(P a, P b, double width, Rgba color);
  // Mitred joins; no overlap at joints, so translucent lines blend evenly.
  void polyline(std::vector<P> points, double width, Rgba color, bool closed = false);
  void dashed_polyline(const std::vector<P>& points, double width, double dash, double gap, Rgba color,
                       bool closed = false);
  void disc(P c, double radius, Rgba color);
  void ring(P c, double radius, double width, Rgba color);  // stroke centred on radius
  // Draws one line of UTF-8 text anchored at `at`; returns its width in pixels. Glyphs are
  // placed on whole pixels so they map 1:1 to atlas texels.
  double text(const std::string& utf8, P at, const TextStyle& style);

private:
  Batch& batch(const std::shared_ptr<const AlphaTexture>& texture);
  void push(Batch& b, P p, Rgba c);                    // a shape vertex
  void push(Batch& b, P p, Rgba c, float u, float v);  // a textured vertex

  Picture& pic_;
  bool clip_ = false;
  Rect clip_rect_;
};

// Segments for a circle of radius r pixels: smooth at any size, bounded.
int circle_segments(double radius_px);

// Triangles (index triples) covering a simple polygon of any orientation, by O(n^2) ear
// clipping; a numerically degenerate rest is finished as a fan rather than dropped.
std::vector<std::array<int, 3>> triangulate(const std::vector<P>& polygon);

}  // namespace hexplan::render
