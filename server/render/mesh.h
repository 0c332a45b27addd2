#pragma once
// 3-D draw data: a perspective camera and a builder of lit solids (boxes, cylinders,
// spheres, ground polygons) and camera-facing ribbons, in world metres (z up). Lighting is
// computed here, per vertex, from one fixed directional light, so the GL back end only
// interpolates colours and the pictures stay the same on every machine.
#include "render/canvas.h"

#include <Eigen/Core>

#include <optional>

namespace hexplan::render {

using Vec3 = Eigen::Vector3d;

struct CameraSetup {
  Vec3 eye = Vec3(-4, -4, 3);
  Vec3 target = Vec3::Zero();
  Vec3 up = Vec3::UnitZ();
  double fovy_deg = 40;     // vertical field of view
  double near_m = 0.05, far_m = 200;
};

// Projection and view matrices for a viewport of the given aspect ratio (width / height).
Camera make_camera(const CameraSetup& setup, double aspect);

// Pixel position of a world point inside the viewport, or nothing when it is behind the eye.
std::optional<P> project(const Camera& camera, const Rect& viewport, const Vec3& world);

class Mesh {
public:
  // Appends to `batch` (a Camera batch with depth test). light: direction towards the light.
  Mesh(Batch& batch, const Vec3& light = Vec3(-0.35, -0.55, 0.76));

  // A triangle lit by the given outward normal (computed from the winding when zero).
  void triangle(const Vec3& a, const Vec3& b, const Vec3& c, Rgba color, Vec3 normal = Vec3::Zero());
  void quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, Rgba color, Vec3 normal = Vec3::Zero());
  // A horizontal polygon (any simple outline) at height z, facing up.
  void ground_polygon(const std::vector<P>& xy, double z, Rgba color);
  // A vertical prism over a convex outline (counter-clockwise from above) from z0 to z1.
  void prism(const std::vector<P>& xy, double z0, double z1, Rgba side, Rgba top);
  // A closed cylinder from a to b.
  void cylinder(const Vec3& a, const Vec3& b, double radius, Rgba color, int sides = 14);
  void sphere(const Vec3& c, double radius, Rgba color, int rings = 8, int sectors = 14);
  // An unlit band of constant world width along a polyline, turned towards the eye.
  void ribbon(const std::vector<Vec3>& points, double width, const Vec3& eye, Rgba color);

  // The lit colour of a surface with unit normal n.
  Rgba shade(Rgba color, const Vec3& n) const;

private:
  void vertex(const Vec3& p, Rgba c);
  Batch& b_;
  Vec3 light_;
};

}  // namespace hexplan::render
