#pragma once
// Sliding-MCTS (paper §III-C, Algorithm 2, as docs/model.md §8 states it) as a configuration
// of the core (search/mcts_core.h). Each iteration is one sample: UCB (C) descends through
// fully expanded nodes passing over exhausted ones (UcbDescent with exhaustion tracked), one
// random untried action is expanded (OneUntriedAction), a rollout of N_SimStepNum random
// steps scores the new node by J (SlidingScore) and the backup keeps the maximum
// (MaxBackup). After N_Samp samples the sliding root moves to its best child (C = 0) that is
// not a dead end, keeping that subtree (SlideRoot). A node that reaches the goal is
// committed with its path at once.
#include "search/mcts_core.h"

namespace hexplan {

template <class D>
typename MctsCore<D>::Strategies sliding_mcts_strategies() {
  typename MctsCore<D>::Strategies s;
  s.tree_policy = std::make_unique<UcbDescent<D>>();
  s.expansion = std::make_unique<OneUntriedAction<D>>(/*horizon=*/false);
  s.evaluation = std::make_unique<SlidingScore<D>>();
  s.backup = std::make_unique<MaxBackup<D>>();
  s.decision = std::make_unique<SlideRoot<D>>();
  s.track_exhaustion = true;
  s.commit_goal_at_once = true;
  return s;
}

template <class D>
class SlidingMcts : public MctsCore<D> {
  using State = typename D::State;

public:
  SlidingMcts(const D& domain, const Params& params, std::uint64_t seed, const State& start, EventSink* sink)
      : MctsCore<D>(domain, params, seed, start, sink, sliding_mcts_strategies<D>()) {}

  // Samples taken for the current decision.
  int samples() const { return this->state().samples; }

  // ---- What a root-parallel search (search/parallel_sliding_mcts.h) needs of a worker.
  struct RootChild {
    State state;
    SlideCandidate candidate;  // value: max J below it; dead_end: no non-null action
    std::uint32_t visits;
  };
  // The root's children, in order (checking each for a dead end expands it once).
  std::vector<RootChild> root_children() {
    std::vector<RootChild> out;
    auto& tree = this->tree_;
    for (std::uint32_t c = tree[this->root_].first_child; c != kNoNode; c = tree[c].next_sibling)
      out.push_back({tree[c].state, {tree[c].value, !this->has_action(c)}, tree[c].visits});
    return out;
  }
  double root_reach() const { return this->tree_[this->root_].reach; }
  bool root_exhausted() const { return this->tree_[this->root_].has(kExhausted); }
  // Moves the root to the child with this state, keeping its subtree, or to a fresh tree
  // at that state when this tree never expanded it. Commits nothing.
  void slide_to(const State& s) {
    auto& tree = this->tree_;
    this->state().samples = 0;
    for (std::uint32_t c = tree[this->root_].first_child; c != kNoNode; c = tree[c].next_sibling)
      if (tree[c].state == s) {
        this->root_ = c;
        return;
      }
    const std::uint8_t stall = this->stall_after(tree[this->root_].state, tree[this->root_].stall, s);
    this->reset_tree(s, stall);
    tree[this->root_].reach = this->domain_.advance(s);
  }
  // The committed path of a goal found by sample(): the states below the root, in order.
  std::vector<State> goal_path() const {
    std::vector<State> out;
    for (std::size_t k = this->state().goal_from; k < this->committed_.size(); ++k) out.push_back(this->committed_[k]);
    return out;
  }
};

}  // namespace hexplan
