#pragma once
// The gait chart of a plan (paper Fig. 13) and the swing-foot time law (docs/model.md §11),
// computed here once, as pure functions of the Plan, and shipped with it (the plan file's
// `gait` and `swing_profile`, the server's gait_row events; docs/api.md), so the renderer
// and the browser draw them without deriving them again.
#include "plan/plan.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace hexplan {

// What one leg does in one transition k (states[k-1] -> states[k]).
enum class LegPhase {
  Support,        // in the transition's support state and not broken: carries the body
  BrokenSupport,  // broken (docs/model.md §7.3) but still standing in the support state: carries load until lifted
  Swing,          // not a support leg and on the ground at the end: lifted, moved, landed
  Held,           // not a support leg, up at the end and not broken: held up for want of a foothold it can reach (§6.3)
  Broken,         // not a support leg, up at the end and broken: lifted, never lands again
};
// "support", "broken_support", "swing", "held", "broken" (the names the plan file uses).
const char* leg_phase_name(LegPhase p);
std::optional<LegPhase> leg_phase_from_name(const std::string& name);

// One column of the chart: leg i's phase in transition k, L1..L6.
using GaitRow = std::array<LegPhase, kLegs>;

// Leg `leg` in the transition that ends in `after` (its support state is after.support), with
// `broken` the legs broken in that state. A state without a support state (states[0]) has
// no transition: every leg is then classified by its contact alone (up: held or broken).
LegPhase leg_phase(const StateRecord& after, int leg, LegMask broken);
GaitRow gait_row(const StateRecord& after, LegMask broken);
// The legs broken during transition k: those broken in state k-1, where it starts (a fault at
// step k strikes in state k, after transition k: docs/model.md §7.3).
inline LegMask broken_during(const FaultSchedule& faults, int transition) { return faults.at(transition - 1); }
// rows[k-1] is transition k, k = 1 .. states.size() - 1, with the legs broken_during it.
std::vector<GaitRow> gait_chart(const Plan& plan);

// The legs up in state s (at rest): not on the ground, or marked faulty (broken or held up).
inline LegMask legs_up(const StateRecord& s) { return static_cast<LegMask>(s.fault | (kAllLegs & ~s.contact)); }

// The swing foot's time law, sampled: at t[i] = i / samples of a transition a swing foot has
// travelled the fraction along[i] of the straight line from its old foothold to its new one
// (a quintic, zero velocity and acceleration at both ends, like the body) and is height[i]
// metres above the ground (clearance * sin(pi t): up to the robot's swing clearance and
// back down). The same for every swing of a plan; a swing leg's path is
// p0 + (p1 - p0) * along[i] at height height[i].
constexpr int kSwingSamples = 20;
struct SwingProfile {
  std::vector<double> t, along, height;
};
SwingProfile swing_profile(double swing_clearance, int samples = kSwingSamples);

}  // namespace hexplan
