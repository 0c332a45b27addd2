#include "core/params.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hexplan {

#define HEXPLAN_PARAM(field, unit, methods, help, lo, hi, integer)                                \
  ParamInfo {                                                                                     \
    #field, unit, methods, help, static_cast<double>(preset_params(kDefaultPreset).field),        \
        static_cast<double>(Params{}.field), lo, hi, integer,                                     \
        [](const Params& p) { return static_cast<double>(p.field); },                             \
        [](Params& p, double v) { p.field = static_cast<decltype(Params::field)>(v); }            \
  }

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names = {"paper", "extended"};
  return names;
}

Params preset_params(std::string_view name) {
  Params p;  // the paper
  if (name == "paper") return p;
  if (name == "extended") {
    p.preset = "extended";
    p.sway_max_deg = 90;
    p.sway_step_deg = 30;
    p.replacement = 1;
    p.fault_standing = 1;
    p.foothold_cell = 0.1;  // docs/model.md §6.3: the kept candidates spread over the workspace
    p.n_sim_steps = 6;  // docs/model.md §9: shorter random rollouts score the sway moves better
    return p;
  }
  throw std::invalid_argument("unknown preset \"" + std::string(name) + "\" (known: paper, extended)");
}

const std::vector<ParamInfo>& param_registry() {
  static const std::vector<ParamInfo> registry = {
      HEXPLAN_PARAM(bm_min, "m", "all", "Reserved stability margin BM_min: the COG stays at least this far inside the support polygon.", 0.0, 0.5, false),
      HEXPLAN_PARAM(progress_eps, "m", "all", "A transition that advances less than this makes no progress (stuck rule, loop rule, null actions).", 0.0001, 0.1, false),
      HEXPLAN_PARAM(w_step, "", "free-gait, rollouts", "Support-state choice weight of the maximum step length MS (ω1).", 0.0, 10.0, false),
      HEXPLAN_PARAM(w_margin, "", "free-gait, rollouts", "Support-state choice weight of the stability margin SM (ω2).", 0.0, 10.0, false),
      HEXPLAN_PARAM(w_km, "", "all", "Foothold choice weight of the swing legs' mean kinematic margin (ω_L).", 0.0, 10.0, false),
      HEXPLAN_PARAM(w_sm, "", "all", "Foothold choice weight of the stability margin after landing (ω_M).", 0.0, 10.0, false),
      HEXPLAN_PARAM(foothold_top_k, "count", "all", "Candidates kept per swing leg (best kinematic margin) when the combinations exceed 64.", 1, 16, true),
      HEXPLAN_PARAM(foothold_cell, "m", "all", "With the top k: at most one candidate per cell of a grid of this size, the cell's best, so that the kept candidates spread over the workspace whatever the map's density (0: off, the paper).", 0.0, 1.0, false),
      HEXPLAN_PARAM(footholds_per_action, "count", "mcts methods", "Distinct foothold combinations per (support state, step) in the MCTS action space (the paper keeps 1).", 1, 8, true),
      HEXPLAN_PARAM(n_stop, "count", "all", "Consecutive transitions without progress that make a run stuck (N_stop).", 1, 100, true),
      HEXPLAN_PARAM(step_cap, "count", "all", "Committed transitions before a run stops with status budget.", 1, 10000, true),
      HEXPLAN_PARAM(max_nodes, "count", "mcts methods", "Search-tree node cap; reaching it stops the run with status budget.", 100, 20000000, true),
      HEXPLAN_PARAM(time_limit_s, "s", "all", "Planning time cap, 0 for none (a capped run depends on the machine's speed).", 0.0, 86400.0, false),
      HEXPLAN_PARAM(c_ucb, "", "mcts, sliding-mcts", "UCB exploration constant C.", 0.0, 100.0, false),
      HEXPLAN_PARAM(sh, "m", "mcts", "Standard MCTS simulation horizon SH: a rollout passes when it gets this far ahead of the search root.", 0.05, 20.0, false),
      HEXPLAN_PARAM(n_iter, "count", "mcts", "Standard MCTS iterations per search before the most-visited child is committed.", 1, 1000000, true),
      HEXPLAN_PARAM(n_samp, "count", "sliding-mcts", "Sliding-MCTS samples per decision (N_Samp).", 1, 100000, true),
      HEXPLAN_PARAM(n_sim_steps, "count", "sliding-mcts", "Sliding-MCTS rollout length in transitions (N_SimStepNum).", 1, 1000, true),
      HEXPLAN_PARAM(w_sim_step, "", "sliding-mcts", "Score weight of the rollout's mean advance per step (ω_SimStepL).", 0.0, 100.0, false),
      HEXPLAN_PARAM(w_step_exp, "", "sliding-mcts", "Score weight of the mean step from the root to the node (ω_StepExp).", 0.0, 100.0, false),
      HEXPLAN_PARAM(w_margin_exp, "", "sliding-mcts", "Score weight of the mean stability margin from the root to the node (ω_marginExp).", 0.0, 100.0, false),
      HEXPLAN_PARAM(w_dis_to_par, "", "sliding-mcts", "Score weight of the node's own step (ω_disToPar).", 0.0, 100.0, false),
      HEXPLAN_PARAM(threads, "count", "sliding-mcts", "Worker threads of Sliding-MCTS (root parallel); 1 is byte-deterministic.", 1, 64, true),
      HEXPLAN_PARAM(sway_max_deg, "deg", "all", "Body sway: the largest heading of the body motion off the goal direction (0: straight to the goal, the paper).", 0.0, 90.0, false),
      HEXPLAN_PARAM(sway_step_deg, "deg", "all", "Body sway: spacing of the heading set {0, +-step, +-2 step, ... up to sway_max_deg} (at most 13 headings).", 15.0, 90.0, false),
      HEXPLAN_PARAM(replacement, "count", "mcts methods", "1: re-placement moves (the body stays, swing legs land at footholds that score better); 0: the paper.", 0, 1, true),
      HEXPLAN_PARAM(fault_standing, "count", "all", "1: a leg broken at step k stays down, carrying a body that stands still, until a transition lifts it; 0: up from the start (the paper).", 0, 1, true),
  };
  return registry;
}

#undef HEXPLAN_PARAM

const ParamInfo* find_param(std::string_view name) {
  for (const ParamInfo& p : param_registry())
    if (name == p.name) return &p;
  return nullptr;
}

std::string set_param(Params& params, std::string_view name, double value) {
  const ParamInfo* info = find_param(name);
  std::ostringstream msg;
  if (!info) {
    msg << "unknown parameter '" << name << "' (see `hexplan params`)";
    return msg.str();
  }
  if (!std::isfinite(value)) {
    msg << "parameter " << name << " must be a finite number";
    return msg.str();
  }
  if (info->integer && value != std::floor(value)) {
    msg << "parameter " << name << " must be a whole number, got " << value;
    return msg.str();
  }
  if (value < info->min_value || value > info->max_value) {
    msg << "parameter " << name << " = " << value << " is out of range [" << info->min_value << ", "
        << info->max_value << "]";
    return msg.str();
  }
  info->set(params, value);
  return {};
}

}  // namespace hexplan
