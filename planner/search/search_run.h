#pragma once
// The run interface every method shares (the MCTS configurations of search/mcts_core.h and
// the gaits of gait/periodic_gait.h): a run advances one iteration per iterate() call; a
// full run is `while (!finished()) iterate();`, and the server's step-through calls exactly
// the same function. It owns the committed plan, the stop reason, the counters, the
// rollout, the event sink, and the one copy of the rules every committed transition is
// checked against: the goal, the progress rule (N_stop by default), the step cap.
//
// A Domain D provides:
//   using State;
//   void successors(const State&, std::vector<State>&) const;  // the action space, fixed order
//   bool realize(const State& parent, State& s) const;  // completes a listed successor before
//                                        // it enters the tree (a domain may list some
//                                        // unfinished: the hexapod's landings); false: the
//                                        // completed action is not in the action space
//                                        // (a constraint that needs the completion refuses
//                                        // it: the hexapod's §7.5) and never enters the tree
//   bool rollout_step(const State&, Rng&, State& next) const;  // the rollout policy; false: none
//   double advance(const State&) const;  // m, progress along the start-goal direction
//   double step(const State&) const;     // m, length of the transition that reached it
//   double margin(const State&) const;   // m, stability margin
//   bool at_goal(const State&) const;
//   Vec2 position(const State&) const;   // for drawing (events)
//   int action_code(const State&) const; // e.g. the support state (events)
// and optionally
//   bool crippled(const State&) const;   // the walk cannot go on from here (false if absent)
#include "core/params.h"
#include "core/random.h"
#include "search/stop.h"
#include "search/tree.h"

#include <string>
#include <utility>
#include <vector>

namespace hexplan {

// D::crippled(s) when the domain has it, else false (the test domains have none).
template <class D, class S>
auto domain_crippled(const D& d, const S& s, int) -> decltype(d.crippled(s)) {
  return d.crippled(s);
}
template <class D, class S>
bool domain_crippled(const D&, const S&, long) {
  return false;
}

template <class D>
class SearchRun {
public:
  using State = typename D::State;

  SearchRun(const D& domain, const Params& params, std::uint64_t seed, const State& start, EventSink* sink)
      : domain_(domain), params_(params), rng_(seed), sink_(sink) {
    committed_.push_back(start);
    committed_stall_.push_back(0);
  }
  virtual ~SearchRun() = default;

  virtual void iterate() = 0;
  bool finished() const { return stop_.reason != StopReason::None; }
  PlanStatus status() const { return stop_.status(); }
  const Stop& stop() const { return stop_; }
  const std::string& reason() const { return stop_.message; }
  const std::vector<State>& committed() const { return committed_; }
  virtual const Tree<State>& tree() const { return tree_; }
  // A finished run's trees keep only what reads need (Tree::release_untried).
  virtual void release_untried() { tree_.release_untried(); }
  // The current search root; kNoNode for a run without a search tree (the gaits).
  virtual std::uint32_t root() const { return root_; }
  // The tree node of the last committed state (kNoNode when it is not in the tree).
  std::uint32_t last_committed_node() const { return last_committed_node_; }
  std::uint64_t nodes_created() const { return nodes_created_; }
  std::uint64_t rollouts() const { return rollouts_; }
  std::uint64_t iterations() const { return iterations_; }

  // A node's value as the tree export and the events show it. Its meaning is the
  // configuration's (see search/mcts_core.h): by default TreeNode::value itself.
  virtual double node_value(std::uint32_t node) const { return tree()[node].value; }
  // The node whose path from the root the tree export marks as the plan: the last committed
  // node (it may lie below the sliding root when the goal was committed with its path), else
  // the search root. Fast-MCTS: the master branch's far end while it runs.
  virtual std::uint32_t plan_end() const {
    const std::uint32_t end = last_committed_node_;
    return end == kNoNode || end >= tree().size() ? root() : end;
  }
  // Fast-MCTS: the master branch, root first; empty for the other methods.
  virtual std::vector<std::uint32_t> master_branch() const { return {}; }

