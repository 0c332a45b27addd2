// The transition model's frame: construction (heading set, workspaces, random-policy
// slots), the start state, MD, foot positions, kinematic margins (docs/model.md §5-§6.2)
// and the COG's stability margin over a set of feet.
#include "gait/transition.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hexplan {

TransitionModel::TransitionModel(const Robot& robot, const Terrain& terrain, const Params& params,
                                 const FaultSchedule& faults, int landing_memo_bits)
    : robot_(robot), terrain_(terrain), params_(params), broken_(faults.at(0)), faults_(faults),
      landing_memo_bits_(landing_memo_bits) {
  if (landing_memo_bits < 0 || landing_memo_bits > kMaxLandingMemoBits)
    throw std::invalid_argument("landing memo bits " + std::to_string(landing_memo_bits) + " outside [0, " +
                                std::to_string(kMaxLandingMemoBits) + "]");
  walkable_.fill(-1);
  // The heading set of body sway: 0 first, then +-k step up to sway_max_deg (ties in the
  // heading rule keep the earlier one, so straight to the goal wins a tie).
  headings_.push_back(0.0);
  for (int k = 1; k * params_.sway_step_deg <= params_.sway_max_deg + 1e-9 && headings_.size() + 2 <= 16; ++k) {
    const double a = k * params_.sway_step_deg * M_PI / 180.0;
    headings_.push_back(a);
    headings_.push_back(-a);
  }
  const MapSpec& map = terrain.spec();
  yaw_ = map.start_yaw;
  start_ = map.start;
  goal_ = map.goal;
  const Vec2 d = goal_ - start_;
  goal_distance_ = d.norm();
  start_dir_ = goal_distance_ > 0 ? Vec2(d / goal_distance_) : Vec2(std::cos(yaw_), std::sin(yaw_));
  for (int i = 0; i < kLegs; ++i) {
    sector_[i] = robot.workspace(i, Vec2::Zero(), yaw_);
    nominal_offset_[i] = robot.nominal_foothold(i, Vec2::Zero(), yaw_);
  }
  // Workspaces that may share a foothold (1 mm beyond contains()' tolerance counts as
  // shared): the sectors translate together with the body, so once for the run.
  for (int i = 0; i < kLegs; ++i)
    for (int j = 0; j < kLegs; ++j)
      if (i != j && !sectors_disjoint(sector_[i], sector_[j], 1e-3)) may_share_[i] |= leg_bit(j);
  // The random policy's slots (support state, step, combination) for every ground mask.
  for (unsigned ground = 0; ground < 64; ++ground) {
    const auto& table = support_state_table();
    for (std::uint32_t k = 0; k < table.size(); ++k) {
      if (table[k] & ~ground) continue;
      for (std::uint32_t j = 0; j < 3; ++j)
        for (std::uint32_t c = 0; c < static_cast<std::uint32_t>(params_.footholds_per_action); ++c)
          slots_by_ground_[ground].push_back(k << 8 | j << 4 | c);
    }
  }
  slot_moved_.assign(slots_by_ground_[kAllLegs].size(), 0);  // every ground mask's list is a part of this one
  slot_stamp_.assign(slot_moved_.size(), 0);
  // A foot in its sector is seen from the body centre within +-delta of its hip bearing
  // (largest at the outer radius and the sector's edge). When neighbouring bearings are
  // more than 2 delta apart, the feet on the ground are always in leg order around the COG.
  const RobotGeometry& g = robot.geometry();
  const double h = g.workspace_half_angle_deg * M_PI / 180.0, c = g.body_radius + g.coxa;
  const double delta = std::atan2(g.workspace_r_max * std::sin(h), c + g.workspace_r_max * std::cos(h));
  feet_in_angular_order_ = c + g.workspace_r_max * std::cos(h) > 0;
  for (int i = 0; i < kLegs; ++i) {
    const double gap = std::remainder(robot.hip_bearing((i + 1) % kLegs) - robot.hip_bearing(i), 2 * M_PI);
    feet_in_angular_order_ = feet_in_angular_order_ && gap > 2 * delta;
  }
}

HexState TransitionModel::start_state() const {
  HexState x;
  x.body = start_;
  x.broken = broken_;
  // A leg broken at the start is up from the start (the paper), or broken while the robot
  // stands on all six (fault_standing: it stays down until it can be lifted, §7.3).
  for (int i = 0; i < kLegs; ++i)
    x.foot[i] = has_leg(broken_, i) && !params_.fault_standing ? kNoFoothold : terrain_.start_pad()[i];
  x.margin = support_margin(x, x.contact(), x.body);
  return x;
}

Vec2 TransitionModel::motion_direction(const Vec2& body) const {
  const Vec2 d = goal_ - body;
  const double n = d.norm();
  return n > 1e-12 ? Vec2(d / n) : start_dir_;
}

Vec2 TransitionModel::foot_position(const HexState& x, int leg) const {
  return x.foot[leg] == kNoFoothold ? Vec2(x.body + nominal_offset_[leg]) : terrain_.foothold(x.foot[leg]);
}

double TransitionModel::kinematic_margin(const HexState& x, int leg) const {
  if (x.foot[leg] == kNoFoothold) return 0.0;
  return workspace(leg, x.body).exit_distance(terrain_.foothold(x.foot[leg]), -motion_direction(x.body));
}

void TransitionModel::kinematic_margins(const HexState& x, std::array<double, kLegs>& km) const {
  const Vec2 back = -motion_direction(x.body);
  for (int i = 0; i < kLegs; ++i)
    km[i] = x.foot[i] == kNoFoothold ? 0.0 : workspace(i, x.body).exit_distance(terrain_.foothold(x.foot[i]), back);
}

double TransitionModel::support_margin(const HexState& x, LegMask legs, const Vec2& at) const {
  std::array<Vec2, kLegs> pts;
  int n = 0;
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(legs, i) && x.foot[i] != kNoFoothold) pts[n++] = terrain_.foothold(x.foot[i]);
  return hull_margin(pts.data(), n, at);
}

}  // namespace hexplan
