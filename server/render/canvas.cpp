#include "render/canvas.h"

#include <algorithm>
#include <cmath>

namespace hexplan::render {

namespace {

double cross3(P a, P b, P c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

bool inside_triangle(P p, P a, P b, P c) {
  const double d1 = cross3(a, b, p), d2 = cross3(b, c, p), d3 = cross3(c, a, p);
  return d1 >= 0 && d2 >= 0 && d3 >= 0;
}

}  // namespace

Rgba mix(Rgba a, Rgba b, double t) {
  t = std::clamp(t, 0.0, 1.0);
  auto m = [t](std::uint8_t x, std::uint8_t y) { return static_cast<int>(std::lround(x + (y - x) * t)); };
  return rgb(m(a.r, b.r), m(a.g, b.g), m(a.b, b.b), m(a.a, b.a));
}

Rect Rect::inset(double left, double top, double right_, double bottom_) const {
  Rect r{x + left, y + top, w - left - right_, h - top - bottom_};
  r.w = std::max(0.0, r.w);
  r.h = std::max(0.0, r.h);
  return r;
}

int circle_segments(double radius_px) {
  if (radius_px <= 1.0) return 4;  // a dot: four sides are as round as one pixel gets
  return std::clamp(static_cast<int>(std::ceil(2 * M_PI * radius_px / 3.0)), 7, 96);
}

void Canvas::clip(const Rect& r) {
  clip_ = true;
  clip_rect_ = r;
}

void Canvas::unclip() { clip_ = false; }

// Shapes (texture null) join the last batch whenever its space, depth, stencil and clip
// match, sampling the white texel of its atlas if it has one; text joins it when it uses
// the same atlas or the batch has none yet (its shapes then move to the white texel). So a
// picture is a handful of draw calls rather than one per text label.
Batch& Canvas::batch(const std::shared_ptr<const AlphaTexture>& texture) {
  auto& bs = pic_.batches;
  if (!bs.empty()) {
    Batch& b = bs.back();
    const bool same_clip = b.clip == clip_ && (!clip_ || (b.clip_rect.x == clip_rect_.x && b.clip_rect.y == clip_rect_.y &&
                                                          b.clip_rect.w == clip_rect_.w && b.clip_rect.h == clip_rect_.h));
    if (b.space == Space::Pixels && !b.depth && b.stencil == Stencil::Off && same_clip) {
      if (!texture || b.texture == texture) return b;
      if (!b.texture) {
        b.texture = texture;
        for (Vertex& v : b.triangles) v.u = texture->white_u, v.v = texture->white_v;
        return b;
      }
    }
  }
  Batch b;
  b.texture = texture;
  b.clip = clip_;
  b.clip_rect = clip_rect_;
  bs.push_back(std::move(b));
  return bs.back();
}

void Canvas::push(Batch& b, P p, Rgba c) {
  if (b.texture)
    push(b, p, c, b.texture->white_u, b.texture->white_v);
  else
    push(b, p, c, 0, 0);
}

void Canvas::push(Batch& b, P p, Rgba c, float u, float v) {
  Vertex vx;
  vx.x = static_cast<float>(p.x);
  vx.y = static_cast<float>(p.y);
  vx.u = u;
  vx.v = v;
  vx.color = c;
  b.triangles.push_back(vx);
}

void Canvas::triangle(P a, P b, P c, Rgba color) {
  Batch& bt = batch(nullptr);
  push(bt, a, color);
  push(bt, b, color);
  push(bt, c, color);
}

void Canvas::fill_rect(const Rect& r, Rgba color) { fill_rect_gradient(r, color, color); }

void Canvas::fill_rect_gradient(const Rect& r, Rgba top, Rgba bottom) {
  if (r.empty()) return;
  Batch& b = batch(nullptr);
  const P a{r.x, r.y}, bb{r.right(), r.y}, c{r.right(), r.bottom()}, d{r.x, r.bottom()};
  push(b, a, top), push(b, bb, top), push(b, c, bottom);
  push(b, a, top), push(b, c, bottom), push(b, d, bottom);
}

void Canvas::stroke_rect(const Rect& r, double w, Rgba color) {
  if (r.empty()) return;
  w = std::min({w, r.w / 2, r.h / 2});
  fill_rect({r.x, r.y, r.w, w}, color);
  fill_rect({r.x, r.bottom() - w, r.w, w}, color);
  fill_rect({r.x, r.y + w, w, r.h - 2 * w}, color);
  fill_rect({r.right() - w, r.y + w, w, r.h - 2 * w}, color);
}

void Canvas::fill_convex(const std::vector<P>& pts, Rgba color) {
  if (pts.size() < 3) return;
  Batch& b = batch(nullptr);
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) push(b, pts[0], color), push(b, pts[i], color), push(b, pts[i + 1], color);
}

std::vector<std::array<int, 3>> triangulate(const std::vector<P>& pts) {
  std::vector<std::array<int, 3>> out;
  const int n = static_cast<int>(pts.size());
  if (n < 3) return out;
  double area = 0;
  for (int i = 0; i < n; ++i) {
    const P& a = pts[static_cast<std::size_t>(i)];
    const P& b = pts[static_cast<std::size_t>((i + 1) % n)];
    area += a.x * b.y - b.x * a.y;
  }
  std::vector<int> idx(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) idx[static_cast<std::size_t>(i)] = area < 0 ? n - 1 - i : i;  // positive orientation
  auto at = [&](int i) { return pts[static_cast<std::size_t>(i)]; };
  while (idx.size() > 3) {
    bool clipped = false;
    const std::size_t m = idx.size();
    for (std::size_t i = 0; i < m && !clipped; ++i) {
      const int ia = idx[(i + m - 1) % m], ib = idx[i], ic = idx[(i + 1) % m];
      const P a = at(ia), b = at(ib), c = at(ic);
      if (cross3(a, b, c) <= 0) continue;  // reflex or flat
      bool empty = true;
      for (int j : idx)
        if (j != ia && j != ib && j != ic && inside_triangle(at(j), a, b, c)) {
          empty = false;
          break;
        }
      if (!empty) continue;
      out.push_back({ia, ib, ic});
      idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) break;
  }
  for (std::size_t i = 1; i + 1 < idx.size(); ++i) out.push_back({idx[0], idx[i], idx[i + 1]});
  return out;
}

void Canvas::fill_polygon(const std::vector<P>& pts, Rgba color) {
  const auto tris = triangulate(pts);
  if (tris.empty()) return;
  Batch& b = batch(nullptr);
  for (const auto& t : tris)
    for (int k : t) push(b, pts[static_cast<std::size_t>(k)], color);
}

void Canvas::line(P a, P b, double width, Rgba color) { polyline({a, b}, width, color); }

void Canvas::polyline(std::vector<P> pts, double width, Rgba color, bool closed) {
  // Drop repeated points (they have no direction).
  std::vector<P> q;
  for (const P& p : pts)
    if (q.empty() || std::hypot(p.x - q.back().x, p.y - q.back().y) > 1e-6) q.push_back(p);
  if (closed && q.size() > 2 && std::hypot(q.front().x - q.back().x, q.front().y - q.back().y) <= 1e-6) q.pop_back();
  if (q.size() < 2) return;
  const std::size_t n = q.size();
  const std::size_t segs = closed ? n : n - 1;
  const double hw = width / 2;
  std::vector<P> normal(segs);
  for (std::size_t i = 0; i < segs; ++i) {
    const P a = q[i], b = q[(i + 1) % n];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    normal[i] = {-(b.y - a.y) / len, (b.x - a.x) / len};
  }
  // Offset of each vertex: the mitre of its two segments, limited to 3 half-widths.
  std::vector<P> off(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool has_prev = closed || i > 0, has_next = closed || i + 1 < n;
    P nv;
    if (has_prev && has_next) {
      const P n0 = normal[(i + segs - 1) % segs], n1 = normal[i % segs];
      P m{n0.x + n1.x, n0.y + n1.y};
      const double ml = std::hypot(m.x, m.y);
      if (ml < 1e-9) {
        nv = {n1.x * hw, n1.y * hw};
      } else {
        m = {m.x / ml, m.y / ml};
        const double d = std::min(hw / std::max(1e-9, m.x * n1.x + m.y * n1.y), 3 * hw);
        nv = {m.x * d, m.y * d};
      }
    } else {
      const P nn = has_next ? normal[i] : normal[i - 1];
      nv = {nn.x * hw, nn.y * hw};
    }
    off[i] = nv;
  }
  Batch& b = batch(nullptr);
  for (std::size_t i = 0; i < segs; ++i) {
    const std::size_t j = (i + 1) % n;
    const P a0{q[i].x + off[i].x, q[i].y + off[i].y}, a1{q[i].x - off[i].x, q[i].y - off[i].y};
    const P b0{q[j].x + off[j].x, q[j].y + off[j].y}, b1{q[j].x - off[j].x, q[j].y - off[j].y};
    push(b, a0, color), push(b, b0, color), push(b, b1, color);
    push(b, a0, color), push(b, b1, color), push(b, a1, color);
  }
}

void Canvas::dashed_polyline(const std::vector<P>& pts, double width, double dash, double gap, Rgba color, bool closed) {
  if (pts.size() < 2 || dash <= 0) return;
  std::vector<P> path = pts;
  if (closed) path.push_back(pts.front());
  double phase = 0;  // distance into the current dash+gap period
  std::vector<P> current;
  const double period = dash + std::max(gap, 0.0);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const P a = path[i], b = path[i + 1];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    double t = 0;
    while (t < len) {
      const bool on = phase < dash;
      const double left = on ? dash - phase : period - phase;
      const double step = std::min(left, len - t);
      const P p0{a.x + (b.x - a.x) * t / len, a.y + (b.y - a.y) * t / len};
      const P p1{a.x + (b.x - a.x) * (t + step) / len, a.y + (b.y - a.y) * (t + step) / len};
      if (on) {
        if (current.empty()) current.push_back(p0);
        current.push_back(p1);
      }
      t += step;
      phase += step;
      if (phase >= period - 1e-9) phase = 0;
      if (on && phase >= dash - 1e-9 && !current.empty()) {
        polyline(current, width, color);
        current.clear();
      }
    }
  }
  if (current.size() >= 2) polyline(current, width, color);
}

