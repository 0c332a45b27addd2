#pragma once
// The transition model Φ_k -> Φ_k+1 of docs/model.md §6-§7, shared by every planner: feasible
// support states with their maximum step length MS_s, foothold choice, environmental
// fault legs, null actions, and the three one-step policies built on them (the free
// fault-tolerant gait, uniform random over the action space, and a scheduled support state
// for the periodic gaits).
#include "core/params.h"
#include "core/random.h"
#include "gait/support_state.h"
#include "robot/robot.h"
#include "terrain/terrain.h"

#include <array>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace hexplan {

// When each leg breaks (docs/model.md §7.3): leg i is broken in state k and every later
// state when step[i] <= k (the state after k transitions); kNever: it never breaks.
struct FaultSchedule {
  static constexpr int kNever = -1;
  std::array<int, kLegs> step{kNever, kNever, kNever, kNever, kNever, kNever};

  // Every leg of `legs` breaks at step k.
  static FaultSchedule from_mask(LegMask legs, int k = 0) {
    FaultSchedule f;
    for (int i = 0; i < kLegs; ++i)
      if (has_leg(legs, i)) f.step[i] = k;
    return f;
  }
  // Legs broken in state k.
  LegMask at(int k) const {
    LegMask m = 0;
    for (int i = 0; i < kLegs; ++i)
      if (step[i] != kNever && step[i] <= k) m |= leg_bit(i);
    return m;
  }
  LegMask ever() const { return at(std::numeric_limits<int>::max()); }
  bool operator==(const FaultSchedule& o) const { return step == o.step; }
  // "L3, L4 from step 12": every faulted leg, with its step when it is not the start.
  std::string describe() const {
    std::string s;
    for (int i = 0; i < kLegs; ++i) {
      if (step[i] == kNever) continue;
      s += (s.empty() ? "L" : ", L") + std::to_string(i + 1);
      if (step[i] > 0) s += " from step " + std::to_string(step[i]);
    }
    return s;
  }
};

// A robot state Φ. Feet on the ground stand on terrain footholds (by id); a leg held up
// (broken, or an environmental fault leg) has kNoFoothold and a virtual foothold at its
// nominal position, moving with the body. Yaw is constant during a run (planar model).
struct HexState {
  Vec2 body = Vec2::Zero();              // body centre = COG, world frame, m
  double step = 0;                       // m, body displacement of the transition that reached it
  double advance = 0;                    // m, progress along the start-to-goal direction
  double margin = 0;                     // m, SM of the COG over the feet on the ground
  std::array<FootholdId, kLegs> foot{};  // foothold per leg, or kNoFoothold
  LegMask support = 0;  // support state of the transition that reached this state (0: start)
  LegMask broken = 0;   // legs broken in this state (FaultSchedule::at(index))
  bool replaced = false;      // reached by a transition whose body moved < progress_eps
  // A listed successor whose feet are not chosen yet (TransitionModel::list_successors):
  // only body, step and support are set until TransitionModel::land_listed completes it.
  bool unlanded = false;
  std::uint16_t index = 0;    // transitions from the start (saturates at 65535)

  // Whether a foot of one of `legs` stands on foothold `id` (the foothold is taken).
  bool foot_on(FootholdId id, LegMask legs) const {
    for (int i = 0; i < kLegs; ++i)
      if (has_leg(legs, i) && foot[i] == id) return true;
    return false;
  }
  LegMask contact() const {
    LegMask m = 0;
    for (int i = 0; i < kLegs; ++i)
      if (foot[i] != kNoFoothold) m |= leg_bit(i);
    return m;
  }
  bool operator==(const HexState& o) const {
    return body == o.body && foot == o.foot && support == o.support && step == o.step;
  }
};

// A feasible support state s at a state, with MS_s (eq. 4) and SM_s (the COG's margin in
// the support polygon of s before the move).
// With body sway (docs/model.md §7.1) the body moves along `dir`, the heading chosen for s;
// MS_s is the maximum step along it. Without sway dir = MD.
struct SupportOption {
  LegMask support = 0;
  double max_step = 0;    // MS_s, m, >= 0
  double cog_margin = 0;  // SM_s, m, >= BM_min
  Vec2 dir = Vec2::Zero();  // unit direction of the body motion, world frame
  double heading = 0;       // rad, dir's angle from MD (positive: to the left)
  // With sway: the COG's margin after the full step in the polygon of s without its most
  // restricted leg (§7.1); -infinity without sway.
  double next_margin = -std::numeric_limits<double>::infinity();
};

