#include "gait/periodic_gait.h"

#include <numeric>

namespace hexplan {

PeriodicSchedule PeriodicSchedule::tripod(const TransitionModel& model, const HexState& start) {
  std::vector<SupportOption> options;
  model.feasible_supports(start, options, false);
  double ms_a = -1, ms_b = -1;  // MS with tripod A / B as the support legs
  for (const SupportOption& o : options) {
    if (o.support == kTripodA) ms_a = o.max_step;
    if (o.support == kTripodB) ms_b = o.max_step;
  }
  return ms_a > ms_b ? PeriodicSchedule({kTripodA, kTripodB}) : PeriodicSchedule({kTripodB, kTripodA});
}

PeriodicSchedule PeriodicSchedule::wave() {
  std::vector<LegMask> supports;
  for (int leg : kWaveOrder) supports.push_back(static_cast<LegMask>(kAllLegs & ~leg_bit(leg)));
  return PeriodicSchedule(std::move(supports));
}

LegMask PeriodicSchedule::next() {
  const LegMask s = supports_[index_];
  index_ = (index_ + 1) % supports_.size();
  return s;
}

const char* GaitRun::name(GaitKind kind) {
  switch (kind) {
    case GaitKind::Tripod: return "tripod";
    case GaitKind::Wave: return "wave";
    case GaitKind::Free: return "free-gait";
  }
  return "";
}

GaitRun::GaitRun(const HexDomain& domain, const TransitionModel& model, GaitKind kind, const Params& params,
                 const HexState& start, EventSink* sink, std::optional<Stop> ended)
    : SearchRun<HexDomain>(domain, params, 0, start, sink), model_(model), kind_(kind) {
  no_progress_wording_ = "the progress threshold";
  if (ended) {
    finish(std::move(*ended));
    return;
  }
  if (kind == GaitKind::Tripod) schedule_ = PeriodicSchedule::tripod(model, start);
  if (kind == GaitKind::Wave) schedule_ = PeriodicSchedule::wave();
  check_start();
}

void GaitRun::iterate() {
  if (finished()) return;
  const HexState cur = committed_.back();
  HexState next;
  ++iterations_;
  if (!schedule_) {
    if (!model_.free_gait_step(cur, next)) return finish(StopReason::NoFeasibleAction);
  } else {
    const std::string why = model_.scheduled_step(cur, schedule_->next(), next);
    if (!why.empty()) return finish(StopReason::ScheduledStepFailed, {0, 0, std::string(name(kind_)) + ": " + why});
  }
  commit_state(next, stall_after(cur, committed_stall_.back(), next), kNoNode);
}

Stop GaitRun::progress_stop(const HexState& state, std::uint8_t stall) {
  if (kind_ != GaitKind::Wave) return SearchRun<HexDomain>::progress_stop(state, stall);
  // The window of a whole cycle (the state's transition included).
  auto& window = window_;
  window.push_back(state.advance - committed_[committed_.size() - 2].advance);
  if (window.size() > static_cast<std::size_t>(schedule_->cycle())) window.pop_front();
  if (window.size() == static_cast<std::size_t>(schedule_->cycle()) &&
      std::accumulate(window.begin(), window.end(), 0.0) < params_.progress_eps)
    return Stop(StopReason::WaveCycleNoProgress);
  return {};
}

}  // namespace hexplan
