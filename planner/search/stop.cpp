#include "search/stop.h"

#include <algorithm>

namespace hexplan {

std::string format_metres(double v) {
  std::string s = std::to_string(v);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

std::string stop_message(StopReason reason, const StopDetail& d) {
  switch (reason) {
    case StopReason::None: return "";
    case StopReason::ReachedGoal: return "reached the goal";
    case StopReason::StartAtGoal: return "the start is at the goal";
    case StopReason::CannotStand: return "the robot cannot stand: " + d.text;
    case StopReason::NoFeasibleAction: return "no non-null feasible action";
    case StopReason::ScheduledStepFailed: return d.text;
    case StopReason::SlidingRootDeadEnds: return "every child of the sliding root is a dead end";
    case StopReason::RolloutNoProgress:
      return "the farthest rollout from the sliding root got only " + format_metres(std::max(0.0, d.amount)) + " m ahead";
    case StopReason::MasterBranchExhausted: return "every node on the master branch's path to the root is expanded";
    case StopReason::NoProgress:
      return std::to_string(d.count) + " consecutive transitions advanced less than " +
             (d.text.empty() ? format_metres(d.amount) + " m" : d.text);
    case StopReason::WaveCycleNoProgress:
      return "a whole wave cycle (6 transitions) advanced less than the progress threshold";
    case StopReason::StepCap: return "reached the step cap of " + std::to_string(d.count) + " transitions";
    case StopReason::NodeCap: return "reached the node cap of " + std::to_string(d.count) + " nodes";
    case StopReason::TimeLimit: return "reached the time limit";
    case StopReason::Cancelled: return "cancelled";
    case StopReason::CancelledAtEnd: return "cancelled (during the iteration that would have ended the run: " + d.text + ")";
  }
  return "";
}

PlanStatus stop_status(StopReason reason) {
  switch (reason) {
    case StopReason::None: return PlanStatus::Running;
    case StopReason::ReachedGoal:
    case StopReason::StartAtGoal: return PlanStatus::Goal;
    case StopReason::CannotStand:
    case StopReason::NoFeasibleAction:
    case StopReason::ScheduledStepFailed:
    case StopReason::SlidingRootDeadEnds:
    case StopReason::RolloutNoProgress:
    case StopReason::MasterBranchExhausted:
    case StopReason::NoProgress:
    case StopReason::WaveCycleNoProgress: return PlanStatus::Stuck;
    case StopReason::StepCap:
    case StopReason::NodeCap:
    case StopReason::TimeLimit: return PlanStatus::Budget;
    case StopReason::Cancelled:
    case StopReason::CancelledAtEnd: return PlanStatus::Cancelled;
  }
  return PlanStatus::Running;
}

namespace {
struct CodeName {
  StopReason reason;
  const char* code;
};
constexpr CodeName kCodes[] = {
    {StopReason::None, "none"},
    {StopReason::ReachedGoal, "reached_goal"},
    {StopReason::StartAtGoal, "start_at_goal"},
    {StopReason::CannotStand, "cannot_stand"},
    {StopReason::NoFeasibleAction, "no_feasible_action"},
    {StopReason::ScheduledStepFailed, "scheduled_step_failed"},
    {StopReason::SlidingRootDeadEnds, "sliding_root_dead_ends"},
    {StopReason::RolloutNoProgress, "rollout_no_progress"},
    {StopReason::MasterBranchExhausted, "master_branch_exhausted"},
    {StopReason::NoProgress, "no_progress"},
    {StopReason::WaveCycleNoProgress, "wave_cycle_no_progress"},
    {StopReason::StepCap, "step_cap"},
    {StopReason::NodeCap, "node_cap"},
    {StopReason::TimeLimit, "time_limit"},
    {StopReason::Cancelled, "cancelled"},
    {StopReason::CancelledAtEnd, "cancelled_at_end"},
};
}  // namespace

const char* stop_code(StopReason reason) {
  for (const CodeName& c : kCodes)
    if (c.reason == reason) return c.code;
  return "none";
}

bool stop_from_code(const std::string& code, StopReason& out) {
  for (const CodeName& c : kCodes)
    if (code == c.code) {
      out = c.reason;
      return true;
    }
  return false;
}

}  // namespace hexplan
