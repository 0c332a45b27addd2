// The random rollout policy (TransitionModel::random_step, docs/model.md §8.4 and §7.2):
// it draws only from the MCTS action space (successors()), without the re-placement moves
// in the extended preset, and uniformly. On a state whose action space is counted by hand,
// N draws with a fixed seed: every draw is an action of the space, and Pearson's chi-square
// statistic stays below the critical value of its degrees of freedom at significance 1e-9
// (computed here from the closed form of the chi-square tail for even degrees of freedom).
// With the seed fixed the test is deterministic; a uniform policy fails it with probability
// 1e-9 per seed, a policy that favours some actions by a few percent fails it for sure
// (the statistic grows with N times the squared bias).
#include "gait/transition.h"

#include <gtest/gtest.h>

#include "test_maps.h"

#include <algorithm>
#include <cmath>

using namespace hexplan;

namespace {

// P(X > x) for X chi-square with an even number of degrees of freedom df:
// e^{-x/2} sum_{i < df/2} (x/2)^i / i!.
double chi_square_tail(double x, int df) {
  double term = 1, sum = 0;
  for (int i = 0; i < df / 2; ++i) {
    if (i > 0) term *= (x / 2) / i;
    sum += term;
  }
  return std::exp(-x / 2) * sum;
}

// The x with tail(x) = alpha, by bisection (the tail falls monotonically).
double chi_square_critical(int df, double alpha) {
  double lo = 0, hi = 10.0 * df + 200;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (chi_square_tail(mid, df) > alpha ? lo : hi) = mid;
  }
  return hi;
}

// A flat 0.1 m grid around the start (every swing leg has tens of candidate footholds),
// with the robot's start pad.
Terrain flat_grid(const Robot& robot) {
  const MapSpec m = test::flat_field(0.1);
  return Terrain(m, test::start_pad(robot, m));
}

// The start stance with L6 held up (an environmental fault leg, not broken): five feet on
// the ground on the nominal hexagon, bearings L1 30, L2 90, L3 150, L4 210, L5 270 deg.
// A support set of these feet is feasible (§6.1, SM >= BM_min) exactly when no angular gap
// between consecutive support feet reaches 180 deg (a 120 deg gap leaves the edge at
// 1.08 cos 60 = 0.54 m, a 180 deg gap through the COG: SM 0). Of the 16 sets of >= 3 of the
// five: all five (largest gap L5 -> L1, 120); without L2 (gaps 120, 60, 60, 120); without
// L3; without L4; and the tripod L1 L3 L5 (gaps 120). Without L1 or without L5 leaves a
// 180 deg gap; every other triple has one >= 180. So 5 feasible support states.
// Each keeps L1, so MS = KM_1 = (sqrt 3 - 1) / 2 = 0.366 m along +x (the advance amounts are
// >= (0.54 - 0.05) / cos 30 = 0.566 m): three step lengths, 0.122, 0.244, 0.366 m.
// Every support state swings L6, which is up and lands: no action is null.
HexState l6_up(const TransitionModel& model) {
  HexState x = model.start_state();
  x.foot[5] = kNoFoothold;
  return x;
}

struct Draws {
  std::vector<int> count;  // per action of the space
  int outside = 0;         // draws that are no action of the space
};

Draws draw(const TransitionModel& model, const HexState& x, const std::vector<HexState>& space, int n, std::uint64_t seed) {
  Draws d;
  d.count.assign(space.size(), 0);
  Rng rng(seed);
  for (int k = 0; k < n; ++k) {
    HexState y;
    if (!model.random_step(x, rng, y)) {
      ++d.outside;
      continue;
    }
    const auto it = std::find(space.begin(), space.end(), y);
    if (it == space.end()) ++d.outside;
    else ++d.count[static_cast<std::size_t>(it - space.begin())];
  }
  return d;
}

double chi_square(const std::vector<int>& observed, const std::vector<std::size_t>& cells, double expected) {
  double x2 = 0;
  for (std::size_t c : cells) x2 += (observed[c] - expected) * (observed[c] - expected) / expected;
  return x2;
}

}  // namespace