void Canvas::disc(P c, double radius, Rgba color) {
  if (radius <= 0) return;
  const int n = circle_segments(radius);
  Batch& b = batch(nullptr);
  for (int i = 0; i < n; ++i) {
    const double a0 = 2 * M_PI * i / n, a1 = 2 * M_PI * (i + 1) / n;
    push(b, c, color);
    push(b, {c.x + radius * std::cos(a0), c.y + radius * std::sin(a0)}, color);
    push(b, {c.x + radius * std::cos(a1), c.y + radius * std::sin(a1)}, color);
  }
}

void Canvas::ring(P c, double radius, double width, Rgba color) {
  if (radius <= 0 || width <= 0) return;
  const double r0 = std::max(0.0, radius - width / 2), r1 = radius + width / 2;
  const int n = circle_segments(r1);
  Batch& b = batch(nullptr);
  for (int i = 0; i < n; ++i) {
    const double a0 = 2 * M_PI * i / n, a1 = 2 * M_PI * (i + 1) / n;
    const P i0{c.x + r0 * std::cos(a0), c.y + r0 * std::sin(a0)}, o0{c.x + r1 * std::cos(a0), c.y + r1 * std::sin(a0)};
    const P i1{c.x + r0 * std::cos(a1), c.y + r0 * std::sin(a1)}, o1{c.x + r1 * std::cos(a1), c.y + r1 * std::sin(a1)};
    push(b, i0, color), push(b, o0, color), push(b, o1, color);
    push(b, i0, color), push(b, o1, color), push(b, i1, color);
  }
}

