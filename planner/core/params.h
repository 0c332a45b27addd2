#pragma once
// Every tunable of the planner in one flat value struct (defaults: the paper's Table III
// and docs/model.md §10), with a registry of names, ranges, units and help that the command
// line, the HTTP API and the browser all read.
//
// Two presets (docs/model.md §9): `paper`, the paper's model exactly (the struct's own
// defaults, so `Params{}` is the paper), and `extended`, which adds body sway, re-placement
// moves and faults that strike a standing robot. `hexplan plan`, the server and the UI start
// from `extended`; `hexplan bench` and the tests that pin the paper start from `paper`.
#include <string>
#include <string_view>
#include <vector>

namespace hexplan {

struct Params {
  // The preset these values started from ("paper" or "extended"); recorded in every plan
  // file as params.preset. The numeric fields below are what the run actually used.
  std::string preset = "paper";
  // Model (docs/model.md §5-§6)
  double bm_min = 0.05;        // m, reserved stability margin BM_min
  double progress_eps = 0.01;  // m, a transition advancing less than this makes no progress
  // Free fault-tolerant gait, support-state choice (paper eq. 5)
  double w_step = 0.7;    // ω1, weight of the maximum step length MS_s
  double w_margin = 0.3;  // ω2, weight of the stability margin SM_s
  // Foothold choice (paper eq. 6)
  double w_km = 0.7;              // ω_L, weight of the swing legs' mean kinematic margin
  double w_sm = 0.3;              // ω_M, weight of the stability margin after landing
  int foothold_top_k = 4;         // candidates kept per swing leg when the product exceeds 64
  double foothold_cell = 0;       // m, with the top k: at most one candidate per cell of this grid (0: off)
  int footholds_per_action = 1;   // distinct foothold combinations per (support state, step)
  // Shared stop rules
  int n_stop = 5;       // consecutive no-progress transitions that make a run stuck
  int step_cap = 500;   // committed transitions before a run stops with status budget
  int max_nodes = 1000000;   // search-tree node cap (status budget when reached)
  double time_limit_s = 0;   // s, planning time cap (0: none; makes a run time-dependent)
  // MCTS
  double c_ucb = 0.3;          // UCB exploration constant C
  double sh = 1.0;             // m, standard MCTS simulation horizon SH
  int n_iter = 2000;           // standard MCTS iterations per search
  int n_samp = 500;            // Sliding-MCTS samples per decision N_Samp
  int n_sim_steps = 20;        // Sliding-MCTS rollout length N_SimStepNum
  double w_sim_step = 3.0;     // ω_SimStepL
  double w_step_exp = 1.0;     // ω_StepExp
  double w_margin_exp = 0.5;   // ω_marginExp
  double w_dis_to_par = 0.2;   // ω_disToPar
  int threads = 1;             // Sliding-MCTS worker threads (1: byte-deterministic)
  // Extensions of the model (docs/model.md §7); all off in the paper preset.
  double sway_max_deg = 0;     // deg, largest heading of the body motion off the goal direction
  double sway_step_deg = 30;   // deg, spacing of the heading set {0, +-step, +-2 step, ...}
  int replacement = 0;         // 1: re-placement moves (body stays, swing legs land better)
  int fault_standing = 0;      // 1: a leg broken at step k stays down until it can be lifted
};

// The preset names, and the parameters of one ("paper" or "extended"). Throws
// std::invalid_argument naming the preset and the known ones for any other name.
const std::vector<std::string>& preset_names();
Params preset_params(std::string_view name);
// The preset the command line (plan, faults), the server and the UI start from.
constexpr const char* kDefaultPreset = "extended";

struct ParamInfo {
  const char* name;
  const char* unit;     // "m", "s", "" (dimensionless), "count"
  const char* methods;  // which methods read it: "all", "mcts", "sliding-mcts", ...
  const char* help;
  double default_value;  // in the default (extended) preset
  double paper_value;    // in the paper preset
  double min_value;
  double max_value;
  bool integer;
  double (*get)(const Params&);
  void (*set)(Params&, double);
};

const std::vector<ParamInfo>& param_registry();
const ParamInfo* find_param(std::string_view name);

// Sets name = value after checking that the name is known and the value finite, in range
// and (for counts) whole. Returns an empty string on success, else a message naming the
// parameter and what is wrong.
std::string set_param(Params& params, std::string_view name, double value);

}  // namespace hexplan
