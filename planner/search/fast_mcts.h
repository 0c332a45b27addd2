#pragma once
// Fast-MCTS (paper §III-B, Algorithm 1, as docs/model.md §8 states it). One iteration expands
// every child of the chosen node and rolls out once from each (to the goal or until stuck);
// the farthest rollout, kept as a chain of tree nodes, becomes the master branch when it
// goes farther than the best so far. Then the search backtracks from the master branch's
// far end towards the root to the nearest node not yet expanded. It ends when a tree node
// reaches the goal, or when every node on that path is expanded (stuck: the plan is the
// master branch). Each node is expanded at most once.
#include "search/search_run.h"

namespace hexplan {

template <class D>
class FastMcts : public SearchRun<D> {
  using Base = SearchRun<D>;
  using State = typename D::State;

public:
  FastMcts(const D& domain, const Params& params, std::uint64_t seed, const State& start, EventSink* sink)
      : Base(domain, params, seed, start, sink) {
    this->reset_tree(start, 0);
    expand_ = master_end_ = this->root_;
    best_reach_ = domain.advance(start);
    this->tree_[this->root_].reach = best_reach_;
    if (domain.at_goal(start)) this->finish(SearchStatus::Goal, "the start is at the goal");
  }

  std::uint32_t master_end() const { return master_end_; }

  void iterate() override {
    if (this->finished()) return;
    auto& tree = this->tree_;
    const D& dom = this->domain_;
    const Params& prm = this->params_;
    ++this->iterations_;

    // Extension: every child of the chosen node (a chain child already there is kept).
    const std::uint32_t x = expand_;
    dom.successors(tree[x].state, this->scratch_);
    std::vector<std::uint32_t> fresh;
    for (const State& s : this->scratch_) {
      bool present = false;
      for (std::uint32_t c = tree[x].first_child; c != kNoNode && !present; c = tree[c].next_sibling)
        present = tree[c].state == s;
      if (!present) fresh.push_back(this->add_node(x, s));
    }
    tree[x].flags |= kFullyExpanded;
    if (tree[x].children == 0) tree[x].flags |= kDeadEnd;
    this->emit(EventKind::Expanded, x, fresh);
    for (std::uint32_t c : fresh)
      if (dom.at_goal(tree[c].state)) return conclude(c, SearchStatus::Goal);

    // Simulation: one rollout from each new child; the farthest wins.
    std::uint32_t best_child = kNoNode;
    double best_d = -std::numeric_limits<double>::infinity();
    std::vector<State> states, best_states;
    for (std::uint32_t c : fresh) {
      const auto& n = tree[c];
      double d = dom.advance(n.state);
      states.clear();
      if (!this->stuck(n.stall) && static_cast<int>(n.depth) < prm.step_cap) {
        const auto r = this->rollout(n.state, n.stall, prm.step_cap - static_cast<int>(n.depth),
                                     std::numeric_limits<double>::infinity(), &states, c);
        d = r.end_advance;
      } else {
        tree[c].flags |= kTerminal;
      }
      tree[c].reach = d;
      if (d > best_d) {
        best_d = d;
        best_child = c;
        best_states.swap(states);
      }
    }

    // Updating the master branch.
    if (best_child != kNoNode && best_d > best_reach_) {
      std::uint32_t n = best_child;
      for (const State& s : best_states) {
        n = this->add_node(n, s);
        tree[n].reach = best_d;
      }
      master_end_ = n;
      best_reach_ = best_d;
      if (this->sink_) this->emit(EventKind::MasterBranch, n, tree.path(this->root_, n), {}, best_d);
      if (dom.at_goal(tree[n].state)) return conclude(n, SearchStatus::Goal);
    }
    if (this->node_cap_reached())
      return conclude(master_end_, SearchStatus::Budget,
                      "reached the node cap of " + std::to_string(prm.max_nodes) + " nodes");

    // Backtracking: the nearest expandable node from the master branch's far end.
    for (std::uint32_t n = master_end_; n != kNoNode; n = tree[n].parent) {
      const auto& node = tree[n];
      if (!node.has(kFullyExpanded) && !this->stuck(node.stall) && static_cast<int>(node.depth) < prm.step_cap) {
        expand_ = n;
        return;
      }
    }
    conclude(master_end_, SearchStatus::Stuck,
             "every node on the master branch's path to the root is expanded");
  }

private:
  void conclude(std::uint32_t end, SearchStatus status, std::string reason = {}) {
    master_end_ = end;
    if (this->commit_path(this->root_, end)) {
      if (status == SearchStatus::Goal) reason = "reached the goal";
      this->finish(status, std::move(reason));
    }
  }

  std::uint32_t expand_ = 0;
  std::uint32_t master_end_ = 0;
  double best_reach_ = 0;  // m, advance of the master branch's far end
};

}  // namespace hexplan
