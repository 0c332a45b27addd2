#pragma once
// The feasible support states of docs/model.md §6.1-§6.2 computed the plain way: a convex
// hull per support state, its stability margin and advance amount, and the broken-leg rule
// of §7.3 written out again. The test oracle that TransitionModel::feasible_supports (pair
// lines, star-shaped passes) is held to; it lives with the tests, not in the product.
#include "gait/transition.h"

#include <vector>

namespace hexplan::testing {

// The same contract as TransitionModel::feasible_supports for a model without body sway
// (its heading set is {0}); throws std::logic_error for a model with sway.
void reference_feasible_supports(const TransitionModel& model, const HexState& x, std::vector<SupportOption>& out,
                                 bool loop_rule = true);

}  // namespace hexplan::testing