  // A continued plan (PlanRequest::prefix): the states before the start, first to last, put
  // in front of the committed plan before the first iteration. The search itself starts
  // from the start state as always; only the plan's numbering (step_index, the step cap)
  // counts the earlier states.
  void prepend_committed(const std::vector<State>& earlier) {
    committed_.insert(committed_.begin(), earlier.begin(), earlier.end());
    committed_stall_.insert(committed_stall_.begin(), earlier.size(), 0);
  }
  // Ends the run now (time limit, cancel: reasons decided outside the run). No effect on a
  // finished run.
  void stop_now(StopReason reason, const StopDetail& detail = {}) { finish(reason, detail); }

  // The stall count after the transition parent -> child: consecutive transitions that
  // advanced less than ε (progress_eps), saturating at 255.
  std::uint8_t stall_after(const State& parent, std::uint8_t parent_stall, const State& child) const {
    if (domain_.advance(child) - domain_.advance(parent) < params_.progress_eps)
      return static_cast<std::uint8_t>(std::min(parent_stall + 1, 255));
    return 0;
  }
  // N_stop: a state this many no-progress transitions deep is stuck.
  bool stuck(std::uint8_t stall) const { return stall >= params_.n_stop; }

protected:
  struct RolloutResult {
    double end_advance = 0;  // m
    int steps = 0;
    bool goal = false;
    bool horizon = false;    // reached stop_advance
    bool crippled = false;   // it ended in a crippled state (D::crippled)
  };

  // Rolls out from `from` with the domain's policy until the goal, `stop_advance`, the
  // stuck rule (the stall count carries on from `stall`), no action, or `max_steps`.
  RolloutResult rollout(const State& from, std::uint8_t stall, int max_steps, double stop_advance,
                        std::vector<State>* states, std::uint32_t node_for_event) {
    ++rollouts_;
    RolloutResult r;
    State cur = from, next;
    std::vector<Vec2> points;
    if (sink_) points.push_back(domain_.position(from));
    while (true) {
      if (domain_.at_goal(cur)) { r.goal = true; break; }
      if (domain_.advance(cur) >= stop_advance) { r.horizon = true; break; }
      if (stuck(stall) || r.steps >= max_steps) break;
      if (!domain_.rollout_step(cur, rng_, next)) break;
      stall = stall_after(cur, stall, next);
      cur = next;
      ++r.steps;
      if (states) states->push_back(cur);
      if (sink_) points.push_back(domain_.position(cur));
    }
    r.end_advance = domain_.advance(cur);
    r.crippled = domain_crippled(domain_, cur, 0);
    if (sink_) {
      SearchEvent e;
      e.kind = EventKind::Rollout;
      e.node = node_for_event;
      e.value = r.end_advance;
      e.points = std::move(points);
      sink_->on_event(std::move(e));
    }
    return r;
  }

  // The progress rule checked after each committed transition (stall: its count of
  // consecutive no-progress transitions): N_stop, unless a configuration has its own (the
  // wave gait's whole-cycle window, which keeps its own window of the transitions it was
  // shown). A Stop without reason lets the run go on.
  virtual Stop progress_stop(const State& /*state*/, std::uint8_t stall) {
    if (!stuck(stall)) return {};
    return Stop(StopReason::NoProgress, {params_.n_stop, params_.progress_eps, no_progress_wording_});
  }

