#include "robot/robot.h"

#include <cmath>

namespace hexplan {

Robot::Robot(RobotGeometry geometry) : g_(std::move(geometry)) {
  for (int i = 0; i < kLegs; ++i) {
    bearing_[i] = g_.hip_bearing_deg[i] * M_PI / 180.0;
    const Vec2 u(std::cos(bearing_[i]), std::sin(bearing_[i]));
    coxa_end_[i] = (g_.body_radius + g_.coxa) * u;
    nominal_[i] = coxa_end_[i] + g_.nominal_reach * u;
  }
}

Vec2 Robot::to_world(const Vec2& body, double yaw, const Vec2& p) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return body + Vec2(c * p.x() - s * p.y(), s * p.x() + c * p.y());
}

Vec2 Robot::nominal_foothold(int leg, const Vec2& body, double yaw) const {
  return to_world(body, yaw, nominal_[leg]);
}

AnnularSector Robot::workspace(int leg, const Vec2& body, double yaw) const {
  return AnnularSector(to_world(body, yaw, coxa_end_[leg]), bearing_[leg] + yaw, g_.workspace_r_min,
                       g_.workspace_r_max, g_.workspace_half_angle_deg * M_PI / 180.0);
}

}  // namespace hexplan
