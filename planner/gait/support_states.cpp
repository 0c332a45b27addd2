// Feasible support states and their step lengths (docs/model.md §6.1-§6.2, eq. 4), the
// broken-leg rule (§7.3), the MCTS step options (§8.4) and why none is feasible (§6.6).
#include "gait/transition.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace hexplan {

void TransitionModel::feasible_supports(const HexState& x, std::vector<SupportOption>& out,
                                        bool loop_rule) const {
  out.clear();
  const LegMask ground = x.contact();
  std::array<double, kLegs> km;
  kinematic_margins(x, km);
  const Vec2 md = motion_direction(x.body);
  // The lines through every ordered pair of ground feet, once per state: the COG's signed
  // distance to each (d), its rate of change along MD (rate), and the feet strictly to its
  // right. A pair is an edge of the support polygon of s exactly when both feet are in s
  // and no foot of s lies to its right; SM_s and AA_s follow without building hulls.
  constexpr double kOnLine = 1e-9;  // m
  std::array<std::array<double, kLegs>, kLegs> d, rate;
  std::array<std::array<Vec2, kLegs>, kLegs> eu;  // unit edge directions (for sway)
  std::array<std::array<LegMask, kLegs>, kLegs> right{};
  const bool sway = headings_.size() > 1;
  HeadingKm hk;
  if (sway) init_heading_km(x, md, km, hk);
  std::array<Vec2, kLegs> p;
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(ground, i)) p[i] = terrain_.foothold(x.foot[i]);
  for (int i = 0; i < kLegs; ++i) {
    if (!has_leg(ground, i)) continue;
    for (int j = i + 1; j < kLegs; ++j) {
      if (!has_leg(ground, j)) continue;
      const Vec2 e = p[j] - p[i];
      const double inv_len = 1.0 / e.norm();
      d[i][j] = cross(e, x.body - p[i]) * inv_len;
      d[j][i] = -d[i][j];
      rate[i][j] = cross(e, md) * inv_len;
      rate[j][i] = -rate[i][j];
      if (sway) {
        eu[i][j] = e * inv_len;
        eu[j][i] = -eu[i][j];
      }
      LegMask r = 0, l = 0;
      for (int k = 0; k < kLegs; ++k) {
        if (k == i || k == j || !has_leg(ground, k)) continue;
        const double side = cross(e, p[k] - p[i]) * inv_len;
        if (side < -kOnLine) r |= leg_bit(k);
        if (side > kOnLine) l |= leg_bit(k);
      }
      right[i][j] = r;
      right[j][i] = l;
    }
  }
  const double bm = params_.bm_min;
  for (LegMask s : support_state_table()) {
    if (s & ~ground) continue;  // every support leg must stand on the ground now
    double sm = std::numeric_limits<double>::infinity();
    double aa = std::numeric_limits<double>::infinity();
    double ms = std::numeric_limits<double>::infinity();
    std::array<int, kLegs> ring;  // the support legs in leg order
    std::array<double, 2 * kLegs * kLegs> ed;  // the polygon's edges, for the heading rule
    std::array<Vec2, 2 * kLegs * kLegs> ee;
    int ne = 0;
    int m = 0;
    for (int i = 0; i < kLegs; ++i)
      if (has_leg(s, i)) {
        ring[m++] = i;
        ms = std::min(ms, km[i]);
      }
    bool general = !feet_in_angular_order_;
    if (!general) {
      // Feet in leg order around the COG: it is strictly inside the polygon exactly when
      // every angular gap is below pi, i.e. every consecutive pair has d > 0.
      bool inside = true;
      for (int k = 0; k < m && inside; ++k) inside = d[ring[k]][ring[(k + 1) % m]] > 0;
      if (!inside) {
        if (bm > 0) continue;  // SM <= 0 < BM_min
        general = true;        // BM_min = 0: the boundary case needs the exact margin
      } else {
        for (bool removed = true; removed && m > 3;) {  // drop reflex vertices
          removed = false;
          for (int k = 0; k < m; ++k) {
            const int a = ring[(k + m - 1) % m], b = ring[k], c = ring[(k + 1) % m];
            if (!has_leg(right[a][c], b)) {
              for (int j = k; j + 1 < m; ++j) ring[j] = ring[j + 1];
              --m;
              removed = true;
              break;
            }
          }
        }
        for (int k = 0; k < m; ++k) {
          const int i = ring[k], j = ring[(k + 1) % m];
          sm = std::min(sm, d[i][j]);
          if (rate[i][j] < 0) aa = std::min(aa, (d[i][j] - bm) / -rate[i][j]);
          if (sway) {
            ed[ne] = d[i][j];
            ee[ne++] = eu[i][j];
          }
        }
      }
    }
    if (general) {
      // A pair is an edge exactly when no support foot lies strictly to its right.
      for (int i = 0; i < kLegs; ++i) {
        if (!has_leg(s, i)) continue;
        for (int j = 0; j < kLegs; ++j) {
          if (j == i || !has_leg(s, j) || (right[i][j] & s)) continue;
          sm = std::min(sm, d[i][j]);
          if (rate[i][j] < 0) aa = std::min(aa, (d[i][j] - bm) / -rate[i][j]);
          if (sway) {
            ed[ne] = d[i][j];
            ee[ne++] = eu[i][j];
          }
        }
      }
    }
    if (!(sm >= bm - kMarginTolerance)) continue;
    ms = std::max(0.0, std::min(ms, aa));
    SupportOption o{s, ms, sm, md, 0.0, -std::numeric_limits<double>::infinity()};
    if (sway) choose_heading(x, s, ed.data(), ee.data(), ne, hk, o);
    if (loop_rule && s == x.support && o.max_step < params_.progress_eps) continue;
    out.push_back(o);
  }
  apply_fault_rule(x, out);
}

