// Feasible support states and their step lengths (docs/model.md §6.1-§6.2, eq. 4), the
// broken-leg rule (§7.3), the MCTS step options (§8.4) and why none is feasible (§6.6).
#include "gait/transition.h"
#include "gait/stance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace hexplan {

void TransitionModel::feasible_supports(const HexState& x, std::vector<SupportOption>& out,
                                        bool loop_rule) const {
  out.clear();
  StateLines lines;
  HeadingKm hk;
  HeadingKm* const sway = init_state(x, lines, hk);
  SupportOption o;
  for (LegMask s : support_state_table())
    if (evaluate_support(x, s, lines, ReverseEdge::Negated, loop_rule, o, sway)) out.push_back(o);
  apply_fault_rule(x, out, loop_rule);
}

bool TransitionModel::apply_fault_rule(const HexState& x, SupportOption& o, bool loop_rule) const {
  const LegMask down = static_cast<LegMask>(x.broken & x.contact());
  if (!(o.support & down)) return true;                   // lifts every broken leg still down (or none is)
  if ((o.support & down) != down) return false;           // would lift only some of them
  if (loop_rule && o.support == x.support) return false;  // the same s again, with the body still
  // Every broken leg still down is a support leg: the body stays (a re-placement).
  o.max_step = 0;
  return true;
}

void TransitionModel::apply_fault_rule(const HexState& x, std::vector<SupportOption>& out, bool loop_rule) const {
  if (!(x.broken & x.contact())) return;
  std::size_t n = 0;
  for (SupportOption& o : out)
    if (apply_fault_rule(x, o, loop_rule)) out[n++] = o;
  out.resize(n);
}

bool TransitionModel::crippled(const HexState& x) const {
  if (!x.broken || headings_.size() < 2) return false;
  LegMask out = x.broken;
  for (int i = 0; i < kLegs; ++i)
    if (x.foot[i] == kNoFoothold) out |= leg_bit(i);
  std::int8_t& w = walkable_[out];
  if (w < 0) {
    const LegMask working = static_cast<LegMask>(kAllLegs & ~out);
    // Fewer than four working legs: any swing leaves fewer than three on the ground.
    w = leg_count(working) >= 4 && check_stance(robot_, working, params_.bm_min).possible ? 1 : 0;
  }
  return w == 0;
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

TransitionModel::HeadingKm* TransitionModel::init_state(const HexState& x, StateLines& lines, HeadingKm& hk) const {
  init_lines(x, lines);
  if (headings_.size() < 2) return nullptr;
  init_heading_km(x, lines.md, lines.km, hk);
  return &hk;
}

void TransitionModel::init_lines(const HexState& x, StateLines& lines) const {
  lines.ground = x.contact();
  lines.body = x.body;
  kinematic_margins(x, lines.km);
  lines.md = motion_direction(x.body);
  lines.known = 0;
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(lines.ground, i)) lines.p[i] = terrain_.foothold(x.foot[i]);
}

void TransitionModel::compute_line(StateLines& lines, int i, int j, std::uint64_t bit) const {
  lines.known |= bit;
  const auto& p = lines.p;
  const Vec2 e = p[j] - p[i];
  const double inv_len = 1.0 / e.norm();
  lines.inv_len[i][j] = inv_len;
  lines.d[i][j] = cross(e, lines.body - p[i]) * inv_len;
  lines.d[j][i] = -lines.d[i][j];
  lines.tail_d[i][j] = lines.d[i][j];
  lines.tail_d[j][i] = cross(Vec2(p[i] - p[j]), lines.body - p[j]) * inv_len;
  lines.rate[i][j] = cross(e, lines.md) * inv_len;
  lines.rate[j][i] = -lines.rate[i][j];
  lines.eu[i][j] = e * inv_len;
  lines.eu[j][i] = -lines.eu[i][j];
}

bool TransitionModel::strictly_right(const StateLines& lines, int a, int c, int b) {
  constexpr double kOnLine = 1e-9;  // m: a foot this close to a line counts as on it
  const int i = std::min(a, c), j = std::max(a, c);
  const auto& p = lines.p;
  const double side = cross(Vec2(p[j] - p[i]), p[b] - p[i]) * lines.inv_len[i][j];
  return a < c ? side < -kOnLine : side > kOnLine;
}

