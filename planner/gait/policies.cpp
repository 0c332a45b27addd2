// The one-step policies over the model: the MCTS action space with null actions removed
// and re-placement moves (docs/model.md §6.5, §7.2, §8.4), a uniform random draw from it
// (the rollout policy), the free fault-tolerant gait (the expert, §8.2) and the scheduled
// step of the periodic gaits (§8.3).
#include "gait/transition.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hexplan {

bool TransitionModel::is_null(const HexState& from, const HexState& to) const {
  const double eps = params_.progress_eps;
  if ((to.body - from.body).norm() >= eps) return false;
  for (int i = 0; i < kLegs; ++i) {
    if ((from.foot[i] == kNoFoothold) != (to.foot[i] == kNoFoothold)) return false;
    if ((foot_position(to, i) - foot_position(from, i)).norm() >= eps) return false;
  }
  return true;
}

void TransitionModel::successors(const HexState& x, std::vector<HexState>& out) const {
  out.clear();
  std::vector<SupportOption> options;
  feasible_supports(x, options);
  std::array<double, 3> steps;
  std::vector<HexState> landed;
  for (const SupportOption& opt : options) {
    const int n = step_options(opt.max_step, steps);
    for (int k = 0; k < n; ++k) {
      landed.clear();
      if (!land(x, opt, steps[k], params_.footholds_per_action, landed)) continue;
      for (const HexState& y : landed)
        if (!is_null(x, y)) out.push_back(y);
    }
    // A re-placement move (§7.2): the body stays, the swing legs land better. Not twice
    // in a row; with MS_s < progress_eps the steps above already keep the body in place.
    if (params_.replacement && !x.replaced && opt.max_step >= params_.progress_eps) {
      landed.clear();
      if (land(x, opt, 0.0, params_.footholds_per_action, landed))
        for (const HexState& y : landed)
          if (!is_null(x, y) && is_better_placement(x, y, opt.support)) out.push_back(y);
    }
  }
}

bool TransitionModel::is_better_placement(const HexState& x, const HexState& y, LegMask s) const {
  const LegMask swing = static_cast<LegMask>(kAllLegs & ~s & ~x.broken);
  if (!swing) return false;
  if (y.contact() & ~x.contact() & swing) return true;  // a held-up leg lands
  return foothold_score(y, swing) >= foothold_score(x, swing) + params_.progress_eps;
}

bool TransitionModel::expert_step(const HexState& x, HexState& next) const {
  auto& options = scratch_options_;
  feasible_supports(x, options);
  auto& landed = scratch_states_;
  auto try_option = [&](const SupportOption& opt) {
    landed.clear();
    if (!land(x, opt, opt.max_step, 1, landed) || is_null(x, landed[0])) return false;
    next = landed[0];
    return true;
  };
  // Rule 1: the best of the support states that move the body (0.7 MS + 0.3 SM).
  std::array<int, kSupportStateCount> order;
  int n = 0;
  // With sway the step counts by its advance toward the goal, MS_s cos(heading) (§7.1).
  auto advance = [&](int k) { return options[k].heading == 0 ? options[k].max_step : options[k].max_step * std::cos(options[k].heading); };
  for (int k = 0; k < static_cast<int>(options.size()); ++k)
    if (advance(k) >= params_.progress_eps) order[n++] = k;
  auto f = [&](int k) { return params_.w_step * advance(k) + params_.w_margin * options[k].cog_margin; };
  std::stable_sort(order.begin(), order.begin() + n, [&](int a, int b) { return f(a) > f(b); });
  for (int j = 0; j < n; ++j)
    if (try_option(options[order[j]])) return true;
  // Rule 2: every support state is blocked; lift the down leg of least KM (ties: lower
  // leg number), with the support state of largest SM among those that swing it.
  std::array<double, kLegs> km;
  kinematic_margins(x, km);
  std::array<int, kLegs> legs;
  int n_legs = 0;
  for (int i = 0; i < kLegs; ++i)
    if (x.foot[i] != kNoFoothold) legs[n_legs++] = i;
  std::stable_sort(legs.begin(), legs.begin() + n_legs, [&](int a, int b) { return km[a] < km[b]; });
  for (int j = 0; j < n_legs; ++j) {
    n = 0;
    for (int k = 0; k < static_cast<int>(options.size()); ++k)
      if (!has_leg(options[k].support, legs[j])) order[n++] = k;
    std::stable_sort(order.begin(), order.begin() + n,
                     [&](int a, int b) { return options[a].cog_margin > options[b].cog_margin; });
    for (int k = 0; k < n; ++k)
      if (try_option(options[order[k]])) return true;
    if (headings_.size() < 2) continue;
    // With sway (§7.1, rule 3): the leg cannot be lifted; shift the COG into the polygon
    // of the other feet on the ground, by the support state whose heading gets it deepest
    // in (its most restricted leg is this one), when that improves on the margin now.
    const double now = support_margin(x, static_cast<LegMask>(x.contact() & ~leg_bit(legs[j])), x.body);
    n = 0;
    for (int k = 0; k < static_cast<int>(options.size()); ++k)
      if (has_leg(options[k].support, legs[j]) && options[k].max_step >= params_.progress_eps &&
          options[k].next_margin > now + params_.progress_eps)
        order[n++] = k;
    std::stable_sort(order.begin(), order.begin() + n,
                     [&](int a, int b) { return options[a].next_margin > options[b].next_margin; });
    for (int k = 0; k < n; ++k)
      if (try_option(options[order[k]])) return true;
  }
  return false;
}