  // Appends the tree path below `from` (exclusive) down to `to` to the plan, applying the
  // shared stop rules. Returns false when the run finished.
  bool commit_path(std::uint32_t from, std::uint32_t to) {
    const std::vector<std::uint32_t> p = tree_.path(from, to);
    for (std::size_t k = 1; k < p.size(); ++k)
      if (!commit_state(tree_[p[k]].state, tree_[p[k]].stall, p[k])) return false;
    return true;
  }
  // Appends one state (its stall count: consecutive no-progress transitions ending there)
  // and checks it: the goal, the progress rule, the step cap. Returns false when the run
  // finished.
  bool commit_state(const State& s, std::uint8_t stall, std::uint32_t node) {
    last_committed_node_ = node;
    committed_.push_back(s);
    committed_stall_.push_back(stall);
    if (sink_) {
      SearchEvent e;
      e.kind = EventKind::StepCommitted;
      e.node = node;
      e.step_index = static_cast<int>(committed_.size() - 1);
      sink_->on_event(std::move(e));
    }
    if (domain_.at_goal(s)) {
      finish(StopReason::ReachedGoal);
      return false;
    }
    if (Stop p = progress_stop(s, stall); p.reason != StopReason::None) {
      finish(std::move(p));
      return false;
    }
    if (static_cast<int>(committed_.size()) - 1 >= params_.step_cap) {
      finish(StopReason::StepCap, {params_.step_cap, 0, {}});
      return false;
    }
    return true;
  }
  // The start rule every configuration applies once it is set up.
  void check_start() {
    if (domain_.at_goal(committed_.back())) finish(StopReason::StartAtGoal);
  }
  bool node_cap_reached() const { return tree_.size() >= static_cast<std::size_t>(params_.max_nodes); }
  Stop node_cap_stop() const { return Stop(StopReason::NodeCap, {params_.max_nodes, 0, {}}); }
  void stop_at_node_cap() { finish(node_cap_stop()); }

  void finish(StopReason reason, const StopDetail& detail = {}) { finish(Stop(reason, detail)); }
  void finish(Stop stop) {
    if (finished()) return;
    stop_ = std::move(stop);
    emit(EventKind::Finished, kNoNode);
  }

  std::uint32_t add_node(std::uint32_t parent, const State& s) {
    const auto& p = tree_[parent];
    const std::uint32_t id = tree_.add_child(parent, s, stall_after(p.state, p.stall, s));
    ++nodes_created_;
    if (sink_) emit_node_added(id);
    return id;
  }
  std::uint32_t reset_tree(const State& s, std::uint8_t stall) {
    root_ = tree_.add_root(s);
    tree_[root_].stall = stall;
    ++nodes_created_;
    if (sink_) {
      SearchEvent e;
      e.kind = EventKind::SearchReset;
      e.node = root_;
      sink_->on_event(std::move(e));
      emit_node_added(root_);
    }
    return root_;
  }
  void emit_node_added(std::uint32_t id) {
    const auto& n = tree_[id];
    SearchEvent e;
    e.kind = EventKind::NodeAdded;
    e.node = id;
    e.parent = n.parent;
    e.depth = n.depth;
    e.visits = n.visits;
    e.value = n.value;
    e.action = domain_.action_code(n.state);
    e.step = domain_.step(n.state);
    e.advance = domain_.advance(n.state);
    e.points.push_back(domain_.position(n.state));
    sink_->on_event(std::move(e));
  }
  void emit(EventKind kind, std::uint32_t node, std::vector<std::uint32_t> nodes = {},
            std::vector<double> values = {}, double value = 0, std::vector<double> terms = {}) {
    if (!sink_) return;
    SearchEvent e;
    e.kind = kind;
    e.node = node;
    e.value = value;
    e.nodes = std::move(nodes);
    e.values = std::move(values);
    e.terms = std::move(terms);
    sink_->on_event(std::move(e));
  }

  const D& domain_;
  Params params_;
  Rng rng_;
  EventSink* sink_;
  Tree<State> tree_;
  std::uint32_t root_ = 0;
  std::uint32_t last_committed_node_ = kNoNode;
  std::vector<State> committed_;
  std::vector<std::uint8_t> committed_stall_;
  Stop stop_;
  // How the N_stop message names ε (empty: "<ε> m"); the gaits say "the progress threshold".
  std::string no_progress_wording_;
  std::uint64_t nodes_created_ = 0, rollouts_ = 0, iterations_ = 0;
  std::vector<State> scratch_;
};

}  // namespace hexplan
