#pragma once
// Broken legs and faults with their step (docs/model.md §7.3).
#include "io/codec_util.h"
#include "gait/transition.h"

#include <vector>

namespace hexplan::io {

// Broken legs: a JSON array of leg numbers 1-6 without duplicates, or "2,5".
LegMask broken_from_json(const json& j, const std::string& field = "broken_legs");
LegMask broken_from_text(const std::string& text, const std::string& field = "--broken");
json broken_to_json(LegMask broken);

// Faults with their step: a JSON array of {"leg": 1-6, "step": k >= 0},
// or command-line items "3" (at the start) and "3@12" (at step 12). A leg listed twice is
// an error. Merged into `base` (whose legs must not be listed again).
FaultSchedule faults_from_json(const json& j, const std::string& field = "faults", FaultSchedule base = {});
FaultSchedule faults_from_text(const std::vector<std::string>& items, const std::string& field = "--fault",
                               FaultSchedule base = {});
json faults_to_json(const FaultSchedule& faults);

}  // namespace hexplan::io
