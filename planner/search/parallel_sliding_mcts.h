#pragma once
// Root-parallel Sliding-MCTS: T independent Sliding-MCTS trees, one per thread, each with
// its own domain (the transition model keeps per-thread scratch buffers) and its own seed,
// share every decision. Each tree takes its share of the N_Samp samples from the common
// root; the root children are then merged by state (values by maximum, as the backup
// does; visits summed) and every tree slides to the merged best child, chosen by
// Sliding-MCTS's own decision rule (slide_choice, search/mcts_core.h). The trees share
// nothing while they sample, so no lock and no virtual loss is needed, and for a given T
// the plan is deterministic. One iterate() is one whole decision.
#include "search/sliding_mcts.h"

#include <algorithm>
#include <memory>
#include <thread>

namespace hexplan {

template <class D>
class ParallelSlidingMcts : public SearchRun<D> {
  using Base = SearchRun<D>;
  using State = typename D::State;
  using Worker = SlidingMcts<D>;

public:
  // domains.size() workers; domains[0] is also the run's own domain.
  ParallelSlidingMcts(const std::vector<const D*>& domains, const Params& params, std::uint64_t seed,
                      const State& start, EventSink* sink)
      : Base(*domains.front(), params, seed, start, sink) {
    for (std::size_t w = 0; w < domains.size(); ++w)
      workers_.push_back(std::make_unique<Worker>(*domains[w], params, seed + 0x9E3779B97F4A7C15ULL * w, start, nullptr));
    children_.resize(workers_.size());
    this->check_start();
  }

  // The first worker's tree stands for the search (progress, tree export).
  const Tree<State>& tree() const override { return workers_.front()->tree(); }
  std::uint32_t root() const override { return workers_.front()->root(); }
  void release_untried() override {
    for (auto& w : workers_) w->release_untried();
    Base::release_untried();
  }
  void iterate() override {
    if (this->finished()) return;
    const Params& prm = this->params_;
    const int n = static_cast<int>(workers_.size());
    // Sampling: worker w takes N_Samp / T samples (the first N_Samp % T one more).
    std::vector<std::thread> threads;
    for (int w = 1; w < n; ++w) threads.emplace_back([this, w, n] { run_samples(w, n); });
    run_samples(0, n);
    for (auto& t : threads) t.join();
    this->iterations_ += static_cast<std::uint64_t>(prm.n_samp);
    this->rollouts_ = this->nodes_created_ = 0;
    for (const auto& w : workers_) {
      this->rollouts_ += w->rollouts();
      this->nodes_created_ += w->nodes_created();
    }
    // A goal found by any worker (the lowest index first) is committed with its path.
    for (const auto& w : workers_)
      if (w->status() == PlanStatus::Goal) {
        for (const State& s : w->goal_path())
          if (!this->commit_state(s, 0, kNoNode)) return;
        return;
      }
    // The decision, on the merged root children: Sliding-MCTS's own (slide_choice).
    double reach = 0;
    for (const auto& w : workers_) reach = std::max(reach, w->root_reach());
    std::vector<typename Worker::RootChild> merged;
    const SlideChoice choice = slide_choice(reach - this->domain_.advance(this->committed_.back()), prm.progress_eps, [&] {
      merged = merge_root_children(children_);
      std::vector<SlideCandidate> out;
      for (const auto& m : merged) out.push_back(m.candidate);
      return out;
    });
    if (choice.index < 0) return this->finish(choice.stop);
    const auto* best = &merged[static_cast<std::size_t>(choice.index)];
    const State next = best->state;
    const std::uint8_t stall = this->stall_after(this->committed_.back(), this->committed_stall_.back(), next);
    if (!this->commit_state(next, stall, kNoNode)) return;
    for (auto& w : workers_) w->slide_to(next);
    if (this->sink_) {
      SearchEvent e;
      e.kind = EventKind::RootSlid;
      this->sink_->on_event(std::move(e));
    }
    std::size_t size = 0;
    for (const auto& w : workers_) size += w->tree().size();
    if (size >= static_cast<std::size_t>(prm.max_nodes)) this->stop_at_node_cap();
  }

  // The workers' root children merged by state, in order of first appearance (worker by
  // worker): the value is the maximum (as the backup does), the visits are summed, and a
  // child is a dead end when any worker found it one.
  static std::vector<typename Worker::RootChild> merge_root_children(
      const std::vector<std::vector<typename Worker::RootChild>>& per_worker) {
    std::vector<typename Worker::RootChild> merged;
    for (const auto& children : per_worker)
      for (const auto& c : children) {
        auto it = std::find_if(merged.begin(), merged.end(), [&](const auto& m) { return m.state == c.state; });
        if (it == merged.end()) {
          merged.push_back(c);
        } else {
          it->candidate.value = std::max(it->candidate.value, c.candidate.value);
          it->visits += c.visits;
          it->candidate.dead_end = it->candidate.dead_end || c.candidate.dead_end;
        }
      }
    return merged;
  }

private:
  // Worker w's share of the samples, then its view of the root children (whose dead-end
  // checks expand each child once: parallel work too).
  void run_samples(int w, int n) {
    Worker& worker = *workers_[w];
    const int share = this->params_.n_samp / n + (w < this->params_.n_samp % n ? 1 : 0);
    for (int k = 0; k < share && !worker.finished() && !worker.root_exhausted(); ++k) worker.sample();
    children_[w].clear();
    if (worker.status() != PlanStatus::Goal) children_[w] = worker.root_children();
  }

  std::vector<std::unique_ptr<Worker>> workers_;
  std::vector<std::vector<typename Worker::RootChild>> children_;  // per worker, per decision
};

}  // namespace hexplan
