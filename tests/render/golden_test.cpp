// Screenshot regression: every view of the stored plans against its baseline, and proof
// that the comparison fails when the drawing changes.
#include "golden.h"
#include "io/files.h"
#include "render/render.h"
#include "test_plans.h"

#include <gtest/gtest.h>

#include <thread>

namespace hexplan::render::testing {
namespace {

struct GoldenCase {
  const char* name;  // baseline tests/golden/NAME.png
  const char* plan;  // tests/golden/plans/PLAN.json
  View view;
  int step;  // -1: last
  int width, height;
};

// Small sizes keep the suite fast and the baselines light; together they draw every view,
// a region map with a hole and a broken leg, a random field with an environmental fault,
// and a search tree.
const GoldenCase kCases[] = {
    {"hole-top", "hole-sliding-broken5", View::Top, -1, 800, 420},
    {"hole-3d-step26", "hole-sliding-broken5", View::ThreeD, 26, 640, 400},
    {"hole-gait", "hole-sliding-broken5", View::Gait, -1, 800, 260},
    {"hole-sheet", "hole-sliding-broken5", View::Sheet, -1, 1024, 640},
    {"random350-top-step7", "random350-fastrandom-broken2", View::Top, 7, 640, 360},
    {"random350-3d-step7", "random350-fastrandom-broken2", View::ThreeD, 7, 640, 400},
    {"trenches-tree", "trenches-sliding-tree", View::Tree, -1, 800, 500},
};

void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.name; }

std::string render_case(const GoldenCase& c, const Plan& plan) {
  const StoredPlan& sp = stored_plan(c.plan);
  return render_plan_png(plan, &sp.tree, c.view, c.step, c.width, c.height);
}

class Golden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, MatchesBaseline) {
  const GoldenCase& c = GetParam();
  const std::string png = render_case(c, stored_plan(c.plan).plan);
  const Image img = decode_png(png);
  EXPECT_EQ(img.width, c.width);
  EXPECT_EQ(img.height, c.height);
  const std::string problem = check_golden(c.name, png);
  EXPECT_TRUE(problem.empty()) << problem;
}

std::string case_name(const ::testing::TestParamInfo<GoldenCase>& param_info) {
  std::string n = param_info.param.name;
  for (char& ch : n)
    if (ch == '-') ch = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Views, Golden, ::testing::ValuesIn(kCases), case_name);

// A foot moved by 0.3 m must be caught: the top view of the changed plan fails against the
// baseline of the unchanged one, by far more pixels than the tolerance allows.
TEST(GoldenCompare, MovedFootFailsTheComparison) {
  if (update_goldens()) GTEST_SKIP() << "updating baselines";
  const GoldenCase& c = kCases[0];
  Plan changed = stored_plan(c.plan).plan;
  StateRecord& last = changed.states.back();
  last.feet[0] += Vec2(0.3, 0.0);  // L1, a support leg on the ground
  const Image expected = decode_png(io::read_file(golden_dir() / (std::string(c.name) + ".png")));
  const Image actual = decode_png(render_case(c, changed));
  const Comparison cmp = compare_images(expected, actual);
  EXPECT_TRUE(cmp.same_size);
  EXPECT_FALSE(cmp.ok());
  EXPECT_GT(cmp.differing, 3 * cmp.allowed) << "a 0.3 m foot move changed only " << cmp.differing << " pixels";
  // And the unchanged plan still matches, so the failure is the foot's doing.
  EXPECT_TRUE(compare_images(expected, decode_png(render_case(c, stored_plan(c.plan).plan))).ok());
}

// The broken-leg marking is part of the picture too: the same plan with no broken leg
// (so L5 drawn like a healthy leg) must fail against the baseline.
TEST(GoldenCompare, ForgottenBrokenLegFailsTheComparison) {
  if (update_goldens()) GTEST_SKIP() << "updating baselines";
  const GoldenCase& c = kCases[2];  // the gait chart
  Plan changed = stored_plan(c.plan).plan;
  changed.broken = 0;
  for (StateRecord& s : changed.states) s.contact |= leg_bit(4), s.fault = 0;
  const Image expected = decode_png(io::read_file(golden_dir() / (std::string(c.name) + ".png")));
  const Comparison cmp = compare_images(expected, decode_png(render_case(c, changed)));
  EXPECT_FALSE(cmp.ok());
  EXPECT_GT(cmp.differing, 10 * cmp.allowed);
}

TEST(GoldenCompare, ToleranceScalesWithImageSize) {
  Image a;
  a.width = 200, a.height = 100;
  a.rgba.assign(200 * 100 * 4, 255);
  Image b = a;
  const Tolerance tol{40, 0.001};  // 0.1%: 20 pixels of 20000
  for (int i = 0; i < 20; ++i) b.rgba[static_cast<std::size_t>(i) * 4] = 0;  // 20 pixels off by 255 in red
  Comparison c = compare_images(a, b, tol);
  EXPECT_EQ(c.allowed, 20);
  EXPECT_EQ(c.differing, 20);
  EXPECT_EQ(c.max_delta, 255);
  EXPECT_TRUE(c.ok());
  b.rgba[20 * 4 + 1] = 0;  // a 21st pixel
  EXPECT_FALSE(compare_images(a, b, tol).ok());
  // Small differences (anti-aliasing noise) are below the channel threshold.
  Image d = a;
  for (std::size_t i = 0; i < d.rgba.size(); i += 4) d.rgba[i] = 230;
  c = compare_images(a, d, tol);
  EXPECT_EQ(c.differing, 0);
  EXPECT_TRUE(c.ok());
  // A different size never matches.
  Image e = a;
  e.width = 100, e.height = 200;
  EXPECT_FALSE(compare_images(a, e, tol).ok());
}

TEST(GoldenCompare, DiffImageMarksDifferingPixelsRed) {
  Image a;
  a.width = 4, a.height = 2;
  a.rgba.assign(4 * 2 * 4, 100);
  Image b = a;
  b.rgba[(1 * 4 + 2) * 4 + 2] = 250;  // pixel (2, 1), blue channel
  const Image d = diff_image(a, b);
  EXPECT_TRUE(d.at(2, 1) == rgb(255, 0, 0));
  EXPECT_TRUE(d.at(0, 0) == rgb(220, 220, 220));  // 200 + 100 / 5: the faded baseline
}

// Same plan, same view: the same bytes, also when rendered from several threads at once.
TEST(Determinism, SameBytesTwiceAndAcrossThreads) {
  const StoredPlan& sp = stored_plan("hole-sliding-broken5");
  const std::string first = render_plan_png(sp.plan, nullptr, View::Sheet, -1, 640, 400);
  const std::string second = render_plan_png(sp.plan, nullptr, View::Sheet, -1, 640, 400);
  EXPECT_EQ(first, second);
  const std::string three_d = render_plan_png(sp.plan, nullptr, View::ThreeD, 26, 320, 200);
  std::vector<std::string> out(4);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < out.size(); ++i)
    threads.emplace_back([&, i] {
      out[i] = i % 2 == 0 ? render_plan_png(sp.plan, nullptr, View::Sheet, -1, 640, 400)
                          : render_plan_png(sp.plan, nullptr, View::ThreeD, 26, 320, 200);
    });
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i], i % 2 == 0 ? first : three_d) << "thread " << i;
}

}  // namespace
}  // namespace hexplan::render::testing
