#pragma once
// Sliding-MCTS (paper §III-C, Algorithm 2, as docs/model.md §8 states it). Each iteration is
// one sample: UCB (C) descends through fully expanded nodes, one random untried action is
// expanded, a rollout of N_SimStepNum random steps scores the new node
//   J = w_sim J_SimStepL + w_stepexp J_StepExp + w_marginexp J_marginExp + w_dis J_disToPar
// and the backup keeps the maximum. After N_Samp samples the sliding root moves to its
// best child (C = 0) that is not a dead end, keeping that subtree. A node that reaches the
// goal is committed with its path at once.
#include "search/search_run.h"

namespace hexplan {

template <class D>
class SlidingMcts : public SearchRun<D> {
  using Base = SearchRun<D>;
  using State = typename D::State;

public:
  SlidingMcts(const D& domain, const Params& params, std::uint64_t seed, const State& start, EventSink* sink)
      : Base(domain, params, seed, start, sink) {
    this->reset_tree(start, 0);
    this->tree_[this->root_].reach = domain.advance(start);
    if (domain.at_goal(start)) this->finish(SearchStatus::Goal, "the start is at the goal");
  }

  // Samples taken for the current decision.
  int samples() const { return samples_; }

  void iterate() override {
    if (this->finished()) return;
    sample();
    if (this->finished()) return;
    if (++samples_ >= this->params_.n_samp || this->tree_[this->root_].has(kExhausted)) decide();
    else if (this->node_cap_reached())
      this->stop_with_budget("reached the node cap of " + std::to_string(this->params_.max_nodes) + " nodes");
  }

  // What a root-parallel search merges across trees at a decision.
  struct RootChild {
    State state;
    double value;
    std::uint32_t visits;
    bool dead_end;
  };
  std::vector<RootChild> root_children() {
    std::vector<RootChild> out;
    auto& tree = this->tree_;
    for (std::uint32_t c = tree[this->root_].first_child; c != kNoNode; c = tree[c].next_sibling)
      out.push_back({tree[c].state, tree[c].value, tree[c].visits, !generate(c)});
    return out;
  }
  double root_reach() const { return this->tree_[this->root_].reach; }
  bool root_exhausted() const { return this->tree_[this->root_].has(kExhausted); }
  // Moves the root to the child with this state, keeping its subtree, or to a fresh tree
  // at that state when this tree never expanded it. Commits nothing.
  void slide_to(const State& s) {
    auto& tree = this->tree_;
    for (std::uint32_t c = tree[this->root_].first_child; c != kNoNode; c = tree[c].next_sibling)
      if (tree[c].state == s) {
        this->root_ = c;
        samples_ = 0;
        return;
      }
    const std::uint8_t stall = this->stall_after(tree[this->root_].state, tree[this->root_].stall, s);
    this->reset_tree(s, stall);
    tree[this->root_].reach = this->domain_.advance(s);
    samples_ = 0;
  }
  // The committed path of a goal found by sample(): the states below the root, in order.
  std::vector<State> goal_path() const {
    std::vector<State> out;
    for (std::size_t k = goal_from_; k < this->committed_.size(); ++k) out.push_back(this->committed_[k]);
    return out;
  }

  // One sample: selection, expansion of one random untried action, rollout, backup.
  void sample() {
    if (this->finished()) return;
    auto& tree = this->tree_;
    const D& dom = this->domain_;
    const Params& prm = this->params_;
    ++this->iterations_;
    const std::uint32_t root = this->root_;

    // Selection.
    std::uint32_t n = root;
    std::vector<std::uint32_t> path{root};
    std::vector<double> ucb_terms;
    std::vector<std::uint32_t> skipped;  // for the event only
    while (tree[n].has(kFullyExpanded) && !tree[n].has(kExhausted)) {
      std::uint32_t best = kNoNode;
      double best_u = -std::numeric_limits<double>::infinity();
      for (std::uint32_t c = tree[n].first_child; c != kNoNode; c = tree[c].next_sibling) {
        if (tree[c].has(kExhausted)) {
          if (this->sink_) skipped.push_back(c);
          continue;
        }
        const double u = ucb1(tree[c].value, tree[c].visits, tree[n].visits, prm.c_ucb);
        if (u > best_u) {
          best_u = u;
          best = c;
        }
      }
      if (best == kNoNode) {
        mark_exhausted(n);
        break;
      }
      n = best;
      path.push_back(n);
      ucb_terms.push_back(best_u);
    }
    if (this->sink_) {
      SearchEvent e;
      e.kind = EventKind::Selected;
      e.node = n;
      e.nodes = path;
      e.values = ucb_terms;
      e.skipped = std::move(skipped);
      this->sink_->on_event(std::move(e));
    }

    // Expansion of one random untried action.
    if (!tree[n].has(kFullyExpanded) && !tree[n].has(kExhausted)) {
      if (!generate(n)) {
        mark_exhausted(n);
      } else {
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
        this->emit(EventKind::Expanded, c);
        if (dom.at_goal(tree[c].state)) {
          goal_from_ = this->committed_.size();
          if (this->commit_path(root, c)) this->finish(SearchStatus::Goal, "reached the goal");
          return;
        }
        // Simulation and score.
        double reach = dom.advance(s);
        int steps_taken = 0;
        bool goal = false;
        if (this->stuck(tree[c].stall)) {
          tree[c].flags |= kTerminal;
        } else {
          const auto r = this->rollout(s, tree[c].stall, prm.n_sim_steps,
                                       std::numeric_limits<double>::infinity(), nullptr, c);
          reach = r.end_advance;
          steps_taken = r.steps;
          goal = r.goal;
        }
        const double sim_advance = reach - dom.advance(s);
        const double j_sim = sim_advance / (goal && steps_taken > 0 ? steps_taken : prm.n_sim_steps);
        double sum_step = 0, sum_margin = 0;
        int count = 0;
        for (std::uint32_t a = c;; a = tree[a].parent) {
          if (a != root) sum_step += dom.step(tree[a].state);  // the root counts with step 0
          sum_margin += dom.margin(tree[a].state);
          ++count;
          if (a == root) break;
        }
        const double score = prm.w_sim_step * j_sim + prm.w_step_exp * sum_step / count +
                             prm.w_margin_exp * sum_margin / count + prm.w_dis_to_par * dom.step(s);
        backup(c, score, reach, {j_sim, sum_step / count, sum_margin / count, dom.step(s)});
        if (tree[c].has(kTerminal)) mark_exhausted(c);
      }
    }
  }

private:
  // Builds the untried successors of n once; false when n has none (a dead end).
  bool generate(std::uint32_t n) {
    auto& tree = this->tree_;
    if (tree.has_pending(n)) return true;
    if (tree[n].has(kFullyExpanded)) return tree[n].children > 0;
    this->domain_.successors(tree[n].state, this->scratch_);
    if (this->scratch_.empty()) {
      tree[n].flags |= kFullyExpanded | kDeadEnd;
      return false;
    }
    tree.pending(n) = this->scratch_;
    return true;
  }

