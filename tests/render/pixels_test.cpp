// Pixels where the geometry is known: the back end's orientation and colours, text, the
// COG and feet in the top view, every cell of the gait chart, the body in the 3-D view and
// the tree's committed root and colour bar.
#include "io/files.h"
#include "render/canvas.h"
#include "render/gl_raster.h"
#include "render/mesh.h"
#include "render/render.h"
#include "render/style.h"
#include "render/top_view.h"
#include "render/views.h"
#include "plan/planner.h"
#include "robot/robot.h"
#include "test_plans.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hexplan::render::testing {
namespace {

// Largest channel difference between two colours (alpha ignored).
int delta(Rgba a, Rgba b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

::testing::AssertionResult near_color(const Image& img, P at, Rgba want, int tol = 3) {
  const int x = static_cast<int>(std::floor(at.x)), y = static_cast<int>(std::floor(at.y));
  if (x < 0 || y < 0 || x >= img.width || y >= img.height)
    return ::testing::AssertionFailure() << "pixel (" << x << ", " << y << ") is outside the image";
  const Rgba got = img.at(x, y);
  if (delta(got, want) <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "pixel (" << x << ", " << y << ") is (" << int(got.r) << ", " << int(got.g) << ", "
                                       << int(got.b) << "), want (" << int(want.r) << ", " << int(want.g) << ", " << int(want.b) << ")";
}

Rect whole(int w, int h) { return {0, 0, static_cast<double>(w), static_cast<double>(h)}; }

TEST(Raster, PixelRectsLandWhereTheySayTopRowFirst) {
  Picture pic;
  pic.width = 40, pic.height = 30;
  pic.background = rgb(10, 20, 30);
  Canvas cv(pic);
  cv.fill_rect({5, 5, 10, 8}, rgb(255, 0, 0));        // covers pixels x 5..14, y 5..12
  cv.fill_rect({30, 0, 10, 2}, rgb(0, 0, 255));       // top-right corner
  cv.fill_rect({0, 20, 40, 10}, rgb(0, 255, 0, 128)); // half-transparent band at the bottom
  const Image img = rasterize(pic);
  ASSERT_EQ(img.width, 40);
  ASSERT_EQ(img.height, 30);
  EXPECT_TRUE(img.at(0, 0) == rgb(10, 20, 30));
  EXPECT_TRUE(img.at(5, 5) == rgb(255, 0, 0));
  EXPECT_TRUE(img.at(14, 12) == rgb(255, 0, 0));
  EXPECT_TRUE(img.at(15, 12) == rgb(10, 20, 30));
  EXPECT_TRUE(img.at(14, 13) == rgb(10, 20, 30));
  EXPECT_TRUE(img.at(39, 0) == rgb(0, 0, 255));
  EXPECT_TRUE(img.at(39, 2) == rgb(10, 20, 30));
  EXPECT_LE(delta(img.at(20, 25), rgb(5, 138, 15)), 2);  // 50% green over the background
}

TEST(Raster, TextInksItsBoxAndNothingElse) {
  Picture pic;
  pic.width = 120, pic.height = 40;
  Canvas cv(pic);
  const double w = cv.text("L1 m", {10, 28}, {20, rgb(0, 0, 0)});
  EXPECT_GT(w, 30);
  EXPECT_LT(w, 60);
  EXPECT_NEAR(w, text_width("L1 m", 20), 1e-9);
  const Image img = rasterize(pic);
  int dark_inside = 0, dark_outside = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const bool inside = x >= 9 && x <= 10 + w + 1 && y >= 28 - 20 && y <= 28 + 5;
      if (img.at(x, y).r < 128) (inside ? dark_inside : dark_outside)++;
    }
  EXPECT_GT(dark_inside, 40);
  EXPECT_EQ(dark_outside, 0);
}

TEST(TopView, CogFeetAndBackgroundAreWhereThePlanPutsThem) {
  const Plan& plan = stored_plan("hole-sliding-broken5").plan;
  const int w = 800, h = 420;
  const Image img = decode_png(render_plan_png(plan, nullptr, View::Top, -1, w, h));
  const Style st = Style::for_size(w, h);
  const PlotFrame f = top_view_layout(plan, whole(w, h), st).frame;
  EXPECT_TRUE(near_color(img, {0.5, 0.5}, colors::background, 0));
  EXPECT_TRUE(near_color(img, {w - 0.5, h - 0.5}, colors::background, 0));
  const StateRecord& s = plan.states.back();
  EXPECT_TRUE(near_color(img, f.to_px(s.body.x(), s.body.y()), colors::cog));
  // L1 stands on the ground: a dark foot. L5 is broken: a hollow red foot (white inside).
  const Vec2& l1 = s.feet[0];
  EXPECT_TRUE(near_color(img, f.to_px(l1.x(), l1.y()), colors::leg));
  const Vec2& l5 = s.feet[4];
  const P l5_px = f.to_px(l5.x(), l5.y());
  EXPECT_TRUE(near_color(img, l5_px, rgb(255, 255, 255)));
  // Left of the foot (the leg comes in from above): a red ring at the foot radius.
  const double ppm = f.plot.w / (f.x1 - f.x0), r = std::max(3.0 * st.scale, plan.robot.foot_radius * ppm);
  int red = 0;
  for (double dx = -r - 2; dx <= -r + 2; dx += 1) red += near_color(img, {l5_px.x + dx, l5_px.y}, colors::fault, 60) ? 1 : 0;
  EXPECT_GE(red, 1) << "no red ring around the broken foot";
  // Inside the hole (x 3..5.5, y 0.45..2.5) far from any polygon: the no-foothold colour.
  EXPECT_TRUE(near_color(img, f.to_px(4.25, 2.2), colors::void_ground));
  // On the region, between grid points: the region colour.
  EXPECT_TRUE(near_color(img, f.to_px(9.55, -2.25), colors::region));
}

TEST(GaitView, EveryCellHasTheColourOfItsLegState) {
  const Plan& plan = stored_plan("hole-sliding-broken5").plan;
  const int w = 800, h = 260;
  const Image img = decode_png(render_plan_png(plan, nullptr, View::Gait, -1, w, h));
  const GaitLayout g = gait_layout(plan, whole(w, h), Style::for_size(w, h));
  // Per colour, bounds on its pixel count derived from the geometry: a cell (g.cell, less a
  // white gap of at most max(1, round(scale)) px on each side) covers at least the pixels
  // lying wholly inside the cell shrunk by that gap, and at most the pixels the whole cell
  // touches.
  // As the page draws it (web/js/gaitchart.js): a leg held up for want of a foothold grey,
  // a broken one red.
  const Rgba palette[4] = {colors::gait_support, colors::gait_swing, colors::gait_fault, colors::gait_held};
  long inner[4] = {0, 0, 0, 0}, outer[4] = {0, 0, 0, 0};
  const double gap = std::max(1.0, std::round(Style::for_size(w, h).scale));
  auto inside = [](double a0, double a1) { return std::max(0L, static_cast<long>(std::floor(a1)) - static_cast<long>(std::ceil(a0))); };
  auto touched = [](double a0, double a1) { return std::max(0L, static_cast<long>(std::ceil(a1)) - static_cast<long>(std::floor(a0))); };
  for (std::size_t k = 1; k < plan.states.size(); ++k) {
    const StateRecord& s = plan.states[k];
    for (int leg = 0; leg < kLegs; ++leg) {
      // Paper Fig. 13: support yellow; up at the end and not support: red when the leg is
      // broken (at the start or by a fault before transition k), grey when it is healthy and
      // held up for want of a foothold; else swing black.
      const bool sup = s.support && has_leg(*s.support, leg);
      const bool up = !has_leg(s.contact, leg);
      const bool broken = has_leg(plan.faults.at(static_cast<int>(k) - 1), leg);
      const int cls = sup ? 0 : up ? (broken ? 2 : 3) : 1;
      const Rect c = g.cell(static_cast<int>(k), leg);
      EXPECT_TRUE(near_color(img, {c.cx(), c.cy()}, palette[cls], 0)) << "transition " << k << ", L" << leg + 1;
      inner[cls] += inside(c.x + gap, c.right() - gap) * inside(c.y + gap, c.bottom() - gap);
      outer[cls] += touched(c.x, c.right()) * touched(c.y, c.bottom());
    }
  }
  // The pixels of the rendered chart area with exactly each colour.
  long count[4] = {0, 0, 0, 0};
  for (int y = static_cast<int>(std::floor(g.cells.y)); y < static_cast<int>(std::ceil(g.cells.bottom())); ++y)
    for (int x = static_cast<int>(std::floor(g.cells.x)); x < static_cast<int>(std::ceil(g.cells.right())); ++x)
      for (int c = 0; c < 4; ++c) count[c] += img.at(x, y) == palette[c] ? 1 : 0;
  const char* name[4] = {"support", "swing", "broken", "held up"};
  for (int c = 0; c < 4; ++c) {
    EXPECT_GT(inner[c], 0) << name[c];  // the plan has cells of every kind
    EXPECT_GE(count[c], inner[c]) << name[c] << " pixels";
    EXPECT_LE(count[c], outer[c]) << name[c] << " pixels";
  }
}

TEST(View3d, BodyTopAndSkyHaveTheirColours) {
  const Plan& plan = stored_plan("hole-sliding-broken5").plan;
  const int step = 26;
  Picture pic;
  pic.width = 640, pic.height = 400;
  draw_3d(pic, plan, step, Style::for_size(640, 400), "3-D test");
  const Image img = rasterize(pic);
  const StateRecord& s = plan.states[step];
  const auto body_top = project(pic.camera, pic.viewport, Vec3(s.body.x(), s.body.y(), plan.robot.body_height + 0.06));
  ASSERT_TRUE(body_top.has_value());
  Batch scratch;
  const Mesh mesh(scratch);
  const Rgba top = mesh.shade(mix(colors::body, rgb(255, 255, 255), 0.25), Vec3::UnitZ());
  EXPECT_TRUE(near_color(img, *body_top, top));
  // Top-left: the sky under the title band (white at 170/255 over the sky's top colour).
  EXPECT_TRUE(near_color(img, {0.5, 0.5}, rgb(235, 241, 247), 3));
  // The broken leg's foot hangs in the air, red.
  const Vec2& l5 = s.feet[4];
  const auto foot = project(pic.camera, pic.viewport, Vec3(l5.x(), l5.y(), std::max(plan.robot.swing_clearance, 0.2) + plan.robot.foot_radius));
  ASSERT_TRUE(foot.has_value());
  EXPECT_LE(delta(img.at(static_cast<int>(foot->x), static_cast<int>(foot->y)), colors::fault), 40);
}

// A healthy leg held up for want of a foothold is grey in the top and 3-D views and a
// broken leg red, as the page (web/js/robotdraw.js) and the gait chart paint them. The plan:
// the free gait across `hole` with L5 broken (extended preset), planned afresh, and the
// stored Sliding-MCTS plan of the same (tests/golden/plans); the step and the legs come from
// each plan (the first step where a leg that is not broken is up, and a broken leg is up:
// L2 over the hole).
struct HeldAndBroken {
  int step = -1, held = -1, broken = -1;
};
HeldAndBroken find_held_and_broken(const Plan& plan) {
  for (std::size_t k = 0; k < plan.states.size(); ++k) {
    const StateRecord& s = plan.states[k];
    const LegMask broken = plan.faults.at(static_cast<int>(k));
    HeldAndBroken f;
    for (int leg = 0; leg < kLegs; ++leg) {
      const bool up = !has_leg(s.contact, leg);
      if (up && !has_leg(broken, leg) && f.held < 0) f.held = leg;
      if (up && has_leg(broken, leg) && f.broken < 0) f.broken = leg;
    }
    if (f.held >= 0 && f.broken >= 0) {
      f.step = static_cast<int>(k);
      return f;
    }
  }
  return {};
}

const Plan& hole_free_gait_broken5() {
  static const Plan plan = [] {
    PlanRequest rq;
    rq.map = io::load_map("hole");
    rq.robot = io::load_robot("elspider");
    rq.method = Method::FreeGait;
    rq.params = preset_params("extended");  // the server's and the CLI's (the paper's stops at step 2)
    rq.broken = leg_bit(4);
    rq.seed = 1;
    return make_plan(rq);
  }();
  return plan;
}

// Is the pixel a shade of `c` (the 3-D view lights a colour by a factor in [0.52, 1])?
bool lit_shade_of(Rgba got, Rgba c) {
  for (double k = 0.52; k <= 1.0 + 1e-9; k += 0.01) {
    const Rgba want = rgb(static_cast<int>(std::lround(c.r * k)), static_cast<int>(std::lround(c.g * k)), static_cast<int>(std::lround(c.b * k)));
    if (delta(got, want) <= 6) return true;
  }
  return false;
}

void check_top_view_leg_colours(const Plan& plan) {
  const HeldAndBroken f = find_held_and_broken(plan);
  ASSERT_GE(f.step, 0) << "the plan has no step with a healthy leg held up and a broken leg up";
  ASSERT_NE(f.held, 4);
  EXPECT_EQ(f.broken, 4);
  const int w = 1000, h = 520;
  const Image img = decode_png(render_plan_png(plan, nullptr, View::Top, f.step, w, h));
  const Style st = Style::for_size(w, h);
  const PlotFrame fr = top_view_layout(plan, whole(w, h), st).frame;
  const Robot robot(plan.robot);
  const StateRecord& s = plan.states[static_cast<std::size_t>(f.step)];
  // Each leg is drawn hip -> coxa end -> foot in its colour: a point of the coxa-end -> foot
  // segment, and the ring around the foot (hollow: white inside).
  auto leg_pixels = [&](int leg, Rgba want, const char* what) {
    const Vec2 ce = robot.to_world(s.body, s.yaw, robot.coxa_end_body(leg));
    const Vec2& foot = s.feet[static_cast<std::size_t>(leg)];
    int hits = 0, tried = 0;
    for (double t : {0.3, 0.4, 0.5, 0.6}) {
      const Vec2 q = ce + t * (foot - ce);
      ++tried;
      hits += near_color(img, fr.to_px(q.x(), q.y()), want, 12) ? 1 : 0;
    }
    EXPECT_GE(hits, tried - 1) << what << " L" << leg + 1 << " at step " << f.step << ": its leg line is not that colour";
    const P foot_px = fr.to_px(foot.x(), foot.y());
    EXPECT_TRUE(near_color(img, foot_px, rgb(255, 255, 255), 3)) << what << " L" << leg + 1 << ": a hollow foot";
    const double ppm = fr.plot.w / (fr.x1 - fr.x0), r = std::max(3.0 * st.scale, plan.robot.foot_radius * ppm);
    int ring = 0;
    for (double dx = -r - 2; dx <= -r + 2; dx += 1) ring += near_color(img, {foot_px.x + dx, foot_px.y}, want, 40) ? 1 : 0;
    EXPECT_GE(ring, 1) << what << " L" << leg + 1 << ": no ring of that colour around the foot";
  };
  leg_pixels(f.held, colors::held, "held up");
  leg_pixels(f.broken, colors::fault, "broken");
}

TEST(LegColours, HeldUpGreyAndBrokenRedInTheTopView) {
  {
    SCOPED_TRACE("free gait, hole, L5 broken");
    check_top_view_leg_colours(hole_free_gait_broken5());
  }
  {
    SCOPED_TRACE("stored plan hole-sliding-broken5");
    check_top_view_leg_colours(stored_plan("hole-sliding-broken5").plan);
  }
  // the two colours are the gait chart's (and the page's chart) for those legs
  EXPECT_TRUE(colors::held == colors::gait_held);
  EXPECT_TRUE(colors::fault == colors::gait_fault);
}

void check_3d_leg_colours(const Plan& plan) {
  const HeldAndBroken f = find_held_and_broken(plan);
  ASSERT_GE(f.step, 0);
  Picture pic;
  pic.width = 960, pic.height = 600;
  draw_3d(pic, plan, f.step, Style::for_size(pic.width, pic.height), "3-D leg colours");
  const Image img = rasterize(pic);
  const StateRecord& s = plan.states[static_cast<std::size_t>(f.step)];
  // An up foot hangs at its virtual foothold, lifted clear of the ground; the sphere there
  // and the pixels around its centre are lit shades of the leg's colour.
  auto foot_is = [&](int leg, Rgba want, Rgba not_want, const char* what) {
    const Vec2& p = s.feet[static_cast<std::size_t>(leg)];
    const auto c = project(pic.camera, pic.viewport, Vec3(p.x(), p.y(), std::max(plan.robot.swing_clearance, 0.2) + plan.robot.foot_radius));
    ASSERT_TRUE(c.has_value());
    int yes = 0, no = 0;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Rgba got = img.at(static_cast<int>(c->x) + dx, static_cast<int>(c->y) + dy);
        yes += lit_shade_of(got, want) ? 1 : 0;
        no += lit_shade_of(got, not_want) ? 1 : 0;
      }
    EXPECT_GE(yes, 5) << what << " L" << leg + 1 << " at step " << f.step << ": its foot is not that colour";
    EXPECT_EQ(no, 0) << what << " L" << leg + 1 << " at step " << f.step;
  };
  foot_is(f.held, colors::held, colors::fault, "held up");
  foot_is(f.broken, colors::fault, colors::held, "broken");
}

TEST(LegColours, HeldUpGreyAndBrokenRedInThe3dView) {
  {
    SCOPED_TRACE("free gait, hole, L5 broken");
    check_3d_leg_colours(hole_free_gait_broken5());
  }
  {
    SCOPED_TRACE("stored plan hole-sliding-broken5");
    check_3d_leg_colours(stored_plan("hole-sliding-broken5").plan);
  }
}

TEST(TreeView, CommittedRootAndColourBar) {
  const StoredPlan& sp = stored_plan("trenches-sliding-tree");
  ASSERT_FALSE(sp.tree.empty());
  const int w = 800, h = 500;
  const Image img = decode_png(render_plan_png(sp.plan, &sp.tree, View::Tree, -1, w, h));
  const TreeLayout t = tree_layout(sp.tree, whole(w, h), Style::for_size(w, h));
  ASSERT_EQ(t.node_px.size(), sp.tree.size());
  EXPECT_EQ(t.parent[0], -1);
  EXPECT_TRUE(sp.tree[0].on_plan);
  // The committed path leaves the root towards its committed child, drawn over everything.
  std::size_t child = 0;
  for (std::size_t i = 1; i < sp.tree.size(); ++i)
    if (t.parent[i] == 0 && sp.tree[i].on_plan) child = i;
  ASSERT_NE(child, 0u);
  const P mid{(t.node_px[0].x + t.node_px[child].x) / 2, (t.node_px[0].y + t.node_px[child].y) / 2};
  EXPECT_TRUE(near_color(img, mid, rgb(255, 127, 14), 2));
  const Rect& bar = t.color_bar;
  EXPECT_TRUE(near_color(img, {bar.cx(), bar.bottom() - 1.5}, viridis(0.5 / 64), 2));
  EXPECT_TRUE(near_color(img, {bar.cx(), bar.y + 1.5}, viridis(63.5 / 64), 2));
  EXPECT_TRUE(near_color(img, {0.5, h - 0.5}, colors::background, 0));
}

TEST(TreeView, LayoutPutsChildrenRightOfParentsAndLeavesInRows) {
  // root 0 -> {1 (committed), 2}; 1 -> {3}. Depth grows to the right; the committed child
  // sits level with the root.
  std::vector<TreeNodeRecord> tree(4);
  for (std::uint32_t i = 0; i < 4; ++i) tree[i].id = i, tree[i].visits = 1, tree[i].value = i * 0.1;
  tree[1].parent = 0, tree[2].parent = 0, tree[3].parent = 1;
  tree[0].on_plan = tree[1].on_plan = true;
  const TreeLayout t = tree_layout(tree, whole(400, 300), Style::for_size(400, 300));
  EXPECT_EQ(t.max_depth, 2);
  EXPECT_EQ(t.leaves, 2);
  EXPECT_LT(t.node_px[0].x, t.node_px[1].x);
  EXPECT_LT(t.node_px[1].x, t.node_px[3].x);
  EXPECT_DOUBLE_EQ(t.node_px[1].x, t.node_px[2].x);
  EXPECT_DOUBLE_EQ(t.node_px[0].y, t.node_px[1].y);
  EXPECT_NE(t.node_px[1].y, t.node_px[2].y);
}

// A plan made here by the planner library (not a stored file): the tripod gait on flat
// ground. Its COG is where the top view says, and the picture is the same twice.
TEST(FreshPlan, TripodOnFlatGroundRendersItsCog) {
  PlanRequest rq;
  rq.map = io::load_map("flat");
  rq.robot = io::load_robot("elspider");
  rq.method = Method::Tripod;
  rq.seed = 1;
  const Plan plan = make_plan(rq);
  ASSERT_GE(plan.states.size(), 5u);
  const int w = 640, h = 360, k = 4;
  const std::string png = render_plan_png(plan, nullptr, View::Top, k, w, h);
  EXPECT_EQ(png, render_plan_png(plan, nullptr, View::Top, k, w, h));
  const Image img = decode_png(png);
  const PlotFrame f = top_view_layout(plan, whole(w, h), Style::for_size(w, h)).frame;
  const Vec2& body = plan.states[k].body;
  EXPECT_TRUE(near_color(img, f.to_px(body.x(), body.y()), colors::cog));
  // The tripod moves: step 4's COG is not where the start's was.
  EXPECT_GT((plan.states[k].body - plan.states[0].body).norm(), 0.05);
}

TEST(Text, Utf8DecodesAndUnknownCodePointsDrawAsQuestionMarks) {
  EXPECT_EQ(decode_utf8("a\u00b7\u2212"), (std::u32string{U'a', 0xB7, 0x2212}));
  EXPECT_EQ(decode_utf8("\xff"), std::u32string{0xFFFD});
  EXPECT_EQ(decode_utf8("\xe2\x88"), (std::u32string{0xFFFD, 0xFFFD}));  // truncated sequence
  const GlyphAtlas& a = glyph_atlas(14);
  EXPECT_EQ(&a.glyph(0x4E2D), &a.glyph(U'?'));  // a CJK character is not in the atlas
  EXPECT_NE(&a.glyph(0x2212), &a.glyph(U'?'));  // the minus sign is
  EXPECT_GT(a.cap_height, 8);
  EXPECT_LT(a.cap_height, 12);
}

TEST(Text, WrapsAtSpacesAndEllipsizesWhatDoesNotFit) {
  const std::string s = "stuck (the robot cannot stand: no support state is feasible)";
  const double w = text_width("the robot cannot", 12);
  const std::vector<std::string> lines = wrap_text(s, 12, w);
  ASSERT_GE(lines.size(), 4u);
  std::string joined;
  for (const std::string& l : lines) {
    EXPECT_LE(text_width(l, 12), w) << l;
    joined += (joined.empty() ? "" : " ") + l;
  }
  EXPECT_EQ(joined, s);  // nothing lost, breaks only at spaces
  EXPECT_EQ(wrap_text("short", 12, 500), std::vector<std::string>{"short"});
  const std::string e = ellipsize(s, 12, 80);
  EXPECT_LE(text_width(e, 12), 80);
  EXPECT_EQ(e.substr(e.size() - 3), "\u2026");
  EXPECT_EQ(s.rfind(e.substr(0, e.size() - 3), 0), 0u);  // a prefix of the text
  EXPECT_EQ(ellipsize("fits", 12, 100), "fits");
}

}  // namespace
}  // namespace hexplan::render::testing
