// The search-tree view: a layered drawing (depth to the right, leaves in depth-first order
// downwards) with node area by visits, colour by value and the committed path on top.
#include "io/json_codec.h"
#include "render/views.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

namespace hexplan::render {

Rgba viridis(double t) {
  static constexpr std::array<Rgba, 9> kStops = {rgb(68, 1, 84),    rgb(71, 44, 122),  rgb(59, 81, 139),
                                                 rgb(44, 113, 142), rgb(33, 144, 141), rgb(39, 173, 129),
                                                 rgb(92, 200, 99),  rgb(170, 220, 50), rgb(253, 231, 37)};
  if (!std::isfinite(t)) t = 0;
  t = std::clamp(t, 0.0, 1.0) * (kStops.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(t), kStops.size() - 2);
  return mix(kStops[i], kStops[i + 1], t - static_cast<double>(i));
}

namespace {

constexpr std::uint32_t kNone = 0xFFFFFFFFu;
const Rgba kPathColor = rgb(255, 127, 14);

struct Layout {
  std::vector<int> parent;  // index of the parent, -1 for a root
  std::vector<double> x, y; // depth, leaf position
  int max_depth = 0, leaves = 0;
};

// Validates the parent links and lays the tree out; InputError on a malformed tree.
Layout layout(const std::vector<TreeNodeRecord>& tree) {
  const int n = static_cast<int>(tree.size());
  std::unordered_map<std::uint32_t, int> index;
  index.reserve(tree.size());
  for (int i = 0; i < n; ++i)
    if (!index.emplace(tree[static_cast<std::size_t>(i)].id, i).second)
      throw io::InputError("tree", "node id " + std::to_string(tree[static_cast<std::size_t>(i)].id) + " appears twice");
  Layout L;
  L.parent.assign(static_cast<std::size_t>(n), -1);
  std::vector<std::vector<int>> children(static_cast<std::size_t>(n));
  std::vector<int> roots;
  for (int i = 0; i < n; ++i) {
    const TreeNodeRecord& r = tree[static_cast<std::size_t>(i)];
    if (r.parent == kNone) {
      roots.push_back(i);
      continue;
    }
    const auto it = index.find(r.parent);
    if (it == index.end())
      throw io::InputError("tree", "node " + std::to_string(r.id) + ": parent " + std::to_string(r.parent) + " is not in the tree");
    L.parent[static_cast<std::size_t>(i)] = it->second;
    children[static_cast<std::size_t>(it->second)].push_back(i);  // ascending index = record order
  }
  // The committed child goes in the middle of its siblings, so that the committed path
  // runs straight through the middle of the drawing with the alternatives on both sides.
  for (auto& ch : children) {
    const auto it = std::find_if(ch.begin(), ch.end(), [&](int c) { return tree[static_cast<std::size_t>(c)].on_plan; });
    if (it == ch.end()) continue;
    const int c = *it;
    ch.erase(it);
    ch.insert(ch.begin() + static_cast<std::ptrdiff_t>((ch.size() + 1) / 2), c);  // index n/2 of n
  }
  if (roots.empty()) throw io::InputError("tree", "no root (every node has a parent: the links form a cycle)");
  L.x.assign(static_cast<std::size_t>(n), 0);
  L.y.assign(static_cast<std::size_t>(n), 0);
  // Iterative depth-first walk: leaves take consecutive rows; a parent is centred on its
  // first and last child once both are placed (post-order).
  int visited = 0;
  struct Frame {
    int node;
    std::size_t next;
  };
  std::vector<Frame> stack;
  for (int root : roots) {
    stack.push_back({root, 0});
    L.x[static_cast<std::size_t>(root)] = 0;
    ++visited;
    while (!stack.empty()) {
      Frame& f = stack.back();
      const auto& ch = children[static_cast<std::size_t>(f.node)];
      if (f.next < ch.size()) {
        const int c = ch[f.next++];
        L.x[static_cast<std::size_t>(c)] = L.x[static_cast<std::size_t>(f.node)] + 1;
        L.max_depth = std::max(L.max_depth, static_cast<int>(L.x[static_cast<std::size_t>(c)]));
        ++visited;
        stack.push_back({c, 0});
        continue;
      }
      double& y = L.y[static_cast<std::size_t>(f.node)];
      if (ch.empty()) {
        y = L.leaves++;
      } else if (tree[static_cast<std::size_t>(f.node)].on_plan && tree[static_cast<std::size_t>(ch[ch.size() / 2])].on_plan) {
        y = L.y[static_cast<std::size_t>(ch[ch.size() / 2])];  // level with the committed child
      } else {
        y = (L.y[static_cast<std::size_t>(ch.front())] + L.y[static_cast<std::size_t>(ch.back())]) / 2;
      }
      stack.pop_back();
    }
  }
  if (visited != n) throw io::InputError("tree", "the parent links form a cycle (" + std::to_string(n - visited) + " nodes unreachable from a root)");
  return L;
}

double node_radius(std::uint32_t visits, const Style& st) {
  return st.scale * (0.9 + 1.05 * std::log2(1.0 + visits));
}

}  // namespace

TreeLayout tree_layout(const std::vector<TreeNodeRecord>& tree, const Rect& area, const Style& st) {
  if (tree.empty()) throw io::InputError("tree", "the search tree is empty");
  const Layout L = layout(tree);
  TreeLayout t;
  t.parent = L.parent;
  t.max_depth = L.max_depth;
  t.leaves = L.leaves;
  t.vmin = t.vmax = tree[0].value;
  for (const auto& r : tree) {
    t.vmin = std::min(t.vmin, r.value), t.vmax = std::max(t.vmax, r.value);
    t.max_visits = std::max(t.max_visits, r.visits);
  }
  if (t.vmax - t.vmin < 1e-12) t.vmax = t.vmin + 1;
  // Plot: depth on x; the colour bar and its numbers take a strip on the right.
  const double bar_w = st.px_of(14), bar_gap = st.px_of(12), bar_text = st.px_small * 3.2 + st.px * 1.6;
  const double top = st.px_title * 1.7 + st.px_small * 1.9;
  const double pad = node_radius(t.max_visits, st);
  t.pad = pad;
  PlotFrame& f = t.frame;
  f.plot = area.inset(st.px_of(16) + pad, top + pad, st.px_of(14) + bar_w + bar_gap + bar_text + pad, axes_bottom_margin(st, true) + pad);
  f.x0 = 0, f.x1 = std::max(1, L.max_depth);
  f.y0 = 0, f.y1 = std::max(1, L.leaves - 1);
  t.node_px.resize(tree.size());
  for (std::size_t i = 0; i < tree.size(); ++i) t.node_px[i] = f.to_px(L.x[i], f.y1 - L.y[i]);
  t.color_bar = {f.plot.right() + pad + bar_gap, f.plot.y - pad, bar_w, f.plot.h + 2 * pad};
  return t;
}

double tree_node_radius(std::uint32_t visits, const Style& style) { return node_radius(visits, style); }

void draw_tree(Canvas& cv, const std::vector<TreeNodeRecord>& tree, const Rect& area, const Style& st, const std::string& title) {
  const TreeLayout t = tree_layout(tree, area, st);
  const std::size_t n = tree.size();
  std::size_t on_plan = 0;
  for (const auto& r : tree) on_plan += r.on_plan ? 1 : 0;

  // Header: title, then a line of counts and the size legend.
  cv.text(title, {area.x + st.px_of(8), area.y + st.px_title * 0.85}, {st.px_title, colors::ink, Align::Left, VAlign::Middle});
  const double y2 = area.y + st.px_title * 1.7 + st.px_small * 0.7;
  cv.text(std::to_string(n) + " nodes, depth " + std::to_string(t.max_depth) + ", " + std::to_string(t.leaves) +
              " leaves; committed path: " + std::to_string(on_plan) + " nodes",
          {area.x + st.px_of(8), y2}, {st.px_small, colors::muted, Align::Left, VAlign::Middle});
  {
    // Sizes 1, 10, 100, ... up to the first power of ten at or above the most visits.
    std::vector<std::uint32_t> sizes = {1};
    while (sizes.back() < t.max_visits && sizes.size() < 7) sizes.push_back(sizes.back() * 10);
    std::reverse(sizes.begin(), sizes.end());
    double x = area.right() - st.px_of(14);
    const TextStyle ts{st.px_small, colors::ink, Align::Right, VAlign::Middle};
    for (std::uint32_t v : sizes) {
      const double r = node_radius(v, st);
      cv.disc({x - r, y2}, r, rgb(160, 160, 160));
      x -= 2 * r + st.px_of(4);
      x -= cv.text(std::to_string(v), {x, y2}, ts) + st.px_of(10);
    }
    cv.text("visits:", {x, y2}, ts);
  }
  const PlotFrame& f = t.frame;
  if (f.plot.w < 2 || f.plot.h < 2) return;

  const double edge_w = std::max(0.6, 0.7 * st.scale);
  for (std::size_t i = 0; i < n; ++i)
    if (t.parent[i] >= 0) cv.line(t.node_px[static_cast<std::size_t>(t.parent[i])], t.node_px[i], edge_w, rgb(120, 120, 120, 90));
  // Nodes, few visits first so that the well-visited ones stay visible.
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return tree[a].visits < tree[b].visits; });
  for (std::size_t i : order) cv.disc(t.node_px[i], node_radius(tree[i].visits, st), viridis((tree[i].value - t.vmin) / (t.vmax - t.vmin)));
  // The committed path on top.
  for (std::size_t i = 0; i < n; ++i)
    if (tree[i].on_plan && t.parent[i] >= 0 && tree[static_cast<std::size_t>(t.parent[i])].on_plan)
      cv.line(t.node_px[static_cast<std::size_t>(t.parent[i])], t.node_px[i], 2.2 * st.line, kPathColor);
  for (std::size_t i = 0; i < n; ++i)
    if (tree[i].on_plan) cv.ring(t.node_px[i], node_radius(tree[i].visits, st) + st.line, st.line, kPathColor);

  AxesSpec axes;
  axes.x_label = "depth (transitions from the first root)";
  axes.grid = false;
  axes.y_numbers = false;
  axes.y_ticks = 0;
  axes.x_ticks = std::max(2, static_cast<int>(f.plot.w / (st.px_small * 7.0)));
  PlotFrame framed = f;
  framed.plot = f.plot.inset(-t.pad);
  framed.x0 = f.x0 - t.pad / f.plot.w * (f.x1 - f.x0);
  framed.x1 = f.x1 + t.pad / f.plot.w * (f.x1 - f.x0);
  draw_frame(cv, framed, axes, st);

  // Colour bar for value.
  const Rect& bar = t.color_bar;
  const int bands = 64;
  for (int i = 0; i < bands; ++i) {
    const double t0 = static_cast<double>(i) / bands;
    cv.fill_rect({bar.x, bar.bottom() - bar.h * (t0 + 1.0 / bands), bar.w, bar.h / bands + 0.5}, viridis(t0 + 0.5 / bands));
  }
  PlotFrame bf;
  bf.plot = bar;
  bf.x0 = 0, bf.x1 = 1, bf.y0 = t.vmin, bf.y1 = t.vmax;
  const double step = nice_step(t.vmin, t.vmax, 5);
  for (double v : nice_ticks(t.vmin, t.vmax, 5)) {
    const double y = bf.to_px(0, v).y;
    cv.fill_rect({bar.right(), y - 0.5, st.px_of(4), std::max(1.0, st.scale)}, colors::ink);
    cv.text(format_tick(v, step), {bar.right() + st.px_of(6), y}, {st.px_small, colors::ink, Align::Left, VAlign::Middle});
  }
  TextStyle label{st.px, colors::ink, Align::Center, VAlign::Top};
  label.vertical = true;
  cv.text("value", {bar.right() + st.px_of(8) + st.px_small * 3.2, bar.cy()}, label);
}

}  // namespace hexplan::render