// The model's code, by concern: transition.cpp (frame, MD, KM, margins), support_states.cpp
// (feasibility, MS_s, the broken-leg rule), body_sway.cpp (headings), footholds.cpp (foothold
// choice and score), policies.cpp (action space, random, expert and scheduled steps).
class TransitionModel {
public:
  // A COG this close to the reduced polygon's boundary counts as on it (m): a body that moved
  // exactly AA ends there, and rounding must not decide whether it may stand.
  static constexpr double kMarginTolerance = 1e-9;

  // land_at's memo holds up to 2^landing_memo_bits landings (64 bytes each and a 2-byte
  // tag; 0 to kMaxLandingMemoBits, else std::invalid_argument): by default 2^15, 2 MiB and
  // 64 KiB of tags. It starts at 2^4 and grows with the landings it misses.
  static constexpr int kDefaultLandingMemoBits = 15, kMaxLandingMemoBits = 20;
  TransitionModel(const Robot& robot, const Terrain& terrain, const Params& params, const FaultSchedule& faults,
                  int landing_memo_bits = kDefaultLandingMemoBits);
  // Legs broken at the start.
  TransitionModel(const Robot& robot, const Terrain& terrain, const Params& params, LegMask broken)
      : TransitionModel(robot, terrain, params, FaultSchedule::from_mask(broken)) {}

  const Robot& robot() const { return robot_; }
  const Terrain& terrain() const { return terrain_; }
  const Params& params() const { return params_; }
  LegMask broken() const { return broken_; }  // legs broken at the start
  const FaultSchedule& faults() const { return faults_; }
  // The heading set of body sway, rad from MD: 0, +step, -step, +2 step, ... (docs/model.md §7.1).
  const std::vector<double>& headings() const { return headings_; }
  double yaw() const { return yaw_; }

  HexState start_state() const;
  // m, progress of a body position along the start-to-goal direction (HexState::advance).
  double advance_of(const Vec2& body) const { return (body - start_).dot(start_dir_); }
  double goal_distance() const { return goal_distance_; }
  bool at_goal(const HexState& x) const { return x.advance >= goal_distance_ - 1e-9; }
  // MD: unit vector from the body centre to the goal.
  Vec2 motion_direction(const Vec2& body) const;
  // World position of a foot: its foothold, or its virtual (nominal) foothold when up.
  Vec2 foot_position(const HexState& x, int leg) const;
  AnnularSector workspace(int leg, const Vec2& body) const { return sector_[leg].translated(body); }
  // KM of a foot on the ground: how far the body can move along MD before it leaves its
  // workspace (0 for a leg that is up).
  double kinematic_margin(const HexState& x, int leg) const;

  // Feasible support states (§6.1) in Table I order, each with its heading (§7.1), after
  // the broken-leg rule (§7.3). `loop_rule` drops the support state
  // that reached x unless it moves the body by >= progress_eps.
  void feasible_supports(const HexState& x, std::vector<SupportOption>& out, bool loop_rule = true) const;
  // The step lengths of the MCTS action space for MS: {MS/3, 2MS/3, MS}, or {0} when MS = 0.
  static int step_options(double max_step, std::array<double, 3>& steps);

  // Successor states for (s, l): the best `count` distinct foothold combinations, best
  // first, appended to `out`. With fault_tolerant, a swing leg whose sector holds no free
  // foothold is held up; without, such a leg makes the transition impossible. Returns
  // false (appending nothing) when the transition is impossible.
  bool land(const HexState& x, const SupportOption& s, double step, int count,
            std::vector<HexState>& out, bool fault_tolerant = true) const;
  // land() for support state s with the body moved to `body` (= x.body + step * dir).
  bool land_at(const HexState& x, LegMask s, const Vec2& body, double step, int count, std::vector<HexState>& out,
               bool fault_tolerant = true) const;
  // A null action moves the body < progress_eps, moves no foot by >= progress_eps and
  // changes no contact (§6.5).
  bool is_null(const HexState& from, const HexState& to) const;

