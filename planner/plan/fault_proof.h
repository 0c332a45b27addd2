#pragma once
// Proofs that a run with broken legs cannot reach its goal, whatever a planner does
// (docs/families.md, "Classification"): the robot cannot stand at the start (docs/model.md
// §6.6), or some working leg can never swing again once the broken legs are up (§7.4) and
// the goal lies farther than the body can walk from the fault on.
#include "gait/stance.h"
#include "plan/plan.h"

#include <string>

namespace hexplan {

// An upper bound (m) on the COG's stability margin over every stance of `legs`, each foot
// anywhere in its workspace sector (body at the origin): their support polygon lies inside
// the convex hull of the union of the sectors, so its margin is at most the body centre's
// signed distance to that hull (positive inside). That distance is the least, over unit
// directions u, of the hull's support function max over the sectors of max_{x in S} u.x
// (exact per sector: its four corners and the outer arc's point along u); the least over
// `directions` evenly spaced directions is at least the least over all, so it is still an
// upper bound. Fewer than three legs: -infinity (no support state, docs/model.md §6.1).
double stance_margin_bound(const Robot& robot, LegMask legs, int directions = 3600);

// The largest distance (m) between two points of one leg's workspace sector, the largest over
// the legs: while a foot stays on one foothold the body moves within a set of that diameter.
// Elspider: the chord between the outer corners, 2 * 0.86 sin 45 deg = 1.216 m.
double workspace_diameter(const Robot& robot);

struct FaultProof {
  bool proven = false;
  std::string kind;        // "cannot-stand" or "stance"
  int leg = -1;            // stance: the working leg that can never swing (-1: < 4 working legs)
  double best_margin = 0;  // m, stance: check_stance's best margin on its grid
  double bound = 0;        // m, stance: stance_margin_bound of the legs that must hold the COG
  std::string text;        // the proof, a sentence
};

// Whether `plan`, planned with the legs of `broken` breaking at step `fault_step`, provably
// cannot reach its goal. `stance` is check_stance(robot, working legs, bm_min). Proven when
//   - the run ended at step 0 because no support state was feasible (the start state is fixed
//     by the map, so no plan has a first transition), or
//   - the stance check finds a working leg j that no stance of the other working legs lets
//     swing, stance_margin_bound confirms it (< bm_min), and the goal lies more than
//     2 * workspace_diameter beyond the advance of state fault_step: from that state to the
//     transition that lifts the broken legs a broken foot still down stays on its foothold
//     (held as a support leg, never placed again, §7.3), and from that transition on j's foot
//     stays on its foothold (any transition without j in support has no stable support), so
//     the body moves at most one workspace diameter in each phase (§7.3 now even keeps it
//     still in the first; the bound does not rely on that).
FaultProof prove_goal_unreachable(const Robot& robot, const Plan& plan, LegMask broken, int fault_step,
                                  const StanceCheck& stance, double bm_min);

}  // namespace hexplan