bool TransitionModel::random_step(const HexState& x, Rng& rng, HexState& next) const {
  // Slots (support state, step, combination) over the whole table: rejection sampling
  // keeps the draw uniform over the valid actions while evaluating only the support
  // states it draws (each at most once).
  const int per = params_.footholds_per_action;
  const auto& table = support_state_table();
  std::vector<std::uint32_t>& slots = slot_buffer_;
  slots = slots_by_ground_[x.contact()];
  if (x.broken & x.contact()) {
    // Broken legs still down: the fault rule needs every support state, so draw from the
    // whole action space (rare: only until those legs are lifted).
    successors(x, scratch_states_);
    if (scratch_states_.empty()) return false;
    next = scratch_states_[rng.below(static_cast<std::uint32_t>(scratch_states_.size()))];
    return true;
  }
  StateLines lines;
  init_lines(x, lines);
  HeadingKm hk;
  HeadingKm* sway = nullptr;
  if (headings_.size() > 1) {
    init_heading_km(x, lines.md, lines.km, hk);
    sway = &hk;
  }
  std::array<std::int8_t, kSupportStateCount> known{};  // 0 unknown, 1 feasible, -1 not
  std::array<SupportOption, kSupportStateCount> option;
  std::array<double, 3> steps;
  auto& landed = scratch_states_;
  while (!slots.empty()) {
    const std::uint32_t pick = rng.below(static_cast<std::uint32_t>(slots.size()));
    const std::uint32_t slot = slots[pick];
    const std::uint32_t k = slot >> 8, j = (slot >> 4) & 0xF, combo = slot & 0xF;
    if (!known[k]) known[k] = evaluate_support(x, table[k], lines, ReverseEdge::FromTail, true, option[k], sway) ? 1 : -1;
    bool taken = false;
    if (known[k] > 0 && j < static_cast<std::uint32_t>(step_options(option[k].max_step, steps))) {
      landed.clear();
      taken = land(x, option[k], steps[j], per, landed) && combo < landed.size() && !is_null(x, landed[combo]);
    }
    if (taken) {
      next = landed[combo];
      return true;
    }
    slots[pick] = slots.back();
    slots.pop_back();
  }
  return false;
}

std::string TransitionModel::scheduled_step(const HexState& x, LegMask support, HexState& next) const {
  const LegMask ground = x.contact();
  if (support & ~ground)
    return "support leg " + leg_list(support & ~ground) + " is not on the ground";
  StateLines lines;
  init_lines(x, lines);
  SupportOption opt;
  if (!evaluate_support(x, support, lines, ReverseEdge::FromTail, /*loop_rule=*/false, opt, nullptr)) {
    std::ostringstream msg;
    msg << "support state " << support_state_string(support) << " leaves the COG a stability margin of "
        << support_margin(x, support, x.body) << " m < BM_min " << params_.bm_min << " m";
    return msg.str();
  }
  auto& landed = scratch_states_;
  landed.clear();
  if (!land(x, opt, opt.max_step, 1, landed, /*fault_tolerant=*/false)) {
    LegMask without = 0;  // name the legs that found no foothold
    const Vec2 body = x.body + opt.max_step * motion_direction(x.body);
    for (int i = 0; i < kLegs; ++i) {
      if (has_leg(support, i)) continue;
      scratch_ids_.clear();
      terrain_.query(workspace(i, body), scratch_ids_);
      bool free = false;
      for (FootholdId id : scratch_ids_) {
        bool occupied = false;
        for (int j = 0; j < kLegs; ++j) occupied = occupied || (has_leg(support, j) && x.foot[j] == id);
        free = free || !occupied;
      }
      if (!free) without |= leg_bit(i);
    }
    if (without) return "swing leg " + leg_list(without) + " has no foothold in its workspace";
    return "the swing legs compete for the same footholds";
  }
  next = landed[0];
  return {};
}

}  // namespace hexplan
