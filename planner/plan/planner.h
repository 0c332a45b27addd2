#pragma once
// One planning run of any method, advanced one iteration at a time: an MCTS iteration for
// the search methods, one transition for the gaits. The command line runs it to the end;
// the server steps, pauses and cancels it through exactly the same calls.
#include "plan/plan.h"
#include "search/events.h"

#include <atomic>
#include <chrono>
#include <memory>

namespace hexplan {

struct PlanRequest {
  MapSpec map;
  RobotGeometry robot;
  Params params;
  Method method = Method::FreeGait;
  std::uint64_t seed = 1;
  LegMask broken = 0;     // legs broken at the start (step 0)
  FaultSchedule faults;   // legs that break later, at their step (docs/model.md §7.3)
  // Continue an earlier plan ("replan from here", docs/model.md §7.3): its states 0..k,
  // planned on the same map and robot. The run starts from the last one, as state k with the
  // legs `schedule()` breaks by step k; the plan holds these k+1 states, then the new ones.
  // Empty: start at the map's start. PlanRun throws std::invalid_argument when a foot on the
  // ground is not on a foothold of the map.
  std::vector<StateRecord> prefix;
  // Both together: the run's fault schedule (a leg in `broken` breaks at step 0).
  FaultSchedule schedule() const {
    FaultSchedule f = faults;
    for (int i = 0; i < kLegs; ++i)
      if (has_leg(broken, i)) f.step[i] = 0;
    return f;
  }
};

struct RunProgress {
  std::uint64_t iterations = 0;
  std::uint64_t nodes = 0;       // nodes created so far
  std::uint64_t tree_size = 0;   // nodes in the current tree arena
  // Bytes the search tree holds on the heap (Tree::bytes(): the node arena's capacity and
  // the untried successors of partly expanded nodes); 0 for the gaits. The process's RSS
  // for a tree is a little above this (allocator overhead; docs/api.md "Large reads and memory").
  std::uint64_t tree_bytes = 0;
  int steps = 0;                 // committed transitions
  double advance = 0;            // m, of the last committed state
  double frontier = 0;           // m, farthest advance known to the search
};

class PlanRun {
public:
  // Throws std::invalid_argument on an impossible request (bad leg set, map too large).
  explicit PlanRun(PlanRequest request, EventSink* sink = nullptr);
  ~PlanRun();
  PlanRun(const PlanRun&) = delete;
  PlanRun& operator=(const PlanRun&) = delete;

  // One iteration; false once the run has finished.
  bool iterate();
  void run_to_end() {
    while (iterate()) {
    }
  }
  bool finished() const;
  // Ends the run with status cancelled at the next iteration boundary (any thread).
  void cancel() { cancel_requested_ = true; }

  // The plan so far (all committed states) with the result; complete once finished.
  Plan plan() const;
  RunProgress progress() const;
  const PlanRequest& request() const { return request_; }
  const Robot& robot() const;
  const Terrain& terrain() const;
  const TransitionModel& model() const;
  // The committed state sequence (start first).
  const std::vector<HexState>& committed() const;
  // The search tree (empty for the gaits).
  std::vector<TreeNodeRecord> tree_records() const;
  // Once finished: frees what only further search needs (the tree's untried successors and
  // spare arena), so a kept tree costs ~128 bytes a node; reads are unchanged. A no-op
  // while the run has not finished.
  void release_search_memory();
  StateRecord record(const HexState& s) const;
  // The current search root (Sliding: the sliding root; standard: this search's root), or
  // kNoNode for the gaits.
  std::uint32_t search_root() const;
  // Fast-MCTS: the master branch, root first (empty for other methods).
  std::vector<std::uint32_t> master_branch() const;
  // The state of a tree node (search methods), for "click a node to see its state".
  std::optional<HexState> node_state(std::uint32_t node) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  PlanRequest request_;
  std::atomic<bool> cancel_requested_{false};
};

// Plans to the end and returns the plan (the `hexplan plan` path).
Plan make_plan(const PlanRequest& request);

}  // namespace hexplan
