// The one-step policies over the model: the MCTS action space with null actions removed
// and re-placement moves (docs/model.md §6.5, §7.2, §8.4), a uniform random draw from it
// (the rollout policy), the free fault-tolerant gait (the expert, §8.2) and the scheduled
// step of the periodic gaits (§8.3).
#include "gait/transition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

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

namespace {
// The expert's support-state score at y for its rule 1 (docs/model.md §8.2): the largest
// advance MS_s cos h among the feasible support states that advance >= progress_eps (0 when
// none does), and whether y is alive: each next leg to swing (a working ground leg within
// progress_eps of the least KM: the walk needs to swing it next) can be lifted by a feasible
// support state (with four working feet, also after one sway).
struct NextStep {
  double advance = 0;
  bool alive = false;
};

NextStep next_step_at(const TransitionModel& model, const HexState& y, std::vector<SupportOption>& options) {
  model.feasible_supports(y, options);
  const Params& p = model.params();
  NextStep r;
  double best = -std::numeric_limits<double>::infinity();
  for (const SupportOption& o : options) {
    const double adv = o.max_step * std::cos(o.heading);
    if (adv < p.progress_eps) continue;
    const double f = p.w_step * adv + p.w_margin * o.cog_margin;
    if (f > best) {
      best = f;
      r.advance = adv;
    }
  }
  std::array<double, kLegs> km;
  double least = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kLegs; ++i) {
    km[i] = std::numeric_limits<double>::infinity();
    if (y.foot[i] == kNoFoothold || has_leg(y.broken, i)) continue;
    km[i] = model.kinematic_margin(y, i);
    least = std::min(least, km[i]);
  }
  r.alive = true;
  // With four working feet on the ground (and no broken one) no stance lets each lift, and a
  // next leg is lifted after a sway with all four down: it is alive when it can be lifted
  // now or after one (§7.5, lift_reachable).
  const LegMask ground = y.contact();
  const bool four = model.swing_reach_applies(y) && !(ground & y.broken) && leg_count(ground) == 4;
  for (int i = 0; i < kLegs; ++i) {
    if (!(km[i] <= least + p.progress_eps)) continue;  // a next leg to swing
    bool liftable = false;
    for (const SupportOption& o : options) liftable = liftable || !has_leg(o.support, i);
    if (!liftable && four) liftable = model.lift_reachable(y, i);
    r.alive = r.alive && liftable;
  }
  return r;
}
// Re-placement towards the next lift (docs/model.md §7.2): for each feasible support state
// that swings exactly one working leg j on the ground, j is put down again with the body
// staying, at the foothold of its workspace with the largest  ω_L · KM_j + ω_M · SM',
// where SM' is the COG's margin in the polygon of the feet on the ground without R, the
// working ground leg other than j of least KM along MD (lower number on ties): the leg the
// walk must lift next. It is offered when that score beats j's current foothold by at
// least progress_eps. Ties keep the first foothold in the terrain's query order.
void next_lift_placements(const TransitionModel& model, const HexState& x, const std::vector<SupportOption>& options,
                          std::vector<HexState>& out, std::vector<FootholdId>& ids) {
  const Params& p = model.params();
  const Terrain& terrain = model.terrain();
  const LegMask ground = x.contact();
  const Vec2 back = -model.motion_direction(x.body);
  std::array<double, kLegs> km{};
  for (int i = 0; i < kLegs; ++i) km[i] = model.kinematic_margin(x, i);
  // §7.5 (five working feet on the ground): the foot is put down only where every working
  // leg can then be lifted; where some cannot be now, that move is offered whatever it
  // scores against j's foothold now.
  // With four working feet (and no broken leg down): the same for R alone, which must be
  // lift-reachable (now or after one sway, lift_reachable).
  const int working_ground = leg_count(static_cast<LegMask>(ground & ~x.broken));
  const bool applies = model.swing_reach_applies(x);
  const bool restore5 = applies && working_ground >= 5;
  const bool restore4 = applies && working_ground == 4 && !(ground & x.broken);
  const bool stuck5 = restore5 && !model.every_leg_liftable(x);
  for (const SupportOption& o : options) {
    const LegMask swing = static_cast<LegMask>(ground & ~o.support);
    if (leg_count(swing) != 1 || (swing & x.broken)) continue;
    int j = 0;
    while (!has_leg(swing, j)) ++j;
    int r = -1;
    for (int i = 0; i < kLegs; ++i)
      if (i != j && has_leg(ground, i) && !has_leg(x.broken, i) && (r < 0 || km[i] < km[r])) r = i;
    if (r < 0) continue;
    const bool restore = restore5 || restore4;
    const bool stuck_now = restore5 ? stuck5 : restore4 && !model.lift_reachable(x, r);
    auto restores = [&](FootholdId id) {
      return restore5 ? model.every_leg_liftable(x, j, id) : model.lift_reachable(x, r, j, id);
    };
    std::array<Vec2, kLegs> pts;
    int n = 0;
    for (int i = 0; i < kLegs; ++i)
      if (i != j && i != r && has_leg(ground, i)) pts[n++] = terrain.foothold(x.foot[i]);
    if (n + 1 < 3) continue;
    auto score = [&](const Vec2& q, double kmq) {
      pts[n] = q;
      return p.w_km * kmq + p.w_sm * hull_margin(pts.data(), n + 1, x.body);
    };
    const double now = score(terrain.foothold(x.foot[j]), km[j]);
    const AnnularSector ws = model.workspace(j, x.body);
    ids.clear();
    terrain.query(ws, ids);
    // The best foothold whose score beats j's foothold now by progress_eps; and with §7.5 the
    // best of those after which every working leg can be lifted, which is taken when it
    // exists and beats j's foothold now by progress_eps, or whatever it scores when some
    // working leg cannot be lifted now.
    FootholdId best_id = kNoFoothold, best_restoring = kNoFoothold;
    double best = now + p.progress_eps, best_restoring_score = -std::numeric_limits<double>::infinity();
    for (FootholdId id : ids) {
      if (x.foot_on(id, ground)) continue;
      const Vec2& q = terrain.foothold(id);
      const double sc = score(q, ws.exit_distance(q, back));
      if (sc >= best && (best_id == kNoFoothold || sc > best)) {
        best = sc;
        best_id = id;
      }
      if (restore && sc > best_restoring_score && restores(id)) {
        best_restoring_score = sc;
        best_restoring = id;
      }
    }
    if (best_restoring != kNoFoothold && (stuck_now || best_restoring_score >= now + p.progress_eps))
      best_id = best_restoring;
    else if (restore && !stuck_now)
      best_id = kNoFoothold;  // every working leg can be lifted now: keep it so
    if (best_id == kNoFoothold) continue;
    HexState y = x;
    y.foot[j] = best_id;
    y.support = o.support;
    y.step = 0;
    y.index = static_cast<std::uint16_t>(std::min<int>(x.index + 1, 65535));
    y.broken = model.faults().at(y.index);
    y.replaced = true;
    n = 0;
    for (int i = 0; i < kLegs; ++i)
      if (has_leg(ground, i)) pts[n++] = terrain.foothold(y.foot[i]);
    y.margin = hull_margin(pts.data(), n, y.body);
    if (!model.is_null(x, y)) out.push_back(y);
  }
}

