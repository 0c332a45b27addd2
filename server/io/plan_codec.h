#pragma once
// hexplan.plan/1: a plan with everything needed to replay, render and check it on its own
// (docs/model.md §11). Reading requires every field the writer writes (method, seed,
// params, robot, map, broken_legs, result with a known status, states), so a plan is never
// checked or drawn against assumed values; `faults` may be absent in older files (then
// broken_legs are the faults, at step 0). The derived `gait` and `swing_profile`
// (plan/gait_chart.h), when present, must be what the states give.
#include "io/codec_util.h"
#include "plan/gait_chart.h"
#include "plan/plan.h"

namespace hexplan::io {

json state_to_json(const StateRecord& s);
json result_to_json(const PlanResult& r);
// A gait chart column: six phase names (plan/gait_chart.h).
json gait_row_to_json(const GaitRow& row);
json swing_profile_to_json(const SwingProfile& p);
json plan_to_json(const Plan& plan);
Plan plan_from_json(const json& j);

}  // namespace hexplan::io