TEST(RandomPolicy, CriticalValuesOfTheChiSquareTail) {
  // The closed form against two textbook quantiles: df 2 at alpha 0.05 is -2 ln 0.05 =
  // 5.991; df 10 at alpha 0.01 is 23.209.
  EXPECT_NEAR(chi_square_critical(2, 0.05), -2 * std::log(0.05), 1e-9);
  EXPECT_NEAR(chi_square_critical(10, 0.01), 23.209, 1e-3);
}

TEST(RandomPolicy, PaperPresetDrawsUniformlyFromTheActionSpace) {
  // Paper preset with footholds_per_action = 3: the space is 5 support states x 3 step
  // lengths x 3 foothold combinations = 45 actions (each (s, l) has >= 4 candidates per
  // swing leg on the grid, so 3 distinct combinations).
  const Robot robot;
  const Terrain terrain = flat_grid(robot);
  Params params;
  params.footholds_per_action = 3;
  const TransitionModel model(robot, terrain, params, 0);
  const HexState x = l6_up(model);
  std::vector<HexState> space;
  model.successors(x, space);
  ASSERT_EQ(space.size(), 45u);
  const int per_action = 100, n = 45 * per_action;
  const Draws d = draw(model, x, space, n, 7);
  EXPECT_EQ(d.outside, 0);
  std::vector<std::size_t> cells(space.size());
  for (std::size_t c = 0; c < cells.size(); ++c) cells[c] = c;
  const double x2 = chi_square(d.count, cells, per_action);
  const double critical = chi_square_critical(44, 1e-9);  // df = 45 - 1; about 112
  EXPECT_LT(x2, critical);
  for (int c : d.count) EXPECT_GT(c, 0);  // every action is drawn
}

TEST(RandomPolicy, ExtendedPresetRolloutsNeverDrawAReplacementMove) {
  // Extended preset (footholds_per_action 1): the space is the 5 x 3 body moves (l along
  // the heading chosen for s) plus one re-placement move per support state with
  // MS_s >= progress_eps (§7.2: body stays, the held-up L6 lands, which is "landing
  // better"): 15 + 5 = 20, plus the re-placements towards the next lift (§7.2, a leg is
  // up): one per feasible support state that swings exactly one ground leg j, i.e.
  // without L2, without L3 and without L4 (all five swings none of the ground legs, the
  // tripod L1 L3 L5 swings two). For each, R = L1 (the least KM along +x of the other
  // working ground legs, the same KM_1 that bounds MS above), and at j's nominal foothold
  // the polygon without j and R keeps both L2 (90 deg) and L5 (270 deg) or has a 180 deg
  // gap between them, a diameter through the COG: SM' = 0 now; moving j to the front of
  // its workspace on the 0.1 m grid raises KM_j by far more than progress_eps / w_L =
  // 0.0143 m, so each of the three is offered: 20 + 3 = 23. Every re-placement keeps the
  // body (l = 0): 5 + 3 = 8. Rollouts draw among the 15 body moves only, uniformly (df 14).
  const Robot robot;
  const Terrain terrain = flat_grid(robot);
  const Params params = preset_params("extended");
  ASSERT_EQ(params.footholds_per_action, 1);
  ASSERT_EQ(params.replacement, 1);
  const TransitionModel model(robot, terrain, params, 0);
  const HexState x = l6_up(model);
  std::vector<SupportOption> opts;
  model.feasible_supports(x, opts);
  ASSERT_EQ(opts.size(), 5u);
  for (const SupportOption& o : opts) ASSERT_GE(o.max_step, params.progress_eps) << support_state_string(o.support);
  std::vector<HexState> space;
  model.successors(x, space);
  ASSERT_EQ(space.size(), 23u);
  std::vector<std::size_t> moves, replacements;
  for (std::size_t c = 0; c < space.size(); ++c) (space[c].step == 0 ? replacements : moves).push_back(c);
  ASSERT_EQ(replacements.size(), 8u);
  for (std::size_t c : replacements) EXPECT_TRUE(space[c].replaced);
  const int per_action = 200, n = 15 * per_action;
  const Draws d = draw(model, x, space, n, 11);
  EXPECT_EQ(d.outside, 0);
  for (std::size_t c : replacements) EXPECT_EQ(d.count[c], 0) << "a rollout drew re-placement move " << c;
  EXPECT_LT(chi_square(d.count, moves, per_action), chi_square_critical(14, 1e-9));  // about 63
  for (std::size_t c : moves) EXPECT_GT(d.count[c], 0);
}
