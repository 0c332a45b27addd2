#pragma once
// Re-checks a plan, from this program or any other, against every invariant of
// docs/model.md §12 (the paper's model and the extended one: sway headings, re-placement,
// faults with their step), using only what the plan holds (robot, map, parameters, faults,
// states). Each message names the section it enforces.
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
