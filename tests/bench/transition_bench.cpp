// Microbenchmarks of the transition model and the rollout step on random 300-foothold
// fields (the paper's sparsest density), over states visited by random rollouts.
#include "gait/transition.h"
#include "plan/planner.h"
#include "search/sliding_mcts.h"
#include "gait/hex_domain.h"
#include "../planner/reference_feasibility.h"

#include <benchmark/benchmark.h>

#include <memory>

using namespace hexplan;

namespace {

struct Fixture {
  Robot robot;
  std::unique_ptr<Terrain> terrain;
  std::unique_ptr<TransitionModel> model;
  std::vector<HexState> states;  // states along random rollouts

  explicit Fixture(int count, std::uint64_t seed) {
    MapSpec m;
    m.random = RandomField{count, seed};
    std::vector<Vec2> pad;
    for (int i = 0; i < kLegs; ++i) pad.push_back(robot.nominal_foothold(i, m.start, 0));
    terrain = std::make_unique<Terrain>(m, pad);
    model = std::make_unique<TransitionModel>(robot, *terrain, Params{}, 0);
    Rng rng(seed);
    for (int run = 0; run < 50 && states.size() < 2000; ++run) {
      HexState x = model->start_state();
      for (int k = 0; k < 100; ++k) {
        states.push_back(x);
        HexState next;
        if (!model->random_step(x, rng, next)) break;
        x = next;
      }
    }
  }
};

Fixture& fixture() {
  static Fixture f(300, 1000300);
  return f;
}

void BM_FeasibleSupports(benchmark::State& st) {
  Fixture& f = fixture();
  std::vector<SupportOption> out;
  std::size_t i = 0;
  for (auto _ : st) {
    f.model->feasible_supports(f.states[i++ % f.states.size()], out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_FeasibleSupports);

void BM_FeasibleSupportsReference(benchmark::State& st) {
  Fixture& f = fixture();
  std::vector<SupportOption> out;
  std::size_t i = 0;
  for (auto _ : st) {
    hexplan::testing::reference_feasible_supports(*f.model, f.states[i++ % f.states.size()], out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_FeasibleSupportsReference);

void BM_RandomRolloutStep(benchmark::State& st) {
  Fixture& f = fixture();
  Rng rng(3);
  HexState next;
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(f.model->random_step(f.states[i++ % f.states.size()], rng, next));
}
BENCHMARK(BM_RandomRolloutStep);

void BM_ExpertStep(benchmark::State& st) {
  Fixture& f = fixture();
  HexState next;
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(f.model->expert_step(f.states[i++ % f.states.size()], next));
}
BENCHMARK(BM_ExpertStep);

void BM_Successors(benchmark::State& st) {
  Fixture& f = fixture();
  std::vector<HexState> out;
  std::size_t i = 0;
  for (auto _ : st) {
    f.model->successors(f.states[i++ % f.states.size()], out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_Successors);

// One Sliding-MCTS decision (N_Samp samples) from the start of a random field.
void BM_SlidingDecision(benchmark::State& st) {
  Fixture& f = fixture();
  const HexDomain domain(*f.model, RolloutPolicy::Random);
  Params p;
  for (auto _ : st) {
    SlidingMcts<HexDomain> s(domain, p, 1, f.model->start_state(), nullptr);
    for (int k = 0; k < p.n_samp && !s.finished(); ++k) s.iterate();
    benchmark::DoNotOptimize(s.tree().size());
  }
}
BENCHMARK(BM_SlidingDecision)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