  // The MCTS action space (docs/model.md §8.4; with re-placement moves, §7.2): every feasible s, l in step_options(MS_s), the chosen
  // foothold combinations, null actions removed; deterministic order.
  void successors(const HexState& x, std::vector<HexState>& out) const;
  // The same list, in the same order, with the landings known to succeed left to do and
  // §7.5's constraint not yet applied: an action whose body moves >= progress_eps (never
  // null), with one combination asked for and no two swing legs whose workspaces can share
  // a foothold (so some combination is distinct) is listed unlanded. admit_listed(x, y)
  // then completes y exactly as successors would have and says whether successors keeps
  // it (false: §7.5 refuses it): a search that tries few of a node's actions lands and
  // checks only those. successors(x) is list_successors(x) with admit_listed applied to
  // every entry, refused ones dropped.
  void list_successors(const HexState& x, std::vector<HexState>& out) const;
  bool admit_listed(const HexState& x, HexState& y) const;
  // Completes a listed y (its feet), with no constraint applied.
  void land_listed(const HexState& x, HexState& y) const;
  // land()'s window threshold for `leg` (m): its next landing (not answered by the memo)
  // reads first only the footholds whose KM can reach it (0: the whole workspace). Set
  // from the leg's earlier landings; it changes how much land() reads, never its result.
  double window_threshold(int leg) const { return window_km_[leg]; }
  // One step of the free fault-tolerant gait (the expert). False when no non-null
  // feasible action exists.
  bool expert_step(const HexState& x, HexState& next) const;
  // One step of the free gait method (docs/model.md §8.2): expert_step, except with sway
  // while a leg is broken, where it is the look-ahead over the expert's candidate actions
  // (re-placements towards the next lift included). Too costly for a rollout policy, which
  // keeps expert_step.
  bool free_gait_step(const HexState& x, HexState& next) const;
  // One step chosen uniformly at random from the action space, without building it. The
  // re-placement moves of §7.2 are tree actions only: a rollout draws among the body moves
  // (and the paper's MS_s = 0 steps), which keeps a rollout step as cheap as the paper's.
  bool random_step(const HexState& x, Rng& rng, HexState& next) const;

  // One step of a periodic gait with the given support state: l = MS_s, the expert's
  // foothold rule, no fault tolerance. Empty string on success, else why it is impossible.
  std::string scheduled_step(const HexState& x, LegMask support, HexState& next) const;

  // Why no support state is feasible at x (for the stuck reason at the start).
  std::string infeasibility_reason(const HexState& x) const;

  // Whether x is a crippled state (docs/model.md §8.7, extended model only): with body sway
  // and a leg broken, the legs out at x (the broken ones and the working legs held up for
  // want of a foothold) leave working legs among which some leg can never swing in a
  // statically stable stance (§7.4, check_stance): the walk cannot go on unless a held-up
  // leg lands again. Always false without sway (the paper preset) or with no leg broken.
  bool crippled(const HexState& x) const;

  // Every working leg can swing again (docs/model.md §7.5, the extended model while a leg is
  // broken): whether each working leg on the ground at z can be lifted now (the other
  // ground feet hold the COG at SM >= BM_min, every_leg_liftable), or, when z was not
  // reached by a re-placement, after one re-placement of one working leg with the body
  // still (some free foothold of its workspace makes every working leg liftable). True
  // with fewer than five working feet on the ground, where no stance lets each lift (§7.5).
  bool every_leg_can_swing(const HexState& z) const;
  // Whether every working leg on the ground at z can be lifted now: the other ground feet
  // hold the COG at SM >= BM_min. With j >= 0, as if leg j stood on foothold `at` instead.
  bool every_leg_liftable(const HexState& z, int j = -1, FootholdId at = kNoFoothold) const;
  // Whether ground leg r of z can be lifted now or after one body move with every ground foot
  // kept down (a sway along a heading of H, within every ground foot's workspace): somewhere
  // on it the other ground feet hold the COG at SM >= BM_min. With j >= 0, as if leg j stood
  // on foothold `at` instead. The four-foot walk's question (§7.5): with four working feet on
  // the ground no stance lets each lift, and the walk alternates a sway and a lift.
  bool lift_reachable(const HexState& z, int r, int j = -1, FootholdId at = kNoFoothold) const;
  // Whether the §7.5 constraint is on at x: body sway and re-placements on, and a leg broken.
  bool swing_reach_applies(const HexState& x) const;
  // Whether a transition x -> y keeps §7.5: y can swing every leg, or x could not (a fault
  // that just struck may leave a state that cannot; the walk then goes on unconstrained
  // until it reaches one that can). x_can is every_leg_can_swing(x).
  bool keeps_swing_reach(const HexState& x, bool x_can, const HexState& y) const {
    return !x_can || !swing_reach_applies(x) || every_leg_can_swing(y);
  }

