#pragma once
// Leg geometry of a hexapod with legs on a circle (docs/model.md §2). The values come from a
// robot file (assets/robots/*.json, read by the application); the defaults are the
// Elspider's (paper Table II).
#include "geometry/sector.h"

#include <array>
#include <string>

namespace hexplan {

constexpr int kLegs = 6;

struct RobotGeometry {
  std::string name = "elspider";
  double body_radius = 0.40;   // m, hip circle radius around the body centre
  double body_height = 0.50;   // m, constant during a run
  double coxa = 0.18;          // m
  double thigh = 0.50;         // m
  double shank = 0.50;         // m
  double foot_radius = 0.025;  // m
  // Hip bearings in the body frame, degrees, legs L1..L6 counter-clockwise from above.
  std::array<double, kLegs> hip_bearing_deg = {30, 90, 150, -150, -90, -30};
  double workspace_r_min = 0.20;           // m, from the coxa end
  double workspace_r_max = 0.86;           // m, from the coxa end
  double workspace_half_angle_deg = 45;    // degrees either side of the hip bearing
  double nominal_reach = 0.50;             // m, nominal foothold distance from the coxa end
  double swing_clearance = 0.15;           // m, swing foot lift height (trajectories only)
};

// Derived, precomputed geometry. Body pose = position in the ground plane + yaw (rad).
class Robot {
public:
  explicit Robot(RobotGeometry geometry = {});

  const RobotGeometry& geometry() const { return g_; }
  // Coxa end C_i and nominal foothold in the body frame.
  const Vec2& coxa_end_body(int leg) const { return coxa_end_[leg]; }
  const Vec2& nominal_body(int leg) const { return nominal_[leg]; }
  double hip_bearing(int leg) const { return bearing_[leg]; }  // rad
  // World-frame quantities at a body pose.
  Vec2 to_world(const Vec2& body, double yaw, const Vec2& p_body) const;
  Vec2 nominal_foothold(int leg, const Vec2& body, double yaw) const;
  AnnularSector workspace(int leg, const Vec2& body, double yaw) const;

private:
  RobotGeometry g_;
  std::array<double, kLegs> bearing_;
  std::array<Vec2, kLegs> coxa_end_;
  std::array<Vec2, kLegs> nominal_;
};

}  // namespace hexplan
