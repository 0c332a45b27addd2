#pragma once
// Plain draw data: what the scenes (top view, 3-D view, gait chart, tree, charts) produce
// and the GL back end (gl_raster.h) turns into pixels. Nothing here knows about GL, plans
// or files, so a scene can be built and inspected without a context.
//
// Coordinates: a Pixels batch is in image pixels, origin at the top-left corner, y down,
// pixel (i, j) covering [i, i+1) x [j, j+1). A Camera batch is in world metres (z up),
// seen through Picture::camera inside Picture::viewport.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace hexplan::render {

struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
};
constexpr Rgba rgb(int r, int g, int b, int a = 255) {
  return Rgba{static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(b),
              static_cast<std::uint8_t>(a)};
}
constexpr Rgba with_alpha(Rgba c, int a) { return rgb(c.r, c.g, c.b, a); }
constexpr bool operator==(Rgba x, Rgba y) { return x.r == y.r && x.g == y.g && x.b == y.b && x.a == y.a; }
// Linear blend, t in [0, 1] (0: a, 1: b), alpha included.
Rgba mix(Rgba a, Rgba b, double t);

// An axis-aligned rectangle in pixels.
struct Rect {
  double x = 0, y = 0, w = 0, h = 0;
  double right() const { return x + w; }
  double bottom() const { return y + h; }
  double cx() const { return x + w / 2; }
  double cy() const { return y + h / 2; }
  bool empty() const { return w <= 0 || h <= 0; }
  // Shrunk by the given margins (never below zero size).
  Rect inset(double left, double top, double right_, double bottom_) const;
  Rect inset(double all) const { return inset(all, all, all, all); }
};

struct Vertex {
  float x = 0, y = 0, z = 0;  // pixels (z unused) or metres
  float u = 0, v = 0;         // texture coordinates in [0, 1] (textured batches only)
  Rgba color;
};

// An 8-bit coverage texture (a glyph atlas), rows top first. It holds one fully opaque
// texel at (white_u, white_v), so that shapes can share a batch with text (one draw call).
struct AlphaTexture {
  int width = 0, height = 0;
  std::vector<std::uint8_t> alpha;
  float white_u = 0, white_v = 0;
};

enum class Space { Pixels, Camera };

// Stencil use of a batch: Mark writes 1 where it covers (no colour, no depth), Outside
// draws only where the stencil is 0, Inside only where it is 1. Used to cut holes into the
// 3-D ground.
enum class Stencil { Off, Mark, Outside, Inside };

// OpenGL-style column-major 4x4 matrices (clip = projection * view * world).
struct Camera {
  std::array<float, 16> projection{};
  std::array<float, 16> view{};
};

// Triangles drawn in order with alpha blending ("over"); a later batch paints over an
// earlier one unless the depth test hides it.
struct Batch {
  Space space = Space::Pixels;
  bool depth = false;                            // depth test and write (Camera batches)
  Stencil stencil = Stencil::Off;
  std::shared_ptr<const AlphaTexture> texture;   // when set: colour x texture coverage
                                                 // (untextured batches draw plain colour)
  bool clip = false;                             // restrict to clip_rect (scissor)
  Rect clip_rect;
  std::vector<Vertex> triangles;                 // three vertices per triangle
};

struct Picture {
  int width = 0, height = 0;  // pixels
  Rgba background = rgb(255, 255, 255);
  Camera camera;
  Rect viewport;  // pixels: where Camera batches are drawn
  std::vector<Batch> batches;
};

}  // namespace hexplan::render
