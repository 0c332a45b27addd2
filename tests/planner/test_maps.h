#pragma once
// Maps the planner tests build by hand: the built-in maps' 12.5 m x 5 m field as one flat
// region, and the robot's start pad (the six nominal footholds at the map's start pose,
// which every planned map carries).
#include "robot/robot.h"
#include "terrain/map_spec.h"

#include <vector>

namespace hexplan::test {

// Flat ground over x in [-2, 10.5], y in [-2.5, 2.5] (m), grid points every `resolution` m.
inline MapSpec flat_field(double resolution = 0.1) {
  MapSpec m;
  m.name = "flat";
  Shape r;
  r.min = Vec2(-2, -2.5);
  r.max = Vec2(10.5, 2.5);
  m.regions.push_back(r);
  m.resolution = resolution;
  return m;
}

inline std::vector<Vec2> start_pad(const Robot& robot, const MapSpec& m) {
  std::vector<Vec2> pad;
  for (int i = 0; i < kLegs; ++i) pad.push_back(robot.nominal_foothold(i, m.start, m.start_yaw));
  return pad;
}

}  // namespace hexplan::test
