// Bad input gives a clear error naming what is wrong, never a crash: the library's checks
// and the `hexplan render` command.
#include "cli/commands.h"
#include "io/files.h"
#include "render/image.h"
#include "render/plan_scene.h"
#include "render/render.h"
#include "render/views.h"
#include "test_plans.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace hexplan::render::testing {
namespace {

namespace fs = std::filesystem;

// The field of the io::InputError that f throws ("" when it throws nothing).
template <typename F>
std::string error_field(F f) {
  try {
    f();
  } catch (const io::InputError& e) {
    return e.field();
  }
  return "";
}

const Plan& hole() { return stored_plan("hole-sliding-broken5").plan; }

TEST(RenderInput, ViewsParseByName) {
  EXPECT_EQ(parse_view("top"), View::Top);
  EXPECT_EQ(parse_view("3d"), View::ThreeD);
  EXPECT_EQ(parse_view("gait"), View::Gait);
  EXPECT_EQ(parse_view("tree"), View::Tree);
  EXPECT_EQ(parse_view("sheet"), View::Sheet);
  EXPECT_STREQ(view_name(View::ThreeD), "3d");
  EXPECT_FALSE(view_from_name("Top").has_value());
  EXPECT_EQ(error_field([] { parse_view("side"); }), "view");
}

TEST(RenderInput, SizesOutsideTheLimitsAreRefused) {
  EXPECT_EQ(parse_size("1280x800"), std::make_pair(1280, 800));
  EXPECT_EQ(parse_size("16X4096"), std::make_pair(16, 4096));
  for (const char* bad : {"", "1280", "x800", "1280x", "15x800", "1280x4097", "-5x10", "12.5x80", "1e3x100", "99999999x1"})
    EXPECT_EQ(error_field([&] { parse_size(bad, "--size"); }), "--size") << bad;
  EXPECT_EQ(error_field([] { render_plan_png(hole(), nullptr, View::Top, -1, 15, 100); }), "size");
  EXPECT_EQ(error_field([] { render_plan_png(hole(), nullptr, View::Top, -1, 100, 5000); }), "size");
}

TEST(RenderInput, StepsOutsideThePlanAreRefused) {
  const int n = static_cast<int>(hole().states.size());
  EXPECT_EQ(resolve_step(hole(), -1), n - 1);
  EXPECT_EQ(resolve_step(hole(), 0), 0);
  EXPECT_EQ(error_field([&] { render_plan_png(hole(), nullptr, View::Top, n, 64, 64); }), "step");
  EXPECT_EQ(error_field([&] { render_plan_png(hole(), nullptr, View::Gait, -2, 64, 64); }), "step");
  Plan empty = hole();
  empty.states.clear();
  EXPECT_EQ(error_field([&] { render_plan_png(empty, nullptr, View::Sheet, -1, 64, 64); }), "states");
}

TEST(RenderInput, TreeViewNeedsAWellFormedTree) {
  EXPECT_EQ(error_field([] { render_plan_png(hole(), nullptr, View::Tree, -1, 200, 100); }), "tree");
  std::vector<TreeNodeRecord> none;
  EXPECT_EQ(error_field([&] { render_plan_png(hole(), &none, View::Tree, -1, 200, 100); }), "tree");
  std::vector<TreeNodeRecord> t(3);
  for (std::uint32_t i = 0; i < 3; ++i) t[i].id = i;
  t[1].parent = 0, t[2].parent = 7;  // parent 7 does not exist
  EXPECT_EQ(error_field([&] { render_plan_png(hole(), &t, View::Tree, -1, 200, 100); }), "tree");
  t[2].parent = 1, t[1].id = 2;      // two nodes with id 2
  EXPECT_EQ(error_field([&] { render_plan_png(hole(), &t, View::Tree, -1, 200, 100); }), "tree");
  t[1].id = 1, t[0].parent = 2;      // 0 -> 2 -> 1 -> 0: no root
  EXPECT_EQ(error_field([&] { render_plan_png(hole(), &t, View::Tree, -1, 200, 100); }), "tree");
  t[0].parent = 0xFFFFFFFFu;
  EXPECT_EQ(decode_png(render_plan_png(hole(), &t, View::Tree, -1, 200, 100)).width, 200);
  // A root plus a separate cycle 1 -> 2 -> 1.
  t[1].parent = 2, t[2].parent = 1;
  EXPECT_EQ(error_field([&] { render_plan_png(hole(), &t, View::Tree, -1, 200, 100); }), "tree");
}

// Every view at the smallest size draws without error (nothing to read, nothing broken).
TEST(RenderInput, TinyPicturesStillRender) {
  const StoredPlan& sp = stored_plan("trenches-sliding-tree");
  for (View v : {View::Top, View::ThreeD, View::Gait, View::Tree, View::Sheet}) {
    const Image img = decode_png(render_plan_png(sp.plan, &sp.tree, v, -1, 16, 16));
    EXPECT_EQ(img.width, 16) << view_name(v);
  }
}

class RenderCommand : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hexplan-render-test-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    plan_ = (golden_plans() / "hole-sliding-broken5.json").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  static fs::path golden_plans() {
    const char* root = std::getenv("HEXPLAN_ROOT");
    return fs::path(root && *root ? root : HEXPLAN_SOURCE_ROOT) / "tests" / "golden" / "plans";
  }
  std::string out(const char* name) const { return (dir_ / name).string(); }
  fs::path dir_;
  std::string plan_;
};

