#pragma once
// Search events: small values the planners emit into a sink while they run (node added,
// stats updated, the phases of an iteration, master branch changed, root slid, step
// committed, finished). The core never knows who listens; with no sink (nullptr) nothing
// is built and nothing is emitted.
#include "geometry/polygon.h"

#include <cstdint>
#include <vector>

namespace hexplan {

constexpr std::uint32_t kNoNode = 0xFFFFFFFFu;

enum class EventKind : std::uint8_t {
  NodeAdded,      // node, parent, depth, action (support state), step, advance, visits, value
  NodeUpdated,    // node, visits, value (one per node a backup changed)
  Selected,       // nodes: the path from the root; values: each child's UCB term;
                  // skipped: children passed over as exhausted (Sliding-MCTS)
  Expanded,       // node: the new node (or the node whose children were all generated)
  Rollout,        // node: where it started; points: body positions; value: its advance (m)
  BackedUp,       // node: where the backup started; nodes: the path up; value: the score;
                  // terms: Sliding-MCTS's J_SimStepL, J_StepExp, J_marginExp, J_disToPar
  MasterBranch,   // nodes: the new master branch from the root (Fast-MCTS); value: its reach
  RootSlid,       // node: the new root, parent: the old one (Sliding-MCTS)
  SearchReset,    // node: the new search root (standard MCTS starts a fresh tree)
  StepCommitted,  // step: the committed transition's index in the plan; node: its node
  Finished,       // the run ended (the result is read from the run)
};

struct SearchEvent {
  EventKind kind = EventKind::NodeAdded;
  std::uint32_t node = kNoNode;
  std::uint32_t parent = kNoNode;
  std::uint32_t depth = 0;
  std::uint32_t visits = 0;
  int action = 0;        // the domain's action code (support-state mask for the hexapod)
  int step_index = 0;    // StepCommitted: index of the state in the plan
  double value = 0;      // node value / score / rollout advance, by kind
  double step = 0;       // m, the node's step length
  double advance = 0;    // m, the node's forward position
  std::vector<std::uint32_t> nodes;
  std::vector<double> values;
  std::vector<Vec2> points;
  std::vector<std::uint32_t> skipped;  // Selected: exhausted children UCB did not consider
  std::vector<double> terms;           // BackedUp: the unweighted terms of the score
};

class EventSink {
public:
  virtual ~EventSink() = default;
  virtual void on_event(SearchEvent&& event) = 0;
};

}  // namespace hexplan