  // The foothold score of docs/model.md §6.3 for the legs `swing` at state x: ω_L · their
  // mean KM along MD (0 for a leg that is up) + ω_M · SM(x).
  double foothold_score(const HexState& x, LegMask swing) const;
  // Whether y, reached from x by a transition with support state s whose body stays, is
  // a re-placement move (docs/model.md §7.2): a held-up leg lands, or the foothold score
  // of the swing legs improves by at least progress_eps.
  bool is_better_placement(const HexState& x, const HexState& y, LegMask s) const;

private:
  struct Candidate {
    // Left uninitialised by default: land() sizes its scratch lists ahead and writes each
    // element it keeps, and zeroing them first was a measurable part of a landing.
    Candidate() {}
    Candidate(FootholdId id_, double km_, double km_bound_) : id(id_), km(km_), km_bound(km_bound_) {}
    FootholdId id;
    double km;        // kinematic margin after landing, m (computed only when needed)
    double km_bound;  // m, an upper bound on km
  };
  void kinematic_margins(const HexState& x, std::array<double, kLegs>& km) const;
  // The fields of a landing's result y from x that do not depend on the footholds: the
  // body, support state, step, index (x's plus one), the legs broken at that index, the
  // re-placement flag and the advance. The one place both land_at paths set them.
  void set_landing(const HexState& x, LegMask s, const Vec2& body, double step, HexState& y) const;
  // land_at without the memo.
  bool land_uncached(const HexState& x, LegMask s, const Vec2& body, double step, int count, std::vector<HexState>& out,
                     bool fault_tolerant) const;
  // One landing of land_at with one combination asked for: all its result depends on, and
  // the result (one cache line).
  struct alignas(64) LandingMemo {
    // The feet after landing (the key's support feet included); only the support feet when
    // it did not land.
    std::array<FootholdId, kLegs> foot;
    std::uint64_t body_x, body_y, step;  // bit patterns of the body after the move and the step
    double margin;                       // HexState::margin of the result
    LegMask support, broken;             // s and x.broken
    std::uint8_t flags = 0;              // kMemoUsed | kMemoLanded | kMemoFaultTolerant
  };
  static constexpr std::uint8_t kMemoUsed = 1, kMemoLanded = 2, kMemoFaultTolerant = 4;
  // KM of the ground feet along every heading (row h: heading headings_[h]), lazily.
  struct HeadingKm {
    std::array<std::array<double, kLegs>, 16> km;
    std::array<Vec2, 16> dir;
    std::array<std::uint8_t, 16> known{};  // bit i: km[h][i] computed
    // Per leg L, lazily: the edges (COG distance, unit direction) of the polygon of the
    // working feet on the ground without L (§7.1).
    struct Edges {
      bool known = false;
      int n = 0;
      std::array<double, kLegs> d;
      std::array<Vec2, kLegs> e;
    };
    std::array<Edges, kLegs> next;
  };
  // What every support state evaluated at one state x shares (docs/model.md §6.1): the
  // feet on the ground, their KM along MD, MD itself, and the lines through pairs of
  // ground feet, each computed on first use and kept for the other support states.
  struct StateLines {
    LegMask ground = 0;
    Vec2 body = Vec2::Zero(), md = Vec2::Zero();
    std::array<double, kLegs> km;
    std::array<Vec2, kLegs> p;  // ground feet, by leg
    std::uint64_t known = 0;    // bit i * kLegs + j (i < j): the pair's line is computed
    // For the ordered pair (i, j): the COG's signed distance to the line from foot i to
    // foot j (positive: COG to its left), its rate of change along MD, and the unit
    // direction. d[j][i] = -d[i][j] (i < j); tail_d[j][i] is the same distance computed
    // from foot j (its own tail) rather than negated. inv_len[i][j] (i < j): 1 / |p_j - p_i|.
    std::array<std::array<double, kLegs>, kLegs> d, tail_d, rate, inv_len;
    std::array<std::array<Vec2, kLegs>, kLegs> eu;
  };
  // How the distance of a line from a higher-numbered foot to a lower one is rounded: as
  // the negation of the reverse line (the all-states path, feasible_supports) or from its
  // own tail foot (the one-state path of random_step and scheduled_step). Equal up to the
  // last bit; both are kept so that every plan stays byte-identical (see the comment at
  // evaluate_support).
  enum class ReverseEdge { Negated, FromTail };
  void init_lines(const HexState& x, StateLines& lines) const;
  // The per-state set-up of the feasibility rule for every support state at x: its lines
  // and, with body sway, the KM along every heading in hk. Returns &hk with sway, else
  // nullptr (what evaluate_support takes).
  HeadingKm* init_state(const HexState& x, StateLines& lines, HeadingKm& hk) const;
  // Computes the line through ground feet i and j into `lines`, once per state (the check
  // is inline: most calls find the line known).
  void ensure_line(StateLines& lines, int i, int j) const {
    if (i > j) std::swap(i, j);
    const std::uint64_t bit = std::uint64_t{1} << (i * kLegs + j);
    if (!(lines.known & bit)) compute_line(lines, i, j, bit);
  }
  void compute_line(StateLines& lines, int i, int j, std::uint64_t bit) const;
  // Whether ground foot b lies strictly to the right of the line from foot a to foot c
  // (farther than 1e-9 m; the side measured from the lower-numbered of a and c).
  static bool strictly_right(const StateLines& lines, int a, int c, int b);
  // Feasibility, SM_s, MS_s and (with hk) the heading of one support state s at x: the one
  // rule behind feasible_supports, random_step and scheduled_step. False when s is not
  // feasible (a support leg up, SM_s < BM_min, or the loop rule).
  bool evaluate_support(const HexState& x, LegMask s, StateLines& lines, ReverseEdge reverse, bool loop_rule,
                        SupportOption& out, HeadingKm* hk) const;
  void init_heading_km(const HexState& x, const Vec2& md, const std::array<double, kLegs>& km0, HeadingKm& hk) const;
  double heading_km(const HexState& x, HeadingKm& hk, int h, int leg) const;
  // Picks the heading of support state s (rule of §7.1) from its polygon's edges: the
  // COG's signed distance d and the unit edge direction e of each. Sets dir, heading and
  // max_step of `out` (its max_step holds MS_s along MD on entry).
  void choose_heading(const HexState& x, LegMask s, const double* d, const Vec2* e, int n_edges,
                      HeadingKm& hk, SupportOption& out) const;
  // Whether every working leg that swings with support state s (not in s, not broken at x)
  // has a free foothold in its workspace with the body at `body` (§7.1).
  bool swing_legs_land(const HexState& x, LegMask s, const Vec2& body) const;
  // The broken-leg rule (§7.3): while broken legs stand on the ground the body does not
  // move relative to them. A support state either holds none of them (it lifts them all
  // together; its body move is the other legs'), or holds them all and keeps the body still
  // (MS_s set to 0: only its swing legs move, a re-placement); one that would lift only
  // some of them is not allowed, and with `loop_rule` neither is the one that reached x
  // when it holds them (it would repeat x's re-placement). The one-option form returns
  // false when o is not allowed.
  bool apply_fault_rule(const HexState& x, SupportOption& o, bool loop_rule) const;
  void apply_fault_rule(const HexState& x, std::vector<SupportOption>& out, bool loop_rule) const;
  double support_margin(const HexState& x, LegMask legs, const Vec2& at) const;

