#pragma once
// Why a run stopped: one enum for every method (the searches and the gaits), the server and
// the bench, with the sentence a plan reports (stop_message) and the status it implies
// (stop_status). A run holds a Stop: the reason and its message, written once when it stops.
#include <cstdint>
#include <string>

namespace hexplan {

// A run's status, derived from its stop reason (Running while it has none).
enum class PlanStatus { Running, Goal, Stuck, Budget, Cancelled };
using SearchStatus = PlanStatus;

enum class StopReason : std::uint8_t {
  None,                   // still running
  ReachedGoal,            // a committed state is at the goal
  StartAtGoal,            // the start (or a continued plan's last state) is at the goal
  CannotStand,            // the start state has no feasible support state
  NoFeasibleAction,       // the state to act from has no non-null feasible action
  ScheduledStepFailed,    // a periodic gait's scheduled transition is infeasible
  SlidingRootDeadEnds,    // every child of the sliding root is a dead end (Sliding-MCTS)
  RolloutNoProgress,      // the farthest rollout from the sliding root got under ε ahead
  MasterBranchExhausted,  // Fast-MCTS: every node from the master branch's end to the root is expanded
  NoProgress,             // N_stop consecutive committed transitions advanced less than ε
  WaveCycleNoProgress,    // the wave gait: a whole cycle (6 transitions) advanced less than ε
  StepCap,                // the plan holds step_cap transitions
  NodeCap,                // the search tree holds max_nodes nodes
  TimeLimit,              // planning time reached time_limit_s
  Cancelled,              // cancelled by the caller
  CancelledAtEnd,         // cancelled during the iteration that would have ended the run anyway
};

// What a message needs besides the reason (which fields a reason reads: see stop_message).
struct StopDetail {
  long count = 0;     // N_stop, the step cap, the node cap
  double amount = 0;  // m: ε for NoProgress, how far ahead for RolloutNoProgress
  std::string text;   // CannotStand: why; ScheduledStepFailed: "<gait>: <why>";
                      // NoProgress: the threshold's wording (empty: "<ε> m");
                      // CancelledAtEnd: the message of the stop it replaced
};

// The sentence of result.reason (byte for byte what the plans have always said).
std::string stop_message(StopReason reason, const StopDetail& detail = {});
// goal, stuck, budget or cancelled; Running for StopReason::None.
PlanStatus stop_status(StopReason reason);
// A machine-readable name ("reached_goal", "time_limit", ...), for the plan's result.stop.
const char* stop_code(StopReason reason);
// The reason with that code, or false.
bool stop_from_code(const std::string& code, StopReason& out);

struct Stop {
  StopReason reason = StopReason::None;
  std::string message;  // stop_message(reason, detail)
  Stop() = default;
  Stop(StopReason r, const StopDetail& d = {}) : reason(r), message(stop_message(r, d)) {}
  PlanStatus status() const { return stop_status(reason); }
};

// A length in metres as the messages print it: std::to_string without trailing zeros.
std::string format_metres(double v);

}  // namespace hexplan
