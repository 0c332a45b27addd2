#pragma once
// The one MCTS loop (paper §III) and the named strategies it is configured with, in the
// way OpenSpiel's MCTSBot takes an evaluator and a selection policy and OMPL keeps the
// problem, the planner and the termination apart. One iteration (iterate()) is
//
//   decision.begin   -- the start of a decision (standard MCTS: a fresh tree)
//   tree policy      -- choose the node to expand (UCB descent, or the node the last
//                       decision chose)
//   expansion        -- add one random untried child, or every child
//   [a new node at the goal is committed with its path at once, when configured]
//   evaluation       -- score each node the expansion asks for (a rollout)
//   backup           -- propagate the scores (pass counts, maximum, master branch)
//   decision.decide  -- commit, slide the root, backtrack, or go on sampling
//
// The configurations (search/standard_mcts.h, fast_mcts.h, sliding_mcts.h) pick one
// strategy per phase; root-parallel Sliding-MCTS (parallel_sliding_mcts.h) runs T sliding
// cores' sample() and takes the sliding decision (slide_choice) on their merged root
// children. TreeNode::value means one thing per configuration, and Backup::value_of says
// what the export and the events show:
//   standard MCTS:  value = N_pass, the rollouts below that passed; shown X = N_pass / N_visit
//   Sliding-MCTS:   value = max J over the samples below (eq. 8); shown as is
//   Fast-MCTS:      value unused (0); its backup works on reach (the master branch's rule)
#include "search/search_run.h"

#include <memory>

namespace hexplan {

template <class D>
class MctsCore : public SearchRun<D> {
  using Base = SearchRun<D>;

public:
  using State = typename D::State;
  using Node = TreeNode<State>;

  // A node's score from one evaluation.
  struct Evaluation {
    std::uint32_t node = kNoNode;
    double score = 0;           // what the backup propagates: pass (0/1), J, or the reach (m)
    double reach = 0;           // m, the advance the rollout ended at
    std::vector<State> states;  // Fast-MCTS: the rollout's states (a master-branch candidate)
    std::vector<double> terms;  // Sliding-MCTS: J's unweighted terms (events)
  };
  // What the phases of one iteration hand each other.
  struct Iteration {
    std::vector<std::uint32_t> path;      // root .. the selected node (.. the new node)
    std::vector<double> ucb;              // the UCB term of each step of the descent (events)
    std::vector<std::uint32_t> fresh;     // nodes the expansion added
    std::vector<std::uint32_t> evaluate;  // nodes the evaluation scores, in order
    std::uint32_t horizon = kNoNode;      // standard MCTS: a new node SH ahead of the root (or at the goal)
    std::vector<Evaluation> evaluations;  // one per node of `evaluate`
    // The expansion found the selected node's untried actions all refused (D::realize) and
    // the node, now fully expanded, has children: the iteration selects again from the root.
    bool reselect = false;
    void clear() {
      reselect = false;
      path.clear();
      ucb.clear();
      fresh.clear();
      evaluate.clear();
      horizon = kNoNode;
      evaluations.clear();
    }
  };
  // The state the strategies of one configuration share across iterations.
  struct SearchState {
    int samples = 0;                      // iterations since the last decision (N_iter, N_Samp)
    std::uint32_t master_end = kNoNode;   // Fast-MCTS: the master branch's far end
    double best_reach = 0;                // Fast-MCTS: m, advance of the master branch's far end
    std::uint32_t next_expand = kNoNode;  // Fast-MCTS: the node the backtracking chose
    std::size_t goal_from = 0;            // where a goal path committed at once starts in the plan
  };

