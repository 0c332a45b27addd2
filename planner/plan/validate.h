#pragma once
// Re-checks a plan, from this program or any other, against every invariant of MODEL.md §6,
// using only what the plan holds (robot, map, parameters, broken legs, states).
#include "plan/plan.h"

#include <string>
#include <vector>

namespace hexplan {

struct Violation {
  int step = 0;  // index into states (transition k ends at states[k])
  int leg = -1;  // 0-5, or -1 when the violation concerns no single leg
  std::string message;
};

// Geometric tolerance of the checks, m.
constexpr double kCheckTolerance = 1e-6;

std::vector<Violation> check_plan(const Plan& plan);

}  // namespace hexplan
