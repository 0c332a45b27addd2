#pragma once
// Whether a robot with some legs out can walk at all (docs/model.md §7.4): every working leg
// must swing again some time, so for each one the other working legs must be able to hold
// the COG at a stability margin >= BM_min with their feet somewhere in their workspaces.
#include "gait/support_state.h"
#include "robot/robot.h"

#include <string>

namespace hexplan {

struct StanceCheck {
  bool possible = true;  // every working leg can swing in some statically stable stance
  int leg = -1;          // when not: a leg that can never swing (0-5)
  double best_margin = 0;  // m, the best margin the others reach while that leg swings
  std::string reason;      // a sentence with the argument, empty when possible
};

// Searches a grid over each workspace sector (`grid` radii x `grid` bearings, body at the
// origin): an exact answer for "impossible" up to the grid's spacing, which the reason
// states. Cost grows as grid^(2 * (working legs - 1)); working sets of five use a coarser grid.
StanceCheck check_stance(const Robot& robot, LegMask working, double bm_min, int grid = 7);

}  // namespace hexplan