  class TreePolicy {
  public:
    virtual ~TreePolicy() = default;
    virtual void select(MctsCore& core, Iteration& it) = 0;  // fills it.path (and it.ucb)
  };
  class Expansion {
  public:
    virtual ~Expansion() = default;
    virtual void expand(MctsCore& core, Iteration& it) = 0;  // fills it.fresh, it.evaluate
  };
  class Evaluator {
  public:
    virtual ~Evaluator() = default;
    virtual Evaluation evaluate(MctsCore& core, const Iteration& it, std::uint32_t node) = 0;
  };
  class Backup {
  public:
    virtual ~Backup() = default;
    virtual void backup(MctsCore& core, Iteration& it) = 0;
    // The node's value as shown (tree export, events, UCB's exploitation term X_j).
    virtual double value_of(const Node& n) const { return n.value; }
  };
  class Decision {
  public:
    virtual ~Decision() = default;
    virtual void start(MctsCore& core) = 0;  // once, before the first iteration
    virtual void begin(MctsCore& /*core*/) {}
    virtual void decide(MctsCore& core, Iteration& it) = 0;
  };
  struct Strategies {
    std::unique_ptr<TreePolicy> tree_policy;
    std::unique_ptr<Expansion> expansion;
    std::unique_ptr<Evaluator> evaluation;
    std::unique_ptr<Backup> backup;
    std::unique_ptr<Decision> decision;
    // Sliding-MCTS: nodes with nothing left to explore below are marked exhausted and the
    // tree policy passes over them.
    bool track_exhaustion = false;
    // A node the expansion adds at the goal is committed with its path, ending the run.
    bool commit_goal_at_once = false;
  };

  MctsCore(const D& domain, const Params& params, std::uint64_t seed, const State& start, EventSink* sink,
           Strategies strategies)
      : Base(domain, params, seed, start, sink), s_(std::move(strategies)) {
    s_.decision->start(*this);
    this->check_start();
  }

  // One sample: begin, tree policy, expansion, evaluation, backup (no decision).
  void sample() {
    if (this->finished()) return;
    s_.decision->begin(*this);
    ++this->iterations_;
    // A selection that meets a node whose last untried actions are all refused fully
    // expands that node and selects again (at most once per node of the tree), so that
    // every iteration is spent on an admitted action, as if the refused ones had never
    // been listed.
    do {
      it_.clear();
      s_.tree_policy->select(*this, it_);
      s_.expansion->expand(*this, it_);
    } while (it_.reselect);
    if (s_.commit_goal_at_once)
      for (std::uint32_t c : it_.fresh)
        if (this->domain_.at_goal(this->tree_[c].state)) return commit_goal(c);
    for (std::uint32_t n : it_.evaluate) it_.evaluations.push_back(s_.evaluation->evaluate(*this, it_, n));
    s_.backup->backup(*this, it_);
  }
  void iterate() override {
    sample();
    if (this->finished()) return;
    ++state_.samples;
    s_.decision->decide(*this, it_);
  }

  double node_value(std::uint32_t node) const override { return s_.backup->value_of(this->tree_[node]); }
  std::uint32_t plan_end() const override {
    if (state_.master_end != kNoNode && !this->finished()) return state_.master_end;
    return Base::plan_end();
  }
  std::vector<std::uint32_t> master_branch() const override {
    if (state_.master_end == kNoNode) return {};
    return this->tree_.path(this->root_, state_.master_end);
  }

  // ---- The toolkit of the strategies (not for the facade).
  using Base::add_node;
  using Base::commit_path;
  using Base::domain_;
  using Base::emit;
  using Base::finish;
  using Base::node_cap_reached;
  using Base::params_;
  using Base::reset_tree;
  using Base::rng_;
  using Base::rollout;
  using Base::root_;
  using Base::scratch_;
  using Base::sink_;
  using Base::stop_at_node_cap;
  using Base::node_cap_stop;
  using Base::tree_;
  using Base::committed_;
  using Base::committed_stall_;
  SearchState& state() { return state_; }
  const SearchState& state() const { return state_; }
  bool tracks_exhaustion() const { return s_.track_exhaustion; }

