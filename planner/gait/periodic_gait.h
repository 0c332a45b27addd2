#pragma once
// The gaits that do not search: the periodic tripod and wave gaits (their schedule, beside
// their step TransitionModel::scheduled_step) and the free fault-tolerant gait (the expert,
// TransitionModel::expert_step), as runs with the same interface as the searches
// (search/search_run.h: iterate(), finished(), stop(), committed()). One iterate() is one
// transition; the goal, the progress rule and the step cap are the run interface's.
#include "gait/hex_domain.h"
#include "search/search_run.h"

#include <array>
#include <deque>
#include <optional>

namespace hexplan {

enum class GaitKind { Tripod, Wave, Free };

// A periodic gait's schedule: the support state of each transition, in turn.
class PeriodicSchedule {
public:
  // Tripod: the two tripods alternate, starting with the tripod whose support gives the
  // longer step MS at the start (a tie: L1 L3 L5 swing first, i.e. L2 L4 L6 support).
  static PeriodicSchedule tripod(const TransitionModel& model, const HexState& start);
  // Wave: one leg swings at a time, in the order L3 L2 L1 L4 L5 L6.
  static PeriodicSchedule wave();
  static constexpr std::array<int, kLegs> kWaveOrder = {2, 1, 0, 3, 4, 5};  // leg indices

  // The support state of the next transition; advances the schedule.
  LegMask next();
  // Transitions in one cycle of the schedule (tripod 2, wave 6).
  int cycle() const { return static_cast<int>(supports_.size()); }

private:
  explicit PeriodicSchedule(std::vector<LegMask> supports) : supports_(std::move(supports)) {}
  std::vector<LegMask> supports_;
  std::size_t index_ = 0;
};

class GaitRun : public SearchRun<HexDomain> {
public:
  // The run of one gait from `start`. A run given `ended` (the robot cannot stand, say)
  // ends with it before its first iteration.
  GaitRun(const HexDomain& domain, const TransitionModel& model, GaitKind kind, const Params& params,
          const HexState& start, EventSink* sink, std::optional<Stop> ended = std::nullopt);

  void iterate() override;
  std::uint32_t root() const override { return kNoNode; }  // no search tree

  static const char* name(GaitKind kind);  // "tripod", "wave", "free-gait"

protected:
  // The wave gait's progress rule: a whole cycle (6 transitions) that advanced less than ε
  // in total; the other gaits keep N_stop.
  Stop progress_stop(const HexState& state, std::uint8_t stall) override;

private:
  const TransitionModel& model_;
  GaitKind kind_;
  std::optional<PeriodicSchedule> schedule_;
  std::deque<double> window_;  // wave: m, the advance of the last transitions (a cycle)
};

}  // namespace hexplan