double Canvas::text(const std::string& utf8, P at, const TextStyle& style) {
  const GlyphAtlas& atlas = glyph_atlas(style.px);
  const std::u32string cps = decode_utf8(utf8);
  const double width = text_width(utf8, style.px);
  // Pen start along the text direction and the baseline offset across it.
  double along = style.align == Align::Left ? 0 : style.align == Align::Center ? -width / 2 : -width;
  double base = style.valign == VAlign::Top      ? atlas.ascent
                : style.valign == VAlign::Middle ? atlas.cap_height / 2
                : style.valign == VAlign::Bottom ? -atlas.descent
                                                 : 0;
  Batch& b = batch(atlas.texture);
  const double ox = std::round(at.x), oy = std::round(at.y);
  along = std::round(along);
  base = std::round(base);
  double pen = 0;
  for (std::size_t i = 0; i < cps.size(); ++i) {
    const Glyph& g = atlas.glyph(cps[i]);
    if (g.x1 > g.x0 && g.y1 > g.y0) {
      // Glyph box in text space (x along the baseline, y down across it), whole pixels.
      const double x0 = std::floor(along + pen + g.x0 + 0.5), y0 = base + g.y0;
      const double x1 = x0 + (g.x1 - g.x0), y1 = y0 + (g.y1 - g.y0);
      auto map = [&](double tx, double ty) -> P {
        if (!style.vertical) return {ox + tx, oy + ty};
        return {ox + ty, oy - tx};  // rotate 90 degrees counter-clockwise on screen
      };
      const P p00 = map(x0, y0), p10 = map(x1, y0), p11 = map(x1, y1), p01 = map(x0, y1);
      push(b, p00, style.color, g.u0, g.v0), push(b, p10, style.color, g.u1, g.v0), push(b, p11, style.color, g.u1, g.v1);
      push(b, p00, style.color, g.u0, g.v0), push(b, p11, style.color, g.u1, g.v1), push(b, p01, style.color, g.u0, g.v1);
    }
    pen += g.advance;
    if (i + 1 < cps.size()) pen += atlas.kerning(cps[i], cps[i + 1]);
  }
  return width;
}

}  // namespace hexplan::render