  // Builds the untried successors of n once; false when n has none (a dead end).
  bool generate(std::uint32_t n) {
    auto& tree = tree_;
    if (tree.has_pending(n)) return true;
    if (tree[n].has(kFullyExpanded)) return tree[n].children > 0;
    domain_.successors(tree[n].state, scratch_);
    if (scratch_.empty()) {
      tree[n].flags |= kFullyExpanded | kDeadEnd;
      return false;
    }
    tree.pending(n) = scratch_;
    return true;
  }
  // Whether n has an action: a child, or an untried successor that the domain admits once
  // completed (D::realize; the listing may hold actions that a constraint refuses). The
  // untried ones are checked from the back: refused ones are dropped, the first admitted
  // one stays untried (completed). False marks n a dead end.
  bool has_action(std::uint32_t n) {
    auto& tree = tree_;
    if (tree[n].children > 0) return true;
    if (!generate(n)) return false;
    auto& pend = tree.pending(n);
    while (!pend.empty()) {
      if (domain_.realize(tree[n].state, pend.back())) return true;
      pend.pop_back();
    }
    tree.release_pending(n);
    tree[n].flags |= kFullyExpanded | kDeadEnd;
    return false;
  }
  // Marks n exhausted and every ancestor (up to the root) whose children are all exhausted
  // (only in a configuration that tracks exhaustion).
  void mark_exhausted(std::uint32_t n) {
    if (!s_.track_exhaustion) return;
    auto& tree = tree_;
    while (true) {
      tree[n].flags |= kExhausted;
      if (n == root_) return;
      const std::uint32_t p = tree[n].parent;
      if (!tree[p].has(kFullyExpanded)) return;
      for (std::uint32_t c = tree[p].first_child; c != kNoNode; c = tree[c].next_sibling)
        if (!tree[c].has(kExhausted)) return;
      n = p;
    }
  }
  // Commits the path from the root to `end` and stops with `reason` (unless a rule on the
  // way stopped the run first). Fast-MCTS's master branch ends there.
  void commit_and_stop(std::uint32_t end, Stop stop) {
    if (state_.master_end != kNoNode) state_.master_end = end;
    if (commit_path(root_, end)) finish(std::move(stop));
  }
  void commit_goal(std::uint32_t goal) {
    state_.goal_from = committed_.size();
    commit_and_stop(goal, Stop(StopReason::ReachedGoal));
  }
  // NodeUpdated for each node of `order` (with its shown value), then BackedUp.
  void emit_backup(std::uint32_t from, const std::vector<std::uint32_t>& order, double score,
                   std::vector<double> terms = {}) {
    if (!sink_) return;
    std::vector<double> values;
    for (std::uint32_t a : order) {
      values.push_back(node_value(a));
      SearchEvent e;
      e.kind = EventKind::NodeUpdated;
      e.node = a;
      e.visits = tree_[a].visits;
      e.value = values.back();
      sink_->on_event(std::move(e));
    }
    emit(EventKind::BackedUp, from, order, std::move(values), score, std::move(terms));
  }

private:
  Strategies s_;
  SearchState state_;
  Iteration it_;
};

// ---- Tree policies.

// UCB1 descent (eq. 7) through fully expanded nodes, the exploitation term being the
// backup's value_of. With exhaustion tracked, exhausted children are passed over and a node
// whose children are all exhausted (or that has none) is marked exhausted, ending the
// descent there.
template <class D>
class UcbDescent : public MctsCore<D>::TreePolicy {
  using Core = MctsCore<D>;

public:
  void select(Core& core, typename Core::Iteration& it) override {
    auto& tree = core.tree_;
    const bool skip = core.tracks_exhaustion();
    std::uint32_t n = core.root_;
    it.path.push_back(n);
    std::vector<std::uint32_t> skipped;  // for the event only
    while (descend(tree[n], skip)) {
      std::uint32_t best = kNoNode;
      double best_u = -std::numeric_limits<double>::infinity();
      for (std::uint32_t c = tree[n].first_child; c != kNoNode; c = tree[c].next_sibling) {
        if (skip && tree[c].has(kExhausted)) {
          if (core.sink_) skipped.push_back(c);
          continue;
        }
        const double u = ucb1(core.node_value(c), tree[c].visits, tree[n].visits, core.params_.c_ucb);
        if (u > best_u) {
          best_u = u;
          best = c;
        }
      }
      if (best == kNoNode) {
        core.mark_exhausted(n);
        break;
      }
      n = best;
      it.path.push_back(n);
      it.ucb.push_back(best_u);
    }
    if (core.sink_) {
      SearchEvent e;
      e.kind = EventKind::Selected;
      e.node = n;
      e.nodes = it.path;
      e.values = it.ucb;
      e.skipped = std::move(skipped);
      core.sink_->on_event(std::move(e));
    }
  }

private:
  static bool descend(const TreeNode<typename D::State>& n, bool skip) {
    if (!n.has(kFullyExpanded) || n.has(kTerminal)) return false;
    return skip ? !n.has(kExhausted) : n.children > 0;
  }
};

// Fast-MCTS: the node the last decision's backtracking chose (the root at first).
template <class D>
class ChosenNode : public MctsCore<D>::TreePolicy {
  using Core = MctsCore<D>;

public:
  void select(Core& core, typename Core::Iteration& it) override { it.path.push_back(core.state().next_expand); }
};

// ---- Expansions.

// One random untried action of the selected node (a uniform draw among its untried
// successors; one that the domain refuses once completed is dropped and another drawn, so
// the draw is uniform among the admitted ones; when every one left is refused, the node is
// fully expanded: a dead end without children, else the iteration selects again). A new node N_stop no-progress transitions deep is terminal. With a horizon
// (standard MCTS), a new node at the goal or SH ahead of the search root is terminal and
// becomes it.horizon, and the node evaluated is always the last of the path (new or not);
// otherwise only a new node is evaluated, and a dead end is marked exhausted.
template <class D>
class OneUntriedAction : public MctsCore<D>::Expansion {
  using Core = MctsCore<D>;
  using State = typename D::State;

public:
  explicit OneUntriedAction(bool horizon) : horizon_(horizon) {}
  void expand(Core& core, typename Core::Iteration& it) override {
    auto& tree = core.tree_;
    const std::uint32_t n = it.path.back();
    if (!tree[n].has(kFullyExpanded) && !tree[n].has(kTerminal) && !tree[n].has(kExhausted)) {
      if (!core.generate(n)) {
        core.mark_exhausted(n);
      } else {
        auto& pend = tree.pending(n);
        State s;
        bool admitted = false;
        while (!admitted && !pend.empty()) {
          const std::uint32_t j = core.rng_.below(static_cast<std::uint32_t>(pend.size()));
          s = pend[j];
          pend[j] = pend.back();
          pend.pop_back();
          admitted = core.domain_.realize(tree[n].state, s);
        }
        if (pend.empty()) {
          tree.release_pending(n);
          tree[n].flags |= kFullyExpanded;
        }
        if (!admitted) {  // every untried action refused: n is fully expanded now
          if (tree[n].children > 0) {
            it.reselect = true;
            return;
          }
          tree[n].flags |= kDeadEnd;
          core.mark_exhausted(n);
          if (horizon_) it.evaluate.push_back(it.path.back());
          else it.evaluate = it.fresh;
          return;
        }
        const std::uint32_t c = core.add_node(n, s);
        const D& dom = core.domain_;
        if (horizon_ && (dom.at_goal(s) || dom.advance(s) - dom.advance(tree[core.root_].state) >= core.params_.sh)) {
          tree[c].flags |= kTerminal;
          it.horizon = c;
        } else if (core.stuck(tree[c].stall)) {
          tree[c].flags |= kTerminal;
        }
        core.emit(EventKind::Expanded, c);
        it.path.push_back(c);
        it.fresh.push_back(c);
      }
    }
    if (horizon_) it.evaluate.push_back(it.path.back());
    else it.evaluate = it.fresh;
  }

private:
  bool horizon_;
};

// Fast-MCTS: every child of the selected node at once (a chain child of the master branch
// already there is kept); each new one is evaluated.
template <class D>
class AllChildren : public MctsCore<D>::Expansion {
  using Core = MctsCore<D>;
  using State = typename D::State;

public:
  void expand(Core& core, typename Core::Iteration& it) override {
    auto& tree = core.tree_;
    const std::uint32_t x = it.path.back();
    core.domain_.successors(tree[x].state, core.scratch_);
    for (State& s : core.scratch_) {
      if (!core.domain_.realize(tree[x].state, s)) continue;  // refused (§7.5 for the hexapod)
      bool present = false;
      for (std::uint32_t c = tree[x].first_child; c != kNoNode && !present; c = tree[c].next_sibling)
        present = tree[c].state == s;
      if (!present) it.fresh.push_back(core.add_node(x, s));
    }
    tree[x].flags |= kFullyExpanded;
    if (tree[x].children == 0) tree[x].flags |= kDeadEnd;
    core.emit(EventKind::Expanded, x, it.fresh);
    it.evaluate = it.fresh;
  }
};

// ---- Evaluations.

// Standard MCTS: pass (1) or not pass (0). The horizon node passes; a terminal node or a
// dead end does not; otherwise a random rollout passes when it reaches the goal or SH
// ahead of the search root (at most step_cap steps).
template <class D>
class PassRollout : public MctsCore<D>::Evaluator {
  using Core = MctsCore<D>;

public:
  typename Core::Evaluation evaluate(Core& core, const typename Core::Iteration& it, std::uint32_t n) override {
    auto& tree = core.tree_;
    typename Core::Evaluation e;
    e.node = n;
    bool pass = false;
    if (n == it.horizon) {
      pass = true;
    } else if (!tree[n].has(kTerminal) && !tree[n].has(kDeadEnd)) {
      const double horizon = core.domain_.advance(tree[core.root_].state) + core.params_.sh;
      const auto r = core.rollout(tree[n].state, tree[n].stall, core.params_.step_cap, horizon, nullptr, n);
      pass = r.goal || r.horizon;
    }
    e.score = pass ? 1.0 : 0.0;
    return e;
  }
};

// Sliding-MCTS: a random rollout of N_SimStepNum steps from the new node c (none from a
// terminal one), scored (eq. 8, docs/model.md §8)
//   J = w_sim J_SimStepL + w_stepexp J_StepExp + w_marginexp J_marginExp + w_dis J_disToPar
//   J_SimStepL  = (rollout end advance - advance of c) / N_SimStepNum (or / the steps
//                 taken when the rollout reached the goal in fewer); 0 when the rollout
//                 ended in a crippled state (D::crippled: the extended model with a leg
//                 broken, docs/model.md §8.7; never in the paper preset)
//   J_StepExp   = mean step length over the path root..c (the root counts with step 0)
//   J_marginExp = mean stability margin over the path root..c
//   J_disToPar  = the step length of c's own transition
template <class D>
class SlidingScore : public MctsCore<D>::Evaluator {
  using Core = MctsCore<D>;

public:
  typename Core::Evaluation evaluate(Core& core, const typename Core::Iteration&, std::uint32_t c) override {
    auto& tree = core.tree_;
    const D& dom = core.domain_;
    const Params& prm = core.params_;
    const auto& s = tree[c].state;
    double reach = dom.advance(s);
    int steps_taken = 0;
    bool goal = false, crippled = false;
    if (!tree[c].has(kTerminal)) {
      const auto r = core.rollout(s, tree[c].stall, prm.n_sim_steps, std::numeric_limits<double>::infinity(), nullptr, c);
      reach = r.end_advance;
      steps_taken = r.steps;
      goal = r.goal;
      crippled = r.crippled;
    }
    const double sim_advance = crippled ? 0.0 : reach - dom.advance(s);
    const double j_sim = sim_advance / (goal && steps_taken > 0 ? steps_taken : prm.n_sim_steps);
    double sum_step = 0, sum_margin = 0;
    int count = 0;
    for (std::uint32_t a = c;; a = tree[a].parent) {
      if (a != core.root_) sum_step += dom.step(tree[a].state);  // the root counts with step 0
      sum_margin += dom.margin(tree[a].state);
      ++count;
      if (a == core.root_) break;
    }
    typename Core::Evaluation e;
    e.node = c;
    e.reach = reach;
    e.score = prm.w_sim_step * j_sim + prm.w_step_exp * sum_step / count + prm.w_margin_exp * sum_margin / count +
              prm.w_dis_to_par * dom.step(s);
    e.terms = {j_sim, sum_step / count, sum_margin / count, dom.step(s)};
    return e;
  }
};

// Fast-MCTS: a rollout from each new node to the end (the goal, stuck, no action, or the
// step cap counted from the tree root), keeping its states; a node already stuck or at the
// step cap is terminal and scores its own advance. The node's reach is the rollout's.
template <class D>
class RolloutToEnd : public MctsCore<D>::Evaluator {
  using Core = MctsCore<D>;

public:
  typename Core::Evaluation evaluate(Core& core, const typename Core::Iteration&, std::uint32_t c) override {
    auto& tree = core.tree_;
    const int cap = core.params_.step_cap;
    typename Core::Evaluation e;
    e.node = c;
    const auto& n = tree[c];
    double d = core.domain_.advance(n.state);
    if (!core.stuck(n.stall) && static_cast<int>(n.depth) < cap) {
      const auto r = core.rollout(n.state, n.stall, cap - static_cast<int>(n.depth),
                                  std::numeric_limits<double>::infinity(), &e.states, c);
      d = r.end_advance;
    } else {
      tree[c].flags |= kTerminal;
    }
    tree[c].reach = d;
    e.reach = e.score = d;
    return e;
  }
};

// ---- Backups.

// Standard MCTS: every node on the path gets a visit and, when the rollout passed, a pass.
template <class D>
class PassCounts : public MctsCore<D>::Backup {
  using Core = MctsCore<D>;

public:
  void backup(Core& core, typename Core::Iteration& it) override {
    const double pass = it.evaluations.front().score;
    for (std::uint32_t a : it.path) {
      ++core.tree_[a].visits;
      core.tree_[a].value += pass;
    }
    core.emit_backup(it.path.back(), it.path, pass);
  }
  // X = N_pass / N_visit (0 before the first visit).
  double value_of(const TreeNode<typename D::State>& n) const override { return n.visits ? n.value / n.visits : 0.0; }
};

// Sliding-MCTS: the new node takes its score; each ancestor up to the sliding root keeps the
// maximum (its first visit takes the score), and the farthest reach. A terminal new node is
// then exhausted.
template <class D>
class MaxBackup : public MctsCore<D>::Backup {
  using Core = MctsCore<D>;

public:
  void backup(Core& core, typename Core::Iteration& it) override {
    if (it.evaluations.empty()) return;  // nothing was expanded
    auto& tree = core.tree_;
    const auto& ev = it.evaluations.front();
    const std::uint32_t c = ev.node;
    tree[c].value = ev.score;
    tree[c].visits = 1;
    tree[c].reach = ev.reach;
    std::vector<std::uint32_t> up{c};  // c first, up to the root
    for (std::uint32_t a = c; a != core.root_;) {
      a = tree[a].parent;
      auto& node = tree[a];
      ++node.visits;
      node.value = node.visits == 1 ? ev.score : std::max(node.value, ev.score);
      node.reach = std::max(node.reach, ev.reach);
      if (core.sink_) up.push_back(a);
    }
    core.emit_backup(c, up, ev.score, ev.terms);
    if (tree[c].has(kTerminal)) core.mark_exhausted(c);
  }
};

// Fast-MCTS: the farthest of the new nodes' rollouts (the first of equals), if it goes
// farther than the master branch, becomes the master branch: its states are added to the
// tree as a chain below that node. A master branch that reaches the goal is committed.
template <class D>
class MasterBranchUpdate : public MctsCore<D>::Backup {
  using Core = MctsCore<D>;

public:
  void backup(Core& core, typename Core::Iteration& it) override {
    auto& tree = core.tree_;
    auto& st = core.state();
    const typename Core::Evaluation* best = nullptr;
    for (const auto& e : it.evaluations)
      if (!best || e.reach > best->reach) best = &e;
    if (!best || best->reach <= st.best_reach) return;
    std::uint32_t n = best->node;
    for (const auto& s : best->states) {
      n = core.add_node(n, s);
      tree[n].reach = best->reach;
    }
    st.master_end = n;
    st.best_reach = best->reach;
    if (core.sink_) core.emit(EventKind::MasterBranch, n, tree.path(core.root_, n), {}, best->reach);
    if (core.domain_.at_goal(tree[n].state)) core.commit_goal(n);
  }
};

// ---- Decisions.

// Standard MCTS: a search ends when a node SH ahead (or at the goal) was added (its path is
// committed) or after N_iter iterations, at the node cap, or when the root is a dead end
// (the most-visited root child is committed, the first of equals); the next search starts
// a fresh tree at the end of what was committed.
template <class D>
class MostVisitedCommit : public MctsCore<D>::Decision {
  using Core = MctsCore<D>;

public:
  void start(Core&) override {}
  void begin(Core& core) override {
    if (!fresh_) return;
    core.reset_tree(core.committed_.back(), core.committed_stall_.back());
    core.state().samples = 0;
    fresh_ = false;
  }
  void decide(Core& core, typename Core::Iteration& it) override {
    auto& tree = core.tree_;
    const std::uint32_t root = core.root_;
    if (it.horizon != kNoNode) {
      fresh_ = core.commit_path(root, it.horizon);
      return;
    }
    if (core.state().samples >= core.params_.n_iter || core.node_cap_reached() || tree[root].has(kDeadEnd)) {
      std::uint32_t best = kNoNode;
      for (std::uint32_t c = tree[root].first_child; c != kNoNode; c = tree[c].next_sibling)
        if (best == kNoNode || tree[c].visits > tree[best].visits) best = c;
      if (best == kNoNode) return core.finish(StopReason::NoFeasibleAction);
      fresh_ = core.commit_path(root, best);
    }
  }

private:
  bool fresh_ = true;
};

// What the sliding decision sees of one root child.
struct SlideCandidate {
  double value;   // max J below it
  bool dead_end;  // it has no non-null action
};
struct SlideChoice {
  int index = -1;  // the child to slide to, or -1 with `stop` set
  Stop stop;
};
// The sliding decision (Sliding-MCTS and its root-parallel form): no slide when the farthest
// rollout from the root got less than ε ahead; else the best child (C = 0: highest value,
// the first of equals) that is not a dead end. `candidates()` is asked for only after the
// progress check.
template <class F>
SlideChoice slide_choice(double ahead, double progress_eps, F&& candidates) {
  SlideChoice out;
  if (ahead < progress_eps) {
    out.stop = Stop(StopReason::RolloutNoProgress, {0, ahead, {}});
    return out;
  }
  const std::vector<SlideCandidate> cands = candidates();
  double best_v = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < cands.size(); ++k)
    if (!cands[k].dead_end && cands[k].value > best_v) {
      best_v = cands[k].value;
      out.index = static_cast<int>(k);
    }
  if (out.index < 0) out.stop = Stop(cands.empty() ? StopReason::NoFeasibleAction : StopReason::SlidingRootDeadEnds);
  return out;
}

