#pragma once
// Planner parameters (docs/model.md §9) and the method and parameter registries.
#include "io/codec_util.h"
#include "core/params.h"
#include "plan/plan.h"

namespace hexplan::io {

// Overrides `base` with the object's name -> number pairs (every name must be known). A
// "preset" key ("paper" or "extended") replaces `base` by that preset first, whatever its
// position in the object; the numbers then override the preset.
Params params_from_json(const json& j, Params base = {}, const std::string& field = "params");
// The preset named on the command line (--preset), InputError naming the known ones.
Params preset_from_text(const std::string& name, const std::string& field = "--preset");
json params_to_json(const Params& params);
json param_registry_json();
json method_registry_json();

}  // namespace hexplan::io
