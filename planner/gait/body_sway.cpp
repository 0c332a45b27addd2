// Body sway (docs/model.md §7.1): the KM of each foot along every heading of the set, and
// the heading rule that picks one heading per support state.
#include "gait/transition.h"

#include <cmath>
#include <limits>

namespace hexplan {

void TransitionModel::init_heading_km(const HexState& x, const Vec2& md, const std::array<double, kLegs>& km0,
                                      HeadingKm& hk) const {
  (void)x;
  for (std::size_t h = 0; h < headings_.size(); ++h) {
    const double c = std::cos(headings_[h]), sn = std::sin(headings_[h]);
    hk.dir[h] = h == 0 ? md : Vec2(c * md.x() - sn * md.y(), sn * md.x() + c * md.y());
    hk.known[h] = 0;
  }
  for (auto& e : hk.next) e.known = false;
  hk.km[0] = km0;
  hk.known[0] = kAllLegs;
}

double TransitionModel::heading_km(const HexState& x, HeadingKm& hk, int h, int leg) const {
  if (!has_leg(hk.known[h], leg)) {
    hk.km[h][leg] = x.foot[leg] == kNoFoothold
                        ? 0.0
                        : workspace(leg, x.body).exit_distance(terrain_.foothold(x.foot[leg]), -hk.dir[h]);
    hk.known[h] |= leg_bit(leg);
  }
  return hk.km[h][leg];
}

void TransitionModel::choose_heading(const HexState& x, LegMask s, const double* d, const Vec2* e, int n_edges,
                                     HeadingKm& hk, SupportOption& out) const {
  // Rule (§7.1): the heading of largest  w_step * (advance toward the goal) + w_margin *
  // (the COG's margin, at the end of the full step MS_s(h), in the polygon of s without its
  // most restricted leg: the leg of least KM, which the next transition will have to lift).
  const double bm = params_.bm_min;
  int restricted = -1;
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(s, i) && (restricted < 0 || hk.km[0][i] < hk.km[0][restricted])) restricted = i;
  auto& next = hk.next[restricted];  // the working feet on the ground without that leg
  if (!next.known) {
    next.known = true;
    std::array<Vec2, kLegs> pts;
    int n = 0;
    for (int i = 0; i < kLegs; ++i)
      if (x.foot[i] != kNoFoothold && !has_leg(x.broken, i) && i != restricted) pts[n++] = terrain_.foothold(x.foot[i]);
    const ConvexPolygon hull = convex_hull(pts.data(), n);
    for (int k = 0; k < hull.size() && hull.size() >= 3; ++k) {
      const Vec2 edge = hull[(k + 1) % hull.size()] - hull[k];
      next.e[next.n] = edge / edge.norm();
      next.d[next.n] = cross(next.e[next.n], x.body - hull[k]);
      ++next.n;
    }
  }
  const int n_next = next.n;
  const auto& nd = next.d;
  const auto& ne_dir = next.e;
  // The cheap pre-filter: besides straight to the goal, only the heading of the set nearest
  // to the inward normal of the binding edge (least COG distance) of that polygon, or of
  // the polygon of s when the other feet bound no region: the direction in which the
  // margin grows fastest.
  const double* bd = n_next >= 3 ? nd.data() : d;
  const Vec2* be = n_next >= 3 ? ne_dir.data() : e;
  const int bn = n_next >= 3 ? n_next : n_edges;
  int binding = -1;
  for (int k = 0; k < bn; ++k)
    if (binding < 0 || bd[k] < bd[binding]) binding = k;
  std::array<int, 2> cand{0, 0};
  int n_cand = 1;
  if (binding >= 0) {
    const Vec2 inward(-be[binding].y(), be[binding].x());
    const Vec2& md = hk.dir[0];
    const double phi = std::atan2(cross(md, inward), md.dot(inward));
    int nearest = 0;
    for (std::size_t h = 1; h < headings_.size(); ++h)
      if (std::abs(headings_[h] - phi) < std::abs(headings_[nearest] - phi) - 1e-12) nearest = static_cast<int>(h);
    if (nearest != 0) cand[n_cand++] = nearest;
  }
  // MS_s along heading h (KM of every support foot along it, AA in the polygon of s) and
  // the rule's score J(h) with the end margin it uses.
  struct Scored {
    double ms, end_sm, j;
  };
  const auto score = [&](std::size_t h) {
    const Vec2& u = hk.dir[h];
    double ms = std::numeric_limits<double>::infinity();
    for (int i = 0; i < kLegs; ++i)
      if (has_leg(s, i)) ms = std::min(ms, heading_km(x, hk, static_cast<int>(h), i));
    double aa = std::numeric_limits<double>::infinity();
    for (int k = 0; k < n_edges; ++k) {
      const double rate = cross(e[k], u);
      if (rate < 0) aa = std::min(aa, (d[k] - bm) / -rate);
    }
    ms = std::max(0.0, std::min(ms, aa));
    if (!std::isfinite(ms)) ms = 0;
    double end_sm = std::numeric_limits<double>::infinity();
    if (n_next >= 3) {
      for (int k = 0; k < n_next; ++k) end_sm = std::min(end_sm, nd[k] + ms * cross(ne_dir[k], u));
    } else {
      for (int k = 0; k < n_edges; ++k) end_sm = std::min(end_sm, d[k] + ms * cross(e[k], u));
    }
    return Scored{ms, end_sm, params_.w_step * ms * std::cos(headings_[h]) + params_.w_margin * end_sm};
  };
  const auto take = [&](std::size_t h, const Scored& sc) {
    out.dir = hk.dir[h];
    out.heading = headings_[h];
    out.max_step = sc.ms;
    out.next_margin = sc.end_sm;
  };
  double best = -std::numeric_limits<double>::infinity();
  for (int c = 0; c < n_cand; ++c) {
    const std::size_t h = static_cast<std::size_t>(cand[c]);
    const Scored sc = score(h);
    if (sc.j > best + 1e-12) {
      best = sc.j;
      take(h, sc);
    }
  }
  // While a leg is broken (§7.1, "a heading where the swing legs land"): when at the end of
  // the full step along the chosen heading some working swing leg of s would find no free
  // foothold (it would be held up, an environmental fault leg next to a broken one), take
  // instead the heading of the whole set with the largest J at whose full step every working
  // swing leg finds one; none: keep the choice.
  if (!x.broken || swing_legs_land(x, s, x.body + out.max_step * out.dir)) return;
  best = -std::numeric_limits<double>::infinity();
  for (std::size_t h = 0; h < headings_.size(); ++h) {
    const Scored sc = score(h);
    if (sc.j > best + 1e-12 && swing_legs_land(x, s, x.body + sc.ms * hk.dir[h])) {
      best = sc.j;
      take(h, sc);
    }
  }
}

bool TransitionModel::swing_legs_land(const HexState& x, LegMask s, const Vec2& body) const {
  for (int i = 0; i < kLegs; ++i) {
    if (has_leg(s, i) || has_leg(x.broken, i)) continue;  // a support leg, or one that never lands again
    const bool found = terrain_.any_in(workspace(i, body), [&](FootholdId id, const Vec2&) {
      return !x.foot_on(id, s);  // not where a support foot stands
    });
    if (!found) return false;
  }
  return true;
}

}  // namespace hexplan
