#pragma once
// Fast-MCTS (paper §III-B, Algorithm 1, as docs/model.md §8 states it) as a configuration of
// the core (search/mcts_core.h). One iteration expands every child of the chosen node
// (ChosenNode, AllChildren) and rolls out once from each to the end (RolloutToEnd); the
// farthest rollout, kept as a chain of tree nodes, becomes the master branch when it goes
// farther than the best so far (MasterBranchUpdate). Then the search backtracks from the
// master branch's far end towards the root to the nearest node not yet expanded
// (MasterBranchBacktrack). It ends when a tree node reaches the goal, or when every node on
// that path is expanded (stuck: the plan is the master branch). Each node is expanded at
// most once. The rollout policy is the domain's (random, or the free gait for "expert").
#include "search/mcts_core.h"

namespace hexplan {

template <class D>
typename MctsCore<D>::Strategies fast_mcts_strategies() {
  typename MctsCore<D>::Strategies s;
  s.tree_policy = std::make_unique<ChosenNode<D>>();
  s.expansion = std::make_unique<AllChildren<D>>();
  s.evaluation = std::make_unique<RolloutToEnd<D>>();
  s.backup = std::make_unique<MasterBranchUpdate<D>>();
  s.decision = std::make_unique<MasterBranchBacktrack<D>>();
  s.commit_goal_at_once = true;
  return s;
}

template <class D>
class FastMcts : public MctsCore<D> {
public:
  FastMcts(const D& domain, const Params& params, std::uint64_t seed, const typename D::State& start, EventSink* sink)
      : MctsCore<D>(domain, params, seed, start, sink, fast_mcts_strategies<D>()) {}
  std::uint32_t master_end() const { return this->state().master_end; }
};

}  // namespace hexplan
