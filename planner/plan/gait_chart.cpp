#include "plan/gait_chart.h"

#include <cmath>

namespace hexplan {

namespace {
constexpr LegPhase kPhases[] = {LegPhase::Support, LegPhase::BrokenSupport, LegPhase::Swing, LegPhase::Held,
                                LegPhase::Broken};
}  // namespace

const char* leg_phase_name(LegPhase p) {
  switch (p) {
    case LegPhase::Support: return "support";
    case LegPhase::BrokenSupport: return "broken_support";
    case LegPhase::Swing: return "swing";
    case LegPhase::Held: return "held";
    case LegPhase::Broken: return "broken";
  }
  return "?";
}

std::optional<LegPhase> leg_phase_from_name(const std::string& name) {
  for (LegPhase p : kPhases)
    if (name == leg_phase_name(p)) return p;
  return std::nullopt;
}

LegPhase leg_phase(const StateRecord& after, int leg, LegMask broken) {
  const bool is_broken = has_leg(broken, leg);
  if (after.support && has_leg(*after.support, leg)) return is_broken ? LegPhase::BrokenSupport : LegPhase::Support;
  if (!has_leg(after.contact, leg)) return is_broken ? LegPhase::Broken : LegPhase::Held;
  return LegPhase::Swing;
}

GaitRow gait_row(const StateRecord& after, LegMask broken) {
  GaitRow row{};
  for (int leg = 0; leg < kLegs; ++leg) row[static_cast<std::size_t>(leg)] = leg_phase(after, leg, broken);
  return row;
}

std::vector<GaitRow> gait_chart(const Plan& plan) {
  std::vector<GaitRow> rows;
  for (std::size_t k = 1; k < plan.states.size(); ++k)
    rows.push_back(gait_row(plan.states[k], broken_during(plan.faults, static_cast<int>(k))));
  return rows;
}

SwingProfile swing_profile(double swing_clearance, int samples) {
  SwingProfile p;
  for (int i = 0; i <= samples; ++i) {
    const double t = static_cast<double>(i) / samples;
    p.t.push_back(t);
    p.along.push_back(t * t * t * (10 - 15 * t + 6 * t * t));  // quintic
    p.height.push_back(swing_clearance * std::sin(M_PI * t));
  }
  return p;
}

}  // namespace hexplan