// The extended expert's candidate actions at x: the MCTS action space plus the
// re-placements towards the next lift.
// (With re-placement moves on, the action space holds them already.)
void expert_candidates(const TransitionModel& model, const HexState& x, std::vector<HexState>& out,
                       std::vector<SupportOption>& options, std::vector<FootholdId>& ids) {
  model.successors(x, out);
  if (model.params().replacement) return;
  model.feasible_supports(x, options);
  next_lift_placements(model, x, options, out, ids);
}
}  // namespace

void TransitionModel::successors(const HexState& x, std::vector<HexState>& out) const {
  list_successors(x, out);
  std::size_t n = 0;
  for (HexState& y : out)
    if (admit_listed(x, y)) out[n++] = y;
  out.resize(n);
}

void TransitionModel::land_listed(const HexState& x, HexState& y) const {
  if (!y.unlanded) return;
  auto& landed = scratch_listed_;  // (not scratch_states_: successors may be filling that)
  landed.clear();
  // list_successors listed y only when this landing cannot fail (see there).
  if (!land_at(x, y.support, y.body, y.step, 1, landed) || landed.size() != 1 || is_null(x, landed[0]))
    throw std::logic_error("a listed successor did not land: the listing rule of list_successors is broken");
  y = landed[0];
}

void TransitionModel::list_successors(const HexState& x, std::vector<HexState>& out) const {
  out.clear();
  std::vector<SupportOption> options;
  feasible_supports(x, options);
  std::array<double, 3> steps;
  std::vector<HexState> landed;
  for (const SupportOption& opt : options) {
    const int n = step_options(opt.max_step, steps);
    // Whether a landing with this support state surely gives exactly one successor: one
    // combination asked for, and no two swing legs that may compete for a foothold, so the
    // first combination is distinct (a leg without a foothold is held up).
    bool sure = params_.footholds_per_action == 1;
    const LegMask swing = static_cast<LegMask>(kAllLegs & ~opt.support & ~x.broken);  // the legs land() places
    for (int i = 0; i < kLegs && sure; ++i)
      sure = !has_leg(swing, i) || !(may_share_[i] & swing);
    for (int k = 0; k < n; ++k) {
      const Vec2 body = x.body + steps[k] * opt.dir;  // as land() moves it
      if (sure && (body - x.body).norm() >= params_.progress_eps) {  // moved: not null (is_null)
        HexState y;
        y.body = body;
        y.step = steps[k];
        y.support = opt.support;
        y.unlanded = true;
        out.push_back(y);
        continue;
      }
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
  // The re-placements towards the next lift (§7.2), after every other action, when a leg
  // is up (with six feet down the polygon without any one of them keeps five).
  if (params_.replacement && !x.replaced && x.contact() != kAllLegs) {
    std::vector<FootholdId> ids;
    next_lift_placements(*this, x, options, out, ids);
  }
  // §7.5's constraint needs the feet: admit_listed applies it to each action it lands.
}

bool TransitionModel::admit_listed(const HexState& x, HexState& y) const {
  land_listed(x, y);
  // Every working leg can swing again (§7.5): from a state that can, no action enters one
  // that cannot (both answers are memoised, so asking again for x is cheap).
  return !swing_reach_applies(x) || !every_leg_can_swing(x) || every_leg_can_swing(y);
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
  const bool x_can = swing_reach_applies(x) && every_leg_can_swing(x);
  auto try_option = [&](const SupportOption& opt) {
    landed.clear();
    if (!land(x, opt, opt.max_step, 1, landed) || is_null(x, landed[0]) || !keeps_swing_reach(x, x_can, landed[0]))
      return false;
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

bool TransitionModel::free_gait_step(const HexState& x, HexState& next) const {
  if (headings_.size() < 2 || !x.broken) return expert_step(x, next);
  // The free gait of the extended model (docs/model.md §8.2, with sway): a beam look-ahead
  // of kDepth transitions over the expert's candidate actions (the MCTS action space plus
  // the re-placements towards the next lift). A state z reached from x is scored by
  //   J(z) = ω1 · (advance of z - advance of x + A(z)) + ω2 · SM(z),
  // A(z) the advance of the expert's rule-1 step at z; z is alive when the next legs to
  // swing (the working ground legs of least KM) can each be lifted by a feasible support
  // state. Each level keeps the kBeam best states (alive first, then J; ties keep the
  // earlier candidate). The action taken is the first of the path to the best alive state
  // of the deepest level that has one (else the best first action).
  constexpr int kDepth = 4, kBeam = 30;
  struct Node {
    HexState state;
    int root;  // index of the first action on its path
    bool alive;
    double score;
  };
  std::vector<HexState> cand;
  std::vector<SupportOption> options;
  std::vector<FootholdId> ids;
  std::vector<Node> beam{{x, -1, true, 0}}, level;
  std::vector<HexState> first;
  std::vector<Node> keep;  // the best alive node so far (of the deepest level that had one)
  auto better = [](const Node& a, const Node& b) {
    if (a.alive != b.alive) return a.alive;
    return a.score > b.score + 1e-12;
  };
  for (int depth = 0; depth < kDepth && !beam.empty(); ++depth) {
    level.clear();
    for (const Node& b : beam) {
      expert_candidates(*this, b.state, cand, options, ids);
      for (const HexState& z : cand) {
        const NextStep n = next_step_at(*this, z, options);
        const int root = depth == 0 ? static_cast<int>(first.size()) : b.root;
        if (depth == 0) first.push_back(z);
        level.push_back({z, root, n.alive,
                         params_.w_step * (z.advance - x.advance + n.advance) + params_.w_margin * z.margin});
      }
    }
    if (level.empty()) break;
    if (depth == 0) {
      // An action that reaches the goal ends the run (§8.1): take the best of them (by J),
      // whatever the look-ahead would say of the states beyond it.
      int goal = -1;
      for (int k = 0; k < static_cast<int>(level.size()); ++k)
        if (at_goal(level[k].state) && (goal < 0 || level[k].score > level[goal].score + 1e-12)) goal = k;
      if (goal >= 0) {
        next = first[level[goal].root];
        return true;
      }
    }
    std::stable_sort(level.begin(), level.end(), better);
    if (level.size() > static_cast<std::size_t>(kBeam)) level.resize(kBeam);
    if (level[0].alive || keep.empty()) keep.assign(1, level[0]);
    beam = level;
  }
  if (first.empty()) return false;
  next = first[keep.empty() ? 0 : keep[0].root];
  return true;
}

bool TransitionModel::random_step(const HexState& x, Rng& rng, HexState& next) const {
  // Slots (support state, step, combination) over the whole table: rejection sampling
  // keeps the draw uniform over the valid actions while evaluating only the support
  // states it draws (each at most once).
  const int per = params_.footholds_per_action;
  const auto& table = support_state_table();
  if (x.broken & x.contact()) {
    // Broken legs still down: the fault rule needs every support state, so draw from the
    // whole action space (rare: only until those legs are lifted).
    successors(x, scratch_states_);
    if (scratch_states_.empty()) return false;
    next = scratch_states_[rng.below(static_cast<std::uint32_t>(scratch_states_.size()))];
    return true;
  }
  // The slots left to draw are those of the ground mask, as if copied and each rejected one
  // replaced by the last (swap-remove). The copy is virtual: a position holds its overwrite
  // when stamped with this draw's generation, else the list's own slot.
  const std::vector<std::uint32_t>& listed = slots_by_ground_[x.contact()];
  if (++slot_generation_ == 0) {  // the stamps wrapped: none may look current
    std::fill(slot_stamp_.begin(), slot_stamp_.end(), 0u);
    slot_generation_ = 1;
  }
  const std::uint32_t generation = slot_generation_;
  const auto slot_at = [&](std::uint32_t pos) { return slot_stamp_[pos] == generation ? slot_moved_[pos] : listed[pos]; };
  std::uint32_t left = static_cast<std::uint32_t>(listed.size());
  StateLines lines;
  HeadingKm hk;
  HeadingKm* const sway = init_state(x, lines, hk);
  std::array<std::int8_t, kSupportStateCount> known{};  // 0 unknown, 1 feasible, -1 not
  std::array<SupportOption, kSupportStateCount> option;
  std::array<double, 3> steps;
  auto& landed = scratch_states_;
  int x_can = -1;  // every_leg_can_swing(x) when the §7.5 constraint applies, computed on first need
  const bool reach = swing_reach_applies(x);
  while (left > 0) {
    const std::uint32_t pick = rng.below(left);
    const std::uint32_t slot = slot_at(pick);
    const std::uint32_t k = slot >> 8, j = (slot >> 4) & 0xF, combo = slot & 0xF;
    if (!known[k]) known[k] = evaluate_support(x, table[k], lines, ReverseEdge::FromTail, true, option[k], sway) ? 1 : -1;
    bool taken = false;
    if (known[k] > 0 && j < static_cast<std::uint32_t>(step_options(option[k].max_step, steps))) {
      landed.clear();
      taken = land(x, option[k], steps[j], per, landed) && combo < landed.size() && !is_null(x, landed[combo]);
      if (taken && reach) {
        if (x_can < 0) x_can = every_leg_can_swing(x) ? 1 : 0;
        taken = keeps_swing_reach(x, x_can == 1, landed[combo]);
      }
    }
    if (taken) {
      next = landed[combo];
      return true;
    }
    slot_moved_[pick] = slot_at(left - 1);
    slot_stamp_[pick] = generation;
    --left;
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
  // The broken-leg rule (§7.3) holds for a schedule too: a scheduled support state that
  // would lift only some of the broken legs still down makes the gait fail, and one that
  // holds them all keeps the body still.
  if (!apply_fault_rule(x, opt, /*loop_rule=*/false))
    return "support state " + support_state_string(support) + " would lift only some of the broken legs still down (" +
           leg_list(static_cast<LegMask>(x.broken & ground)) + ", §7.3)";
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
      for (FootholdId id : scratch_ids_) free = free || !x.foot_on(id, support);
      if (!free) without |= leg_bit(i);
    }
    if (without) return "swing leg " + leg_list(without) + " has no foothold in its workspace";
    return "the swing legs compete for the same footholds";
  }
  next = landed[0];
  return {};
}

}  // namespace hexplan
