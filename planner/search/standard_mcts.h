#pragma once
// Standard MCTS (paper §III-A) as a configuration of the core (search/mcts_core.h): UCB1 on
// X_j = N_pass / N_visit (UcbDescent), one random untried action expanded per iteration with
// the horizon rule (OneUntriedAction), random rollouts scored pass / not pass (PassRollout:
// a rollout passes when it gets SH ahead of the search root or reaches the goal; a tree
// node SH ahead is terminal and passes), pass counts backed up (PassCounts), and a search
// that ends when a tree node lies SH ahead of the root (its path is committed) or after
// N_iter iterations (the most-visited child is committed; MostVisitedCommit); the next
// search starts a fresh tree at the end of what was committed. Slow by design: the
// teaching baseline.
#include "search/mcts_core.h"

namespace hexplan {

template <class D>
typename MctsCore<D>::Strategies standard_mcts_strategies() {
  typename MctsCore<D>::Strategies s;
  s.tree_policy = std::make_unique<UcbDescent<D>>();
  s.expansion = std::make_unique<OneUntriedAction<D>>(/*horizon=*/true);
  s.evaluation = std::make_unique<PassRollout<D>>();
  s.backup = std::make_unique<PassCounts<D>>();
  s.decision = std::make_unique<MostVisitedCommit<D>>();
  return s;
}

template <class D>
class StandardMcts : public MctsCore<D> {
public:
  StandardMcts(const D& domain, const Params& params, std::uint64_t seed, const typename D::State& start,
               EventSink* sink)
      : MctsCore<D>(domain, params, seed, start, sink, standard_mcts_strategies<D>()) {}
};

}  // namespace hexplan
