#pragma once
// The top view (issue 4): the terrain (footholds, regions, holes), the body path, every
// stance's support polygon faintly, and the robot at one step: body, legs, workspace
// sectors, support polygon, reduced support polygon (SM >= BM_min) and COG; broken and
// faulty legs red; metres on both axes (1 m is the same length on both).
#include "plan/plan.h"
#include "render/axes.h"

namespace hexplan::render {

struct TopLayout {
  PlotFrame frame;          // metres -> pixels, equal scale on both axes
  bool legend_box = false;  // legend as a box right of the map (else a row under the title)
  P legend_at;              // the legend's top-right corner (box) or right end (row)
};
// Where the top view of `plan` goes when drawn into `area`: the map bounds and everything
// the plan visits (feet, and the robot's reach around each body position).
TopLayout top_view_layout(const Plan& plan, const Rect& area, const Style& style);

// Draws into `area` with `title` on its first line. step: a state index (resolved).
void draw_top_view(Canvas& canvas, const Plan& plan, int step, const Rect& area, const Style& style,
                   const std::string& title);

}  // namespace hexplan::render