// The support polygon of s is found from the lines through pairs of its feet, without
// building a hull: a pair is an edge exactly when no foot of s lies strictly to its right.
// With the feet in leg order around the COG (feet_in_angular_order_) the COG is strictly
// inside exactly when every consecutive pair has d > 0, and the edges are the consecutive
// pairs once reflex feet are dropped; otherwise every ordered pair is tested.
//
// Bit identity (why ReverseEdge exists): before the two paths shared this function, the
// all-states path negated the distance of the line closing the ring (from the highest
// support leg back to the lowest) and the one-state path computed it from its own tail.
// The two differ in the last bit, MS_s = AA_s reaches the body position printed in every
// plan, and both paths reach plans (tree expansion and the free gait the first; rollouts
// and the periodic gaits the second), so each keeps its rounding. The one-state path also
// used to find SM_s and AA_s from a hull in the general case (no leg order, or BM_min = 0
// with the COG on the boundary); it now uses the pair rule too, which equals the hull's
// margin up to rounding; the corpus of plans (BM_min > 0, the ElSpider's legs in order)
// never reaches that case. The inside test is the sign of cross(p_a - COG, p_b - COG), as the
// one-state path had it (the all-states path took the sign of d): the two can disagree only
// for a COG within rounding of the line a-b, which is then a hull edge with SM_s ~ 0, so
// with BM_min > kMarginTolerance both reject s.
bool TransitionModel::evaluate_support(const HexState& x, LegMask s, StateLines& lines, ReverseEdge reverse,
                                       bool loop_rule, SupportOption& out, HeadingKm* hk) const {
  if (s & ~lines.ground) return false;  // every support leg must stand on the ground now
  const double bm = params_.bm_min;
  const auto& d = reverse == ReverseEdge::Negated ? lines.d : lines.tail_d;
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
      ms = std::min(ms, lines.km[i]);
    }
  auto edge = [&](int i, int j) {  // the line from foot i to foot j is an edge of the polygon
    sm = std::min(sm, d[i][j]);
    if (lines.rate[i][j] < 0) aa = std::min(aa, (d[i][j] - bm) / -lines.rate[i][j]);
    if (hk) {
      ed[ne] = d[i][j];
      ee[ne++] = lines.eu[i][j];
    }
  };
  bool general = !feet_in_angular_order_;
  if (!general) {
    bool inside = true;  // every angular gap below pi (the sign of d, without the line)
    for (int k = 0; k < m && inside; ++k) {
      const Vec2& a = lines.p[ring[k]];
      const Vec2& b = lines.p[ring[(k + 1) % m]];
      inside = cross(Vec2(a - lines.body), Vec2(b - lines.body)) > 0;
    }
    if (!inside) {
      if (bm > 0) return false;  // SM <= 0 < BM_min
      general = true;            // BM_min = 0: the boundary case needs the exact margin
    } else {
      for (bool removed = true; removed && m > 3;) {  // drop reflex vertices
        removed = false;
        for (int k = 0; k < m; ++k) {
          const int a = ring[(k + m - 1) % m], b = ring[k], c = ring[(k + 1) % m];
          ensure_line(lines, a, c);
          if (!strictly_right(lines, a, c, b)) {
            for (int j = k; j + 1 < m; ++j) ring[j] = ring[j + 1];
            --m;
            removed = true;
            break;
          }
        }
      }
      for (int k = 0; k < m; ++k) {
        ensure_line(lines, ring[k], ring[(k + 1) % m]);
        edge(ring[k], ring[(k + 1) % m]);
      }
    }
  }
  if (general) {
    for (int i = 0; i < kLegs; ++i) {
      if (!has_leg(s, i)) continue;
      for (int j = 0; j < kLegs; ++j) {
        if (j == i || !has_leg(s, j)) continue;
        ensure_line(lines, i, j);
        bool is_edge = true;  // no foot of s strictly to its right
        for (int k = 0; k < kLegs && is_edge; ++k)
          is_edge = k == i || k == j || !has_leg(s, k) || !strictly_right(lines, i, j, k);
        if (is_edge) edge(i, j);
      }
    }
  }
  if (!(sm >= bm - kMarginTolerance)) return false;
  ms = std::max(0.0, std::min(ms, aa));
  SupportOption o{s, ms, sm, lines.md, 0.0, -std::numeric_limits<double>::infinity()};
  if (hk) choose_heading(x, s, ed.data(), ee.data(), ne, *hk, o);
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
