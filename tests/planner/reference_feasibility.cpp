#include "reference_feasibility.h"

#include "geometry/polygon.h"

#include <limits>
#include <stdexcept>

namespace hexplan::testing {

void reference_feasible_supports(const TransitionModel& model, const HexState& x, std::vector<SupportOption>& out,
                                 bool loop_rule) {
  if (model.headings().size() != 1)
    throw std::logic_error("reference_feasible_supports: a model with body sway is not covered");
  const Params& params = model.params();
  out.clear();
  const LegMask ground = x.contact();
  const Vec2 md = model.motion_direction(x.body);
  for (LegMask s : support_state_table()) {
    if (s & ~ground) continue;  // every support leg stands on the ground now
    std::array<Vec2, kLegs> pts;
    int n = 0;
    double ms = std::numeric_limits<double>::infinity();  // min KM of the support legs
    for (int i = 0; i < kLegs; ++i)
      if (has_leg(s, i)) {
        pts[n++] = model.terrain().foothold(x.foot[i]);
        ms = std::min(ms, model.kinematic_margin(x, i));
      }
    const ConvexPolygon hull = convex_hull(pts.data(), n);
    const double sm = stability_margin(hull, x.body);
    if (!(sm >= params.bm_min - TransitionModel::kMarginTolerance)) continue;
    ms = std::max(0.0, std::min(ms, advance_amount(hull, x.body, md, params.bm_min)));
    SupportOption o{s, ms, sm, md, 0.0, -std::numeric_limits<double>::infinity()};
    if (loop_rule && s == x.support && o.max_step < params.progress_eps) continue;
    out.push_back(o);
  }
  // §7.3: broken legs still on the ground are lifted together by the first transition that
  // can lift them all; until one can, they stay support legs.
  const LegMask down = static_cast<LegMask>(x.broken & ground);
  if (!down) return;
  bool lift_all = false;
  for (const SupportOption& o : out) lift_all = lift_all || !(o.support & down);
  std::vector<SupportOption> kept;
  for (const SupportOption& o : out)
    if (lift_all ? !(o.support & down) : (o.support & down) == down) kept.push_back(o);
  out = kept;
}

}  // namespace hexplan::testing
