#pragma once
// Pictures of plans, rendered off-screen (OSMesa) to PNG: the `hexplan render` command,
// the server's GET /api/runs/{id}/image.png, the README images and the screenshot tests.
//
// Guarantees: the same plan, view, step and size give the same PNG bytes (same build and
// Mesa version); every function here may be called from several threads at once (the GL
// work is serialised on one context); bad input throws io::InputError naming the field
// ("view", "size", "step", "tree", "states"), never crashes.
//
// The views (issue 4):
//   top    terrain (footholds, regions, holes), body path, every stance's support polygon
//          faintly, the robot at step K with legs, workspace sectors, support polygon,
//          reduced support polygon and COG; broken and faulty legs red; metres on the axes.
//   3d     perspective view of the robot on the terrain at step K: body, three-link legs
//          (coxa, thigh, shank; the knee from 2-link inverse kinematics in the leg plane),
//          feet, swing trajectories of the transitions up to K.
//   gait   the gait chart (paper Fig. 13): support yellow, swing black, broken red, held up
//          for want of a foothold grey (as the page draws it), legs L1..L6, step numbers.
//   tree   the search tree: node size by visits, colour by value, the committed path
//          highlighted (needs the tree: `hexplan plan --tree`).
//   sheet  top view, gait chart and the metrics on one image, titled with map, method, seed.
#include "plan/plan.h"

#include <optional>
#include <string>
#include <vector>

namespace hexplan::render {

enum class View { Top, ThreeD, Gait, Tree, Sheet };

// "top", "3d", "gait", "tree", "sheet".
const char* view_name(View view);
std::optional<View> view_from_name(const std::string& name);
// As view_from_name, but io::InputError (field "view") listing the names when unknown.
View parse_view(const std::string& name);

// Picture size limits, pixels per side.
constexpr int kMinImageSide = 16;
constexpr int kMaxImageSide = 4096;
// Throws io::InputError (field "size") unless both sides are in [kMinImageSide, kMaxImageSide].
void check_size(int width, int height);
// Parses "WxH" (e.g. "1280x800"); io::InputError naming `field` when malformed or out of range.
std::pair<int, int> parse_size(const std::string& text, const std::string& field = "size");

// Default size of each view (the command's default when --size is not given).
std::pair<int, int> default_size(View view);

// PNG bytes of one view of a plan. tree: the plan's search tree, or null (the tree view
// then throws io::InputError with field "tree"). step: the state index shown, -1 = the
// last state (views without a step ignore it, but it must still be valid).
std::string render_plan_png(const Plan& plan, const std::vector<TreeNodeRecord>* tree, View view, int step,
                            int width, int height);

}  // namespace hexplan::render