// Sliding-MCTS: after N_Samp samples (or when the root is exhausted) the root slides to its
// best child that is not a dead end, committing it and keeping its subtree; the node cap
// ends the run between decisions.
template <class D>
class SlideRoot : public MctsCore<D>::Decision {
  using Core = MctsCore<D>;

public:
  void start(Core& core) override {
    const auto& start = core.committed_.back();
    core.reset_tree(start, 0);
    core.tree_[core.root_].reach = core.domain_.advance(start);
  }
  void decide(Core& core, typename Core::Iteration&) override {
    if (core.state().samples >= core.params_.n_samp || core.tree_[core.root_].has(kExhausted)) slide(core);
    else if (core.node_cap_reached()) core.stop_at_node_cap();
  }

private:
  void slide(Core& core) {
    auto& tree = core.tree_;
    core.state().samples = 0;
    const std::uint32_t root = core.root_;
    std::vector<std::uint32_t> children;
    const SlideChoice choice =
        slide_choice(tree[root].reach - core.domain_.advance(tree[root].state), core.params_.progress_eps, [&] {
          std::vector<SlideCandidate> out;
          for (std::uint32_t c = tree[root].first_child; c != kNoNode; c = tree[c].next_sibling) {
            children.push_back(c);
            out.push_back({tree[c].value, !core.has_action(c)});
          }
          return out;
        });
    if (choice.index < 0) return core.finish(choice.stop);
    const std::uint32_t best = children[static_cast<std::size_t>(choice.index)];
    if (!core.commit_path(root, best)) return;
    core.root_ = best;
    if (core.sink_) {
      SearchEvent e;
      e.kind = EventKind::RootSlid;
      e.node = best;
      e.parent = root;
      core.sink_->on_event(std::move(e));
    }
    if (core.node_cap_reached()) core.stop_at_node_cap();
  }
};

