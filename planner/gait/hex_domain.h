#pragma once
// The hexapod as a search domain (the Domain of search/search_run.h) over the shared
// transition model, with a choice of rollout policy.
#include "gait/transition.h"

namespace hexplan {

enum class RolloutPolicy { Random, Expert };

class HexDomain {
public:
  using State = HexState;

  HexDomain(const TransitionModel& model, RolloutPolicy policy) : model_(model), policy_(policy) {}

  // The action space as listed (some landings and §7.5's check left to do), and its
  // completion: false when the completed action is not in the action space (§7.5 refuses it).
  void successors(const State& x, std::vector<State>& out) const { model_.list_successors(x, out); }
  bool realize(const State& parent, State& s) const { return model_.admit_listed(parent, s); }
  bool rollout_step(const State& x, Rng& rng, State& next) const {
    return policy_ == RolloutPolicy::Expert ? model_.expert_step(x, next) : model_.random_step(x, rng, next);
  }
  double advance(const State& x) const { return x.advance; }
  // Sliding-MCTS scores a rollout that ends here as making no progress (docs/model.md §8.7).
  bool crippled(const State& x) const { return model_.crippled(x); }
  double step(const State& x) const { return x.step; }
  double margin(const State& x) const { return x.margin; }
  bool at_goal(const State& x) const { return model_.at_goal(x); }
  Vec2 position(const State& x) const { return x.body; }
  int action_code(const State& x) const { return x.support; }

private:
  const TransitionModel& model_;
  RolloutPolicy policy_;
};

}  // namespace hexplan
