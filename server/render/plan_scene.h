#pragma once
// What every view of a plan shares: its title, the step to show, the resolved terrain and
// the outlines of map shapes.
#include "plan/plan.h"
#include "terrain/terrain.h"

#include <string>
#include <vector>

namespace hexplan::render {

// "hole · Sliding-MCTS · seed 1 · broken L5" (map, method as the paper names it, seed, and
// the broken legs when there are any).
std::string plan_title(const Plan& plan);

// The state index a view shows: step in 0..states-1, or -1 for the last state. Throws
// io::InputError (field "step") otherwise, and when the plan has no states.
int resolve_step(const Plan& plan, int step);

// The plan's terrain with its start pad (docs/model.md §2): the footholds the planner saw.
Terrain plan_terrain(const Plan& plan);

// A map shape's outline in world metres (circles as `segments`-gons), counter-clockwise.
std::vector<Vec2> shape_outline(const Shape& shape, int segments = 64);

// Feet of the legs in `legs`, in leg order.
std::vector<Vec2> feet_of(const StateRecord& s, LegMask legs);

// How a view paints each leg at state `step`, as the page draws it (web/js/main.js
// currentBroken, web/js/robotdraw.js) and as the gait chart colours it: a broken leg red (a
// leg broken at the start, and a leg broken mid-walk once it is up after its fault step;
// before that it still carries load, docs/model.md §7.3), a healthy leg that is up held up
// for want of a foothold (grey, not a fault of the leg), any other leg as a working one.
struct LegPaint {
  LegMask broken = 0;  // drawn broken: red
  LegMask held = 0;    // up and not broken: held up, grey
};
LegPaint leg_paint(const Plan& plan, int step);

}  // namespace hexplan::render