// Fast-MCTS: at the node cap the master branch is committed (budget); else the search
// backtracks from the master branch's far end towards the root to the nearest node not yet
// expanded (not stuck, above the step cap), which the next iteration expands; when there is
// none the master branch is committed (stuck).
template <class D>
class MasterBranchBacktrack : public MctsCore<D>::Decision {
  using Core = MctsCore<D>;

public:
  void start(Core& core) override {
    const auto& start = core.committed_.back();
    core.reset_tree(start, 0);
    auto& st = core.state();
    st.next_expand = st.master_end = core.root_;
    st.best_reach = core.domain_.advance(start);
    core.tree_[core.root_].reach = st.best_reach;
  }
  void decide(Core& core, typename Core::Iteration&) override {
    auto& tree = core.tree_;
    auto& st = core.state();
    if (core.node_cap_reached()) return core.commit_and_stop(st.master_end, core.node_cap_stop());
    for (std::uint32_t n = st.master_end; n != kNoNode; n = tree[n].parent) {
      const auto& node = tree[n];
      if (!node.has(kFullyExpanded) && !core.stuck(node.stall) && static_cast<int>(node.depth) < core.params_.step_cap) {
        st.next_expand = n;
        return;
      }
    }
    core.commit_and_stop(st.master_end, Stop(StopReason::MasterBranchExhausted));
  }
};

}  // namespace hexplan