  // terms: the unweighted terms of J (for the event only).
  void backup(std::uint32_t c, double score, double reach, std::vector<double> terms) {
    auto& tree = this->tree_;
    tree[c].value = score;
    tree[c].visits = 1;
    tree[c].reach = reach;
    std::vector<std::uint32_t> path{c};
    std::vector<double> values{score};
    for (std::uint32_t a = c; a != this->root_;) {
      a = tree[a].parent;
      auto& node = tree[a];
      ++node.visits;
      node.value = node.visits == 1 ? score : std::max(node.value, score);
      node.reach = std::max(node.reach, reach);
      if (this->sink_) {
        path.push_back(a);
        values.push_back(node.value);
      }
    }
    if (this->sink_) {
      for (std::size_t k = 0; k < path.size(); ++k) {
        SearchEvent e;
        e.kind = EventKind::NodeUpdated;
        e.node = path[k];
        e.visits = tree[path[k]].visits;
        e.value = values[k];
        this->sink_->on_event(std::move(e));
      }
      SearchEvent e;
      e.kind = EventKind::BackedUp;
      e.node = c;
      e.value = score;
      e.nodes = std::move(path);
      e.values = std::move(values);
      e.terms = std::move(terms);
      this->sink_->on_event(std::move(e));
    }
  }

  // Marks n exhausted and every ancestor (up to the root) whose children are all exhausted.
  void mark_exhausted(std::uint32_t n) {
    auto& tree = this->tree_;
    while (true) {
      tree[n].flags |= kExhausted;
      if (n == this->root_) return;
      const std::uint32_t p = tree[n].parent;
      if (!tree[p].has(kFullyExpanded)) return;
      for (std::uint32_t c = tree[p].first_child; c != kNoNode; c = tree[c].next_sibling)
        if (!tree[c].has(kExhausted)) return;
      n = p;
    }
  }

  // The end of a decision: slide the root to its best child that is not a dead end.
  void decide() {
    auto& tree = this->tree_;
    const D& dom = this->domain_;
    const Params& prm = this->params_;
    samples_ = 0;
    const std::uint32_t root = this->root_;
    const double ahead = tree[root].reach - dom.advance(tree[root].state);
    if (ahead < prm.progress_eps) {
      this->finish(SearchStatus::Stuck, "the farthest rollout from the sliding root got only " +
                                            this->fmt(std::max(0.0, ahead)) + " m ahead");
      return;
    }
    std::uint32_t best = kNoNode;
    double best_v = -std::numeric_limits<double>::infinity();
    for (std::uint32_t c = tree[root].first_child; c != kNoNode; c = tree[c].next_sibling) {
      if (!generate(c)) continue;  // a dead end
      if (tree[c].value > best_v) {
        best_v = tree[c].value;
        best = c;
      }
    }
    if (best == kNoNode) {
      this->finish(SearchStatus::Stuck, tree[root].children == 0 ? "no non-null feasible action"
                                                                 : "every child of the sliding root is a dead end");
      return;
    }
    if (!this->commit_path(root, best)) return;
    this->root_ = best;
    if (this->sink_) {
      SearchEvent e;
      e.kind = EventKind::RootSlid;
      e.node = best;
      e.parent = root;
      this->sink_->on_event(std::move(e));
    }
    if (this->node_cap_reached())
      this->stop_with_budget("reached the node cap of " + std::to_string(prm.max_nodes) + " nodes");
  }

  int samples_ = 0;
  std::size_t goal_from_ = 0;  // where a goal path found by sample() starts in committed_
};

}  // namespace hexplan
