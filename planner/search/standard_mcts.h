#pragma once
// Standard MCTS (paper §III-A): UCB1 on X_j = N_pass / N_visit, one random untried action
// expanded per iteration, random rollouts scored pass / not pass (a rollout passes when it
// gets SH ahead of the search root or reaches the goal; a tree node SH ahead is terminal
// and passes). A search ends when a tree node lies SH ahead of the root (its path is
// committed) or after N_iter iterations (the most-visited child is committed); the next
// search starts a fresh tree at the end of what was committed. Slow by design: the
// teaching baseline.
#include "search/search_run.h"

namespace hexplan {

template <class D>
class StandardMcts : public SearchRun<D> {
  using Base = SearchRun<D>;
  using State = typename D::State;

public:
  StandardMcts(const D& domain, const Params& params, std::uint64_t seed, const State& start, EventSink* sink)
      : Base(domain, params, seed, start, sink) {
    if (domain.at_goal(start)) this->finish(SearchStatus::Goal, "the start is at the goal");
  }

  void iterate() override {
    if (this->finished()) return;
    auto& tree = this->tree_;
    const D& dom = this->domain_;
    const Params& prm = this->params_;
    if (fresh_) {
      this->reset_tree(this->committed_.back(), this->committed_stall_.back());
      root_advance_ = dom.advance(tree[this->root_].state);
      search_iterations_ = 0;
      horizon_node_ = kNoNode;
      fresh_ = false;
    }
    ++this->iterations_;
    ++search_iterations_;
    const std::uint32_t root = this->root_;

    // Selection through fully expanded nodes.
    std::uint32_t n = root;
    std::vector<std::uint32_t> path{root};
    std::vector<double> ucb_terms;
    while (tree[n].has(kFullyExpanded) && tree[n].children > 0 && !tree[n].has(kTerminal)) {
      std::uint32_t best = kNoNode;
      double best_u = -std::numeric_limits<double>::infinity();
      for (std::uint32_t c = tree[n].first_child; c != kNoNode; c = tree[c].next_sibling) {
        const auto& ch = tree[c];
        const double u = ucb1(ch.visits ? ch.value / ch.visits : 0.0, ch.visits, tree[n].visits, prm.c_ucb);
        if (u > best_u) {
          best_u = u;
          best = c;
        }
      }
      n = best;
      path.push_back(n);
      ucb_terms.push_back(best_u);
    }
    if (this->sink_) this->emit(EventKind::Selected, n, path, ucb_terms);

    // Expansion.
    if (!tree[n].has(kFullyExpanded) && !tree[n].has(kTerminal)) {
      if (!tree.has_pending(n)) {
        dom.successors(tree[n].state, this->scratch_);
        if (this->scratch_.empty()) tree[n].flags |= kFullyExpanded | kDeadEnd;
        else tree.pending(n) = this->scratch_;
      }
      if (tree.has_pending(n)) {
        auto& pend = tree.pending(n);
        const std::uint32_t j = this->rng_.below(static_cast<std::uint32_t>(pend.size()));
        const State s = pend[j];
        pend[j] = pend.back();
        pend.pop_back();
        if (pend.empty()) {
          tree.release_pending(n);
          tree[n].flags |= kFullyExpanded;
        }
        const std::uint32_t c = this->add_node(n, s);
        if (dom.at_goal(s) || dom.advance(s) - root_advance_ >= prm.sh) {
          tree[c].flags |= kTerminal;
          horizon_node_ = c;
        } else if (this->stuck(tree[c].stall)) {
          tree[c].flags |= kTerminal;
        }
        this->emit(EventKind::Expanded, c);
        n = c;
        path.push_back(c);
      }
    }

    // Simulation: pass or not pass.
    bool pass = false;
    if (n == horizon_node_) pass = true;
    else if (!tree[n].has(kTerminal) && !tree[n].has(kDeadEnd)) {
      const auto r = this->rollout(tree[n].state, tree[n].stall, prm.step_cap, root_advance_ + prm.sh, nullptr, n);
      pass = r.goal || r.horizon;
    }
    // Backup.
    for (std::uint32_t a : path) {
      ++tree[a].visits;
      tree[a].value += pass ? 1.0 : 0.0;
    }
    if (this->sink_) {
      std::vector<double> values;
      for (std::uint32_t a : path) {
        values.push_back(tree[a].value / tree[a].visits);
        SearchEvent e;
        e.kind = EventKind::NodeUpdated;
        e.node = a;
        e.visits = tree[a].visits;
        e.value = tree[a].value / tree[a].visits;
        this->sink_->on_event(std::move(e));
      }
      this->emit(EventKind::BackedUp, n, path, std::move(values), pass ? 1.0 : 0.0);
    }

    // End of a search.
    if (horizon_node_ != kNoNode) {
      fresh_ = this->commit_path(root, horizon_node_);
      return;
    }
    if (search_iterations_ >= prm.n_iter || this->node_cap_reached() || tree[root].has(kDeadEnd)) {
      std::uint32_t best = kNoNode;
      for (std::uint32_t c = tree[root].first_child; c != kNoNode; c = tree[c].next_sibling)
        if (best == kNoNode || tree[c].visits > tree[best].visits) best = c;
      if (best == kNoNode) {
        this->finish(SearchStatus::Stuck, "no non-null feasible action");
        return;
      }
      fresh_ = this->commit_path(root, best);
    }
  }

private:
  bool fresh_ = true;
  int search_iterations_ = 0;
  double root_advance_ = 0;
  std::uint32_t horizon_node_ = kNoNode;
};

}  // namespace hexplan