TEST_F(RenderCommand, WritesThePngItWasAskedFor) {
  EXPECT_EQ(cli::render_command({"--plan", plan_, "--view", "gait", "--size=320x120", "--step", "5", "--out", out("g.png")}), 0);
  const Image img = decode_png(io::read_file(out("g.png")));
  EXPECT_EQ(img.width, 320);
  EXPECT_EQ(img.height, 120);
  // Defaults: the sheet at 1280x800.
  EXPECT_EQ(cli::render_command({"--plan", plan_, "--out", out("s.png")}), 0);
  const Image sheet = decode_png(io::read_file(out("s.png")));
  EXPECT_EQ(sheet.width, 1280);
  EXPECT_EQ(sheet.height, 800);
  // Same bytes as the library call.
  EXPECT_EQ(io::read_file(out("s.png")), render_plan_png(hole(), nullptr, View::Sheet, -1, 1280, 800));
}

TEST_F(RenderCommand, BadOptionsNameTheOption) {
  const std::string o = out("x.png");
  EXPECT_EQ(error_field([&] { cli::render_command({"--plan", plan_}); }), "--out");
  EXPECT_EQ(error_field([&] { cli::render_command({"--out", o}); }), "--plan");
  EXPECT_EQ(error_field([&] { cli::render_command({"--plan", plan_, "--out", o, "--size", "10x10"}); }), "--size");
  // The first step past the plan's last state (states 0..steps): out of range.
  const std::string past_end = std::to_string(hole().states.size());
  EXPECT_EQ(error_field([&] { cli::render_command({"--plan", plan_, "--out", o, "--step", past_end}); }), "--step");
  EXPECT_EQ(error_field([&] { cli::render_command({"--plan", plan_, "--out", o, "--step", "two"}); }), "--step");
  EXPECT_EQ(error_field([&] { cli::render_command({"--plan", plan_, "--out", o, "--view", "side"}); }), "--view");
  EXPECT_EQ(error_field([&] { cli::render_command({"--plan", plan_, "--out", o, "--view", "tree"}); }), "--view tree");
  EXPECT_EQ(error_field([&] { cli::render_command({"--plan", plan_, "--out", o, "--colour", "red"}); }), "--colour");
  EXPECT_EQ(error_field([&] { cli::render_command({"--plan", plan_, "--out", o, "extra"}); }), "extra");
  EXPECT_EQ(error_field([&] { cli::render_command({"--plan", plan_, "--out"}); }), "--out");
  EXPECT_FALSE(fs::exists(o));
  // A file that is not a plan.
  io::write_file_atomic(out("bad.json"), "{\"states\": 3}");
  EXPECT_NE(error_field([&] { cli::render_command({"--plan", out("bad.json"), "--out", o}); }), "");
  EXPECT_NE(error_field([&] { cli::render_command({"--plan", out("missing.json"), "--out", o}); }), "");
  EXPECT_FALSE(fs::exists(o));
}

}  // namespace
}  // namespace hexplan::render::testing
