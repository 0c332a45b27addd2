#pragma once
// Robot geometry (assets/robots/*.json and a plan's `robot`): every dimension required.
#include "io/codec_util.h"
#include "robot/robot.h"

namespace hexplan::io {

RobotGeometry robot_from_json(const json& j, const std::string& field = "robot");
json robot_to_json(const RobotGeometry& robot);

}  // namespace hexplan::io