void TransitionModel::apply_fault_rule(const HexState& x, std::vector<SupportOption>& out) const {
  const LegMask down = static_cast<LegMask>(x.broken & x.contact());
  if (!down) return;
  bool lift_all = false;
  for (const SupportOption& o : out) lift_all = lift_all || !(o.support & down);
  std::size_t n = 0;
  for (const SupportOption& o : out)
    if (lift_all ? !(o.support & down) : (o.support & down) == down) out[n++] = o;
  out.resize(n);
}

int TransitionModel::step_options(double max_step, std::array<double, 3>& steps) {
  if (max_step <= 0) {
    steps[0] = 0;
    return 1;
  }
  steps[0] = max_step / 3;
  steps[1] = 2 * max_step / 3;
  steps[2] = max_step;
  return 3;
}

bool TransitionModel::evaluate_support(const HexState& x, LegMask s, const std::array<double, kLegs>& km,
                                       const Vec2& md, bool loop_rule, SupportOption& out, HeadingKm* hk) const {
  if (s & ~x.contact()) return false;
  const double bm = params_.bm_min;
  std::array<Vec2, kLegs> p;
  int m = 0;
  double ms = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(s, i)) {
      p[m++] = terrain_.foothold(x.foot[i]);
      ms = std::min(ms, km[i]);
    }
  double sm = std::numeric_limits<double>::infinity();
  double aa = std::numeric_limits<double>::infinity();
  std::array<double, kLegs> ed;  // the polygon's edges, for the heading rule
  std::array<Vec2, kLegs> ee;
  int ne = 0;
  ConvexPolygon hull;
  bool general = !feet_in_angular_order_;
  if (!general) {
    bool inside = true;  // feet in leg order around the COG: every angular gap below pi
    for (int k = 0; k < m && inside; ++k) inside = cross(p[k] - x.body, p[(k + 1) % m] - x.body) > 0;
    if (!inside) {
      if (bm > 0) return false;
      general = true;
    } else {
      constexpr double kOnLine = 1e-9;  // m, as in feasible_supports
      for (bool removed = true; removed && m > 3;) {  // drop reflex vertices
        removed = false;
        for (int k = 0; k < m; ++k) {
          const Vec2 &a = p[(k + m - 1) % m], &b = p[k], &c = p[(k + 1) % m];
          const Vec2 e = c - a;
          if (cross(e, b - a) / e.norm() >= -kOnLine) {
            for (int j = k; j + 1 < m; ++j) p[j] = p[j + 1];
            --m;
            removed = true;
            break;
          }
        }
      }
      for (int k = 0; k < m; ++k) {
        const Vec2 e = p[(k + 1) % m] - p[k];
        const double inv_len = 1.0 / e.norm();
        const double d = cross(e, x.body - p[k]) * inv_len, rate = cross(e, md) * inv_len;
        sm = std::min(sm, d);
        if (rate < 0) aa = std::min(aa, (d - bm) / -rate);
        if (hk) {
          ed[ne] = d;
          ee[ne++] = e * inv_len;
        }
      }
    }
  }
  if (general) {
    hull = convex_hull(p.data(), m);
    sm = stability_margin(hull, x.body);
    aa = advance_amount(hull, x.body, md, bm);
  }
  if (!(sm >= bm - kMarginTolerance)) return false;
  ms = std::max(0.0, std::min(ms, aa));
  SupportOption o{s, ms, sm, md, 0.0, -std::numeric_limits<double>::infinity()};
  if (hk) {
    if (general) choose_heading_hull(x, s, hull, *hk, o);
    else choose_heading(x, s, ed.data(), ee.data(), ne, *hk, o);
  }
  if (loop_rule && s == x.support && o.max_step < params_.progress_eps) return false;
  out = o;
  return true;
}

std::string TransitionModel::infeasibility_reason(const HexState& x) const {
  const LegMask ground = x.contact();
  std::ostringstream msg;
  if (leg_count(ground) < 3) {
    msg << "only " << leg_count(ground) << " legs are on the ground (" << leg_list(ground)
        << "); at least three are needed to stand";
    return msg.str();
  }
  double best = -std::numeric_limits<double>::infinity();
  for (LegMask s : support_state_table())
    if (!(s & ~ground)) best = std::max(best, support_margin(x, s, x.body));
  msg.precision(3);
  msg << std::fixed << "no support state is feasible: the best leaves the COG a stability margin of "
      << best << " m < BM_min " << params_.bm_min << " m";
  if (broken_) msg << " (broken: " << leg_list(broken_) << ")";
  return msg.str();
}

}  // namespace hexplan