  const Robot& robot_;
  const Terrain& terrain_;
  Params params_;
  LegMask broken_;
  FaultSchedule faults_;
  std::vector<double> headings_;
  double yaw_;
  Vec2 start_, goal_, start_dir_;
  double goal_distance_;
  std::array<AnnularSector, kLegs> sector_;  // workspaces at body = origin
  std::array<Vec2, kLegs> nominal_offset_;   // nominal footholds relative to the body
  bool feet_in_angular_order_ = false;       // see the constructor
  // Per leg, the legs whose workspaces may share a foothold at any one body pose (the
  // sectors move together, so this is fixed for the run; see sectors_disjoint).
  std::array<LegMask, kLegs> may_share_{};
  std::array<std::vector<std::uint32_t>, 64> slots_by_ground_;  // random_step's draws per ground mask
  // Scratch buffers for the hot path (the model is used by one thread at a time).
  mutable std::vector<SupportOption> scratch_options_;
  mutable std::vector<HexState> scratch_states_;
  mutable std::vector<HexState> scratch_listed_;
  mutable std::array<std::vector<Candidate>, kLegs> scratch_candidates_;
  mutable std::vector<Terrain::Hit> scratch_hits_;
  // Per leg, the KM threshold of land()'s window walk (m; 0: walk the whole sector next
  // time). A guess from the leg's last landings: it decides only how much of the terrain
  // land() reads, never what it returns (see footholds.cpp).
  mutable std::array<double, kLegs> window_km_{};
  mutable std::vector<FootholdId> scratch_ids_;
  mutable int last_unliftable_ = 0;  // every_leg_liftable's first leg to test (an order only)
  mutable int last_replaced_helper_ = 0;  // every_leg_can_swing's first leg to re-place (an order only)
  // every_leg_can_swing's memo, direct-mapped: a search meets the same stance again and
  // again (rollouts pass through the states of earlier ones). The key is all the answer
  // depends on: the feet, the body, the broken legs and whether a re-placement reached it.
  struct SwingReachMemo {
    std::array<FootholdId, kLegs> foot;
    std::uint64_t body_x = 0, body_y = 0;
    LegMask broken = 0;
    std::uint8_t flags = 0;  // 1: used, 2: replaced, 4: the answer
  };
  static constexpr int kSwingReachMemoBits = 12;
  mutable std::vector<SwingReachMemo> swing_reach_memo_;
  bool every_leg_can_swing_uncached(const HexState& z) const;
  // land_at's memo of landings, direct-mapped, up to 2^landing_memo_bits_ entries. A
  // search lands the same transition again and again: a rollout's first step becomes a
  // tree node, and rollouts pass through the states of earlier ones. A hit gives the same
  // result without the foothold search.
  static constexpr int kLandingMemoStartBits = 4;
  int landing_memo_bits_;              // the limit
  mutable int memo_bits_now_ = 0;      // the size now (landing_memo_ has 2^memo_bits_now_ entries)
  mutable std::size_t memo_misses_ = 0;  // landings missed since the last growth
  mutable std::vector<LandingMemo> landing_memo_;
  // Beside each entry, 16 bits of its key's hash (the bits just below those of its slot):
  // a look-up whose tag differs is a miss without reading the entry, whose cache line is
  // seldom in cache (2 MiB of entries against 64 KiB of tags). The key is still compared
  // in full when the tags agree.
  mutable std::vector<std::uint16_t> memo_tags_;
  // The hash of a landing's key: its top memo_bits_now_ bits are the slot, the next 16 the tag.
  static std::uint64_t memo_hash(LegMask s, LegMask broken, std::uint8_t fault_tolerant,
                                 const std::array<FootholdId, kLegs>& foot, std::uint64_t body_x, std::uint64_t body_y,
                                 std::uint64_t step);
  std::size_t memo_slot(std::uint64_t hash) const {
    return memo_bits_now_ == 0 ? 0 : static_cast<std::size_t>(hash >> (64 - memo_bits_now_));
  }
  std::uint16_t memo_tag(std::uint64_t hash) const { return static_cast<std::uint16_t>(hash >> (48 - memo_bits_now_)); }
  // random_step's virtual copy of the slots (see there): per position, the slot moved into
  // it and the generation of the draw that moved it; sized for the longest list.
  mutable std::vector<std::uint32_t> slot_moved_, slot_stamp_;
  mutable std::uint32_t slot_generation_ = 0;
  // crippled(): per mask of legs out, 1 when the working legs can walk, 0 when not, -1 not
  // yet known (check_stance runs once per mask, on first use).
  mutable std::array<std::int8_t, 64> walkable_{};
};

}  // namespace hexplan
