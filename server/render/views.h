#pragma once
// The scenes behind render_plan_png: each fills a Picture (plain draw data) for one view.
// They are separate from rasterisation so that a scene can be built, inspected or composed
// (the sheet is a top view, a gait chart and a metrics panel) without GL.
#include "plan/plan.h"
#include "render/axes.h"
#include "render/draw.h"

#include <string>
#include <vector>

namespace hexplan::render {

// Gait chart (paper Fig. 13) in `area`: one row per leg L1..L6, one column per transition
// k >= 1: support (yellow) when the leg supports transition k; when it is up at the end of k
// and is not a support leg, broken (red) for a broken leg and held up (grey) for a healthy
// one with no foothold it can reach; else swing (black). `step` is outlined.
void draw_gait_chart(Canvas& canvas, const Plan& plan, int step, const Rect& area, const Style& style,
                     const std::string& title);
// The gait chart's cell grid inside `area`: column k-1 is transition k, row i is leg L(i+1).
struct GaitLayout {
  Rect cells;
  double cell_w = 0, cell_h = 0;
  Rect cell(int transition, int leg) const {
    return {cells.x + (transition - 1) * cell_w, cells.y + leg * cell_h, cell_w, cell_h};
  }
};
GaitLayout gait_layout(const Plan& plan, const Rect& area, const Style& style);

// The metrics of the plan's result and of the state shown, as lines of text.
void draw_metrics(Canvas& canvas, const Plan& plan, int step, const Rect& area, const Style& style);

// The search tree: depth to the right, leaves in depth-first order downwards, parents
// centred on their children; node area by visits, colour by value (viridis), the committed
// path (on_plan) drawn on top. Throws io::InputError (field "tree") when the tree is empty
// or malformed (unknown parents, repeated ids, cycles).
void draw_tree(Canvas& canvas, const std::vector<TreeNodeRecord>& tree, const Rect& area, const Style& style,
               const std::string& title);
// Where draw_tree puts things (same validation and errors).
struct TreeLayout {
  PlotFrame frame;            // x: depth, y: leaf row
  std::vector<P> node_px;     // centre of each record's node, pixels
  std::vector<int> parent;    // index of each record's parent, -1 for a root
  Rect color_bar;             // value colour bar: viridis(0) at the bottom, viridis(1) at the top
  double vmin = 0, vmax = 1;  // value range mapped onto the colour bar
  std::uint32_t max_visits = 0;
  int max_depth = 0, leaves = 0;
  double pad = 0;             // px, room kept around the nodes for the largest one
};
TreeLayout tree_layout(const std::vector<TreeNodeRecord>& tree, const Rect& area, const Style& style);
// Radius of a node with this many visits, pixels.
double tree_node_radius(std::uint32_t visits, const Style& style);

// The 3-D view of the plan at `step` filling the whole picture (it sets picture.camera).
void draw_3d(Picture& picture, const Plan& plan, int step, const Style& style, const std::string& title);

// The viridis colour map, t in [0, 1].
Rgba viridis(double t);

}  // namespace hexplan::render
