#include "render/mesh.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace hexplan::render {

namespace {

// Any unit vector perpendicular to u.
Vec3 perpendicular(const Vec3& u) {
  const Vec3 t = std::abs(u.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  return u.cross(t).normalized();
}

}  // namespace

Camera make_camera(const CameraSetup& s, double aspect) {
  Camera cam;
  const Vec3 f = (s.target - s.eye).normalized();
  const Vec3 r = f.cross(s.up).normalized();
  const Vec3 u = r.cross(f);
  // View matrix (column-major): rows r, u, -f; translation -R * eye.
  auto& v = cam.view;
  v = {static_cast<float>(r.x()), static_cast<float>(u.x()), static_cast<float>(-f.x()), 0,
       static_cast<float>(r.y()), static_cast<float>(u.y()), static_cast<float>(-f.y()), 0,
       static_cast<float>(r.z()), static_cast<float>(u.z()), static_cast<float>(-f.z()), 0,
       static_cast<float>(-r.dot(s.eye)), static_cast<float>(-u.dot(s.eye)), static_cast<float>(f.dot(s.eye)), 1};
  const double t = 1.0 / std::tan(s.fovy_deg * M_PI / 360.0);
  const double n = s.near_m, fa = s.far_m;
  auto& p = cam.projection;
  p = {static_cast<float>(t / aspect), 0, 0, 0,
       0, static_cast<float>(t), 0, 0,
       0, 0, static_cast<float>((fa + n) / (n - fa)), -1,
       0, 0, static_cast<float>(2 * fa * n / (n - fa)), 0};
  return cam;
}

std::optional<P> project(const Camera& cam, const Rect& vp, const Vec3& w) {
  const double in[4] = {w.x(), w.y(), w.z(), 1};
  double eye[4] = {0, 0, 0, 0}, clip[4] = {0, 0, 0, 0};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) eye[r] += cam.view[static_cast<std::size_t>(c * 4 + r)] * in[c];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) clip[r] += cam.projection[static_cast<std::size_t>(c * 4 + r)] * eye[c];
  if (clip[3] <= 1e-9) return std::nullopt;
  const double nx = clip[0] / clip[3], ny = clip[1] / clip[3];
  return P{vp.x + (nx + 1) / 2 * vp.w, vp.y + (1 - ny) / 2 * vp.h};
}

Mesh::Mesh(Batch& batch, const Vec3& light) : b_(batch), light_(light.normalized()) {}

Rgba Mesh::shade(Rgba c, const Vec3& n) const {
  const double k = 0.52 + 0.48 * std::max(0.0, n.dot(light_));
  auto ch = [k](std::uint8_t x) { return std::clamp(static_cast<int>(std::lround(x * k)), 0, 255); };
  return rgb(ch(c.r), ch(c.g), ch(c.b), c.a);
}

void Mesh::vertex(const Vec3& p, Rgba c) {
  Vertex v;
  v.x = static_cast<float>(p.x());
  v.y = static_cast<float>(p.y());
  v.z = static_cast<float>(p.z());
  v.color = c;
  b_.triangles.push_back(v);
}

void Mesh::triangle(const Vec3& a, const Vec3& b, const Vec3& c, Rgba color, Vec3 normal) {
  if (normal.squaredNorm() == 0) normal = (b - a).cross(c - a);
  const double len = normal.norm();
  const Rgba lit = len > 0 ? shade(color, normal / len) : color;
  vertex(a, lit), vertex(b, lit), vertex(c, lit);
}

void Mesh::quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, Rgba color, Vec3 normal) {
  if (normal.squaredNorm() == 0) normal = (b - a).cross(c - a);
  triangle(a, b, c, color, normal);
  triangle(a, c, d, color, normal);
}

void Mesh::ground_polygon(const std::vector<P>& xy, double z, Rgba color) {
  const Rgba lit = shade(color, Vec3::UnitZ());
  for (const auto& t : triangulate(xy))
    for (int k : t) vertex(Vec3(xy[static_cast<std::size_t>(k)].x, xy[static_cast<std::size_t>(k)].y, z), lit);
}

void Mesh::prism(const std::vector<P>& xy, double z0, double z1, Rgba side, Rgba top) {
  const std::size_t n = xy.size();
  if (n < 3) return;
  for (std::size_t i = 0; i < n; ++i) {
    const P a = xy[i], b = xy[(i + 1) % n];
    const Vec3 out = Vec3(b.y - a.y, -(b.x - a.x), 0).normalized();
    quad(Vec3(a.x, a.y, z0), Vec3(b.x, b.y, z0), Vec3(b.x, b.y, z1), Vec3(a.x, a.y, z1), side, out);
  }
  ground_polygon(xy, z1, top);
  const Rgba under = shade(side, -Vec3::UnitZ());
  for (const auto& t : triangulate(xy))
    for (int k : t) vertex(Vec3(xy[static_cast<std::size_t>(k)].x, xy[static_cast<std::size_t>(k)].y, z0), under);
}

void Mesh::cylinder(const Vec3& a, const Vec3& b, double radius, Rgba color, int sides) {
  const Vec3 axis = b - a;
  if (axis.norm() < 1e-9 || radius <= 0) return;
  const Vec3 u = axis.normalized(), e1 = perpendicular(u), e2 = u.cross(e1);
  for (int i = 0; i < sides; ++i) {
    const double t0 = 2 * M_PI * i / sides, t1 = 2 * M_PI * (i + 1) / sides;
    const Vec3 n0 = std::cos(t0) * e1 + std::sin(t0) * e2, n1 = std::cos(t1) * e1 + std::sin(t1) * e2;
    const Rgba c0 = shade(color, n0), c1 = shade(color, n1);
    vertex(a + radius * n0, c0), vertex(a + radius * n1, c1), vertex(b + radius * n1, c1);
    vertex(a + radius * n0, c0), vertex(b + radius * n1, c1), vertex(b + radius * n0, c0);
    const Rgba cb = shade(color, u), ca = shade(color, -u);
    vertex(b, cb), vertex(b + radius * n0, cb), vertex(b + radius * n1, cb);
    vertex(a, ca), vertex(a + radius * n1, ca), vertex(a + radius * n0, ca);
  }
}

void Mesh::sphere(const Vec3& c, double radius, Rgba color, int rings, int sectors) {
  auto point = [&](int i, int j) -> Vec3 {
    const double th = M_PI * i / rings, ph = 2 * M_PI * j / sectors;
    return Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sectors; ++j) {
      const Vec3 n00 = point(i, j), n01 = point(i, j + 1), n10 = point(i + 1, j), n11 = point(i + 1, j + 1);
      vertex(c + radius * n00, shade(color, n00)), vertex(c + radius * n10, shade(color, n10)), vertex(c + radius * n11, shade(color, n11));
      vertex(c + radius * n00, shade(color, n00)), vertex(c + radius * n11, shade(color, n11)), vertex(c + radius * n01, shade(color, n01));
    }
}

void Mesh::ribbon(const std::vector<Vec3>& pts, double width, const Vec3& eye, Rgba color) {
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Vec3 a = pts[i], b = pts[i + 1];
    const Vec3 d = b - a;
    if (d.norm() < 1e-9) continue;
    Vec3 side = d.cross(eye - (a + b) / 2);
    if (side.norm() < 1e-12) continue;
    side = side.normalized() * (width / 2);
    vertex(a - side, color), vertex(b - side, color), vertex(b + side, color);
    vertex(a - side, color), vertex(b + side, color), vertex(a + side, color);
  }
}

}  // namespace hexplan::render
