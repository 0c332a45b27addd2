#include "gait/transition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace hexplan {

namespace {
// The exhaustive foothold search covers at most this many combinations (docs/model.md §6.3).
constexpr long kExhaustiveCombinations = 64;
// A COG this close to the reduced polygon's boundary counts as on it (m): a body that moved
// exactly AA ends there, and rounding must not decide whether it may stand.
constexpr double kMarginTolerance = 1e-9;
// Unit vectors every 22.5 degrees: the directions of the support-function bound in land().
constexpr double kBoundDirections[16][2] = {
    {1, 0}, {0.9238795325112867, 0.3826834323650898}, {0.7071067811865476, 0.7071067811865476},
    {0.3826834323650898, 0.9238795325112867}, {0, 1}, {-0.3826834323650898, 0.9238795325112867},
    {-0.7071067811865476, 0.7071067811865476}, {-0.9238795325112867, 0.3826834323650898}, {-1, 0},
    {-0.9238795325112867, -0.3826834323650898}, {-0.7071067811865476, -0.7071067811865476},
    {-0.3826834323650898, -0.9238795325112867}, {0, -1}, {0.3826834323650898, -0.9238795325112867},
    {0.7071067811865476, -0.7071067811865476}, {0.9238795325112867, -0.3826834323650898}};
}  // namespace

TransitionModel::TransitionModel(const Robot& robot, const Terrain& terrain, const Params& params,
                                 const FaultSchedule& faults)
    : robot_(robot), terrain_(terrain), params_(params), broken_(faults.at(0)), faults_(faults) {
  // The heading set of body sway: 0 first, then +-k step up to sway_max_deg (ties in the
  // heading rule keep the earlier one, so straight to the goal wins a tie).
  headings_.push_back(0.0);
  for (int k = 1; k * params_.sway_step_deg <= params_.sway_max_deg + 1e-9 && headings_.size() + 2 <= 16; ++k) {
    const double a = k * params_.sway_step_deg * M_PI / 180.0;
    headings_.push_back(a);
    headings_.push_back(-a);
  }
  const MapSpec& map = terrain.spec();
  yaw_ = map.start_yaw;
  start_ = map.start;
  goal_ = map.goal;
  const Vec2 d = goal_ - start_;
  goal_distance_ = d.norm();
  start_dir_ = goal_distance_ > 0 ? Vec2(d / goal_distance_) : Vec2(std::cos(yaw_), std::sin(yaw_));
  for (int i = 0; i < kLegs; ++i) {
    sector_[i] = robot.workspace(i, Vec2::Zero(), yaw_);
    nominal_offset_[i] = robot.nominal_foothold(i, Vec2::Zero(), yaw_);
  }
  // The random policy's slots (support state, step, combination) for every ground mask.
  for (unsigned ground = 0; ground < 64; ++ground) {
    const auto& table = support_state_table();
    for (std::uint32_t k = 0; k < table.size(); ++k) {
      if (table[k] & ~ground) continue;
      for (std::uint32_t j = 0; j < 3; ++j)
        for (std::uint32_t c = 0; c < static_cast<std::uint32_t>(params_.footholds_per_action); ++c)
          slots_by_ground_[ground].push_back(k << 8 | j << 4 | c);
    }
  }
  // A foot in its sector is seen from the body centre within +-delta of its hip bearing
  // (largest at the outer radius and the sector's edge). When neighbouring bearings are
  // more than 2 delta apart, the feet on the ground are always in leg order around the COG.
  const RobotGeometry& g = robot.geometry();
  const double h = g.workspace_half_angle_deg * M_PI / 180.0, c = g.body_radius + g.coxa;
  const double delta = std::atan2(g.workspace_r_max * std::sin(h), c + g.workspace_r_max * std::cos(h));
  feet_in_angular_order_ = c + g.workspace_r_max * std::cos(h) > 0;
  for (int i = 0; i < kLegs; ++i) {
    const double gap = std::remainder(robot.hip_bearing((i + 1) % kLegs) - robot.hip_bearing(i), 2 * M_PI);
    feet_in_angular_order_ = feet_in_angular_order_ && gap > 2 * delta;
  }
}

HexState TransitionModel::start_state() const {
  HexState x;
  x.body = start_;
  x.broken = broken_;
  // A leg broken at the start is up from the start (the paper), or broken while the robot
  // stands on all six (fault_standing: it stays down until it can be lifted, §7.3).
  for (int i = 0; i < kLegs; ++i)
    x.foot[i] = has_leg(broken_, i) && !params_.fault_standing ? kNoFoothold : terrain_.start_pad()[i];
  x.margin = support_margin(x, x.contact(), x.body);
  return x;
}

Vec2 TransitionModel::motion_direction(const Vec2& body) const {
  const Vec2 d = goal_ - body;
  const double n = d.norm();
  return n > 1e-12 ? Vec2(d / n) : start_dir_;
}

Vec2 TransitionModel::foot_position(const HexState& x, int leg) const {
  return x.foot[leg] == kNoFoothold ? Vec2(x.body + nominal_offset_[leg]) : terrain_.foothold(x.foot[leg]);
}

double TransitionModel::kinematic_margin(const HexState& x, int leg) const {
  if (x.foot[leg] == kNoFoothold) return 0.0;
  return workspace(leg, x.body).exit_distance(terrain_.foothold(x.foot[leg]), -motion_direction(x.body));
}

void TransitionModel::kinematic_margins(const HexState& x, std::array<double, kLegs>& km) const {
  const Vec2 back = -motion_direction(x.body);
  for (int i = 0; i < kLegs; ++i)
    km[i] = x.foot[i] == kNoFoothold ? 0.0 : workspace(i, x.body).exit_distance(terrain_.foothold(x.foot[i]), back);
}

double TransitionModel::support_margin(const HexState& x, LegMask legs, const Vec2& at) const {
  std::array<Vec2, kLegs> pts;
  int n = 0;
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(legs, i) && x.foot[i] != kNoFoothold) pts[n++] = terrain_.foothold(x.foot[i]);
  return hull_margin(pts.data(), n, at);
}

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
  double best = -std::numeric_limits<double>::infinity();
  for (int c = 0; c < n_cand; ++c) {
    const std::size_t h = static_cast<std::size_t>(cand[c]);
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
    const double j = params_.w_step * ms * std::cos(headings_[h]) + params_.w_margin * end_sm;
    if (j > best + 1e-12) {
      best = j;
      out.dir = u;
      out.heading = headings_[h];
      out.max_step = ms;
      out.next_margin = end_sm;
    }
  }
}

void TransitionModel::choose_heading_hull(const HexState& x, LegMask s, const ConvexPolygon& hull, HeadingKm& hk,
                                          SupportOption& out) const {
  std::array<double, ConvexPolygon::kCapacity> d;
  std::array<Vec2, ConvexPolygon::kCapacity> e;
  const int n = hull.size();
  for (int k = 0; k < n; ++k) {
    const Vec2 edge = hull[(k + 1) % n] - hull[k];
    e[k] = edge.normalized();
    d[k] = cross(e[k], x.body - hull[k]);
  }
  choose_heading(x, s, d.data(), e.data(), n, hk, out);
}

void TransitionModel::feasible_supports_reference(const HexState& x, std::vector<SupportOption>& out,
                                                  bool loop_rule) const {
  out.clear();
  const LegMask ground = x.contact();
  std::array<double, kLegs> km;
  kinematic_margins(x, km);
  const Vec2 md = motion_direction(x.body);
  for (LegMask s : support_state_table()) {
    if (s & ~ground) continue;
    std::array<Vec2, kLegs> pts;
    int n = 0;
    double ms = std::numeric_limits<double>::infinity();
    for (int i = 0; i < kLegs; ++i)
      if (has_leg(s, i)) {
        pts[n++] = terrain_.foothold(x.foot[i]);
        ms = std::min(ms, km[i]);
      }
    const ConvexPolygon hull = convex_hull(pts.data(), n);
    const double sm = stability_margin(hull, x.body);
    if (!(sm >= params_.bm_min - kMarginTolerance)) continue;
    ms = std::max(0.0, std::min(ms, advance_amount(hull, x.body, md, params_.bm_min)));
    SupportOption o{s, ms, sm, md, 0.0, -std::numeric_limits<double>::infinity()};
    if (headings_.size() > 1) {
      HeadingKm hk;
      init_heading_km(x, md, km, hk);
      choose_heading_hull(x, s, hull, hk, o);
    }
    if (loop_rule && s == x.support && o.max_step < params_.progress_eps) continue;
    out.push_back(o);
  }
  apply_fault_rule(x, out);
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

bool TransitionModel::land(const HexState& x, const SupportOption& opt, double step, int count,
                           std::vector<HexState>& out, bool fault_tolerant) const {
  const LegMask s = opt.support;
  HexState next;
  next.body = x.body + step * opt.dir;
  next.support = s;
  next.step = step;
  next.index = static_cast<std::uint16_t>(std::min<int>(x.index + 1, 65535));
  next.broken = faults_.at(next.index);
  next.replaced = step < params_.progress_eps;
  next.advance = (next.body - start_).dot(start_dir_);
  const Vec2 back = -motion_direction(next.body);

  // Candidate footholds of each swing leg, best kinematic margin first.
  std::array<FootholdId, kLegs> occupied_ids;
  int n_occupied = 0;
  for (int j = 0; j < kLegs; ++j)
    if (has_leg(s, j)) occupied_ids[n_occupied++] = x.foot[j];
  std::array<int, kLegs> swing{};
  int n_swing = 0;
  long product = 1;
  for (int i = 0; i < kLegs; ++i) {
    if (has_leg(s, i)) {
      next.foot[i] = x.foot[i];
      continue;
    }
    next.foot[i] = kNoFoothold;
    if (has_leg(x.broken, i)) continue;  // a broken leg is lifted for good, never lands again
    const AnnularSector ws = workspace(i, next.body);
    scratch_ids_.clear();
    terrain_.query(ws, scratch_ids_);
    auto& cand = scratch_candidates_[i];
    cand.clear();
    const Vec2 nominal = next.body + nominal_offset_[i];
    for (FootholdId id : scratch_ids_) {
      bool occupied = false;  // a support foot already stands there
      for (int j = 0; j < n_occupied; ++j) occupied = occupied || occupied_ids[j] == id;
      if (occupied) continue;
      const Vec2& p = terrain_.foothold(id);
      cand.push_back({id, ws.exit_distance(p, back), (p - nominal).norm()});
    }
    if (cand.empty()) {
      if (!fault_tolerant) return false;
      continue;  // environmental fault leg: held up, floats at its nominal position
    }
    std::sort(cand.begin(), cand.end(), [&](const Candidate& a, const Candidate& b) {
      if (a.km != b.km) return a.km > b.km;
      if (a.nominal != b.nominal) return a.nominal < b.nominal;
      const Vec2 &pa = terrain_.foothold(a.id), &pb = terrain_.foothold(b.id);
      return pa.x() != pb.x() ? pa.x() < pb.x() : pa.y() < pb.y();
    });
    swing[n_swing++] = i;
    product = std::min(product * static_cast<long>(cand.size()), kExhaustiveCombinations + 1);
  }
  std::array<int, kLegs> size{};
  for (int k = 0; k < n_swing; ++k) {
    const int n = static_cast<int>(scratch_candidates_[swing[k]].size());
    size[k] = product > kExhaustiveCombinations ? std::min(n, params_.foothold_top_k) : n;
  }

  // Exhaustive search over the (kept) combinations; the best `count` distinct ones win.
  // Ties keep the earlier combination in candidate order (higher KM for lower legs).
  struct Scored {
    double score, margin;
    std::array<int, kLegs> pick;
  };
  std::array<Scored, 8> best;
  int n_best = 0;
  count = std::clamp(count, 1, 8);
  std::array<int, kLegs> pick{};
  std::array<Vec2, kLegs> by_leg, pts;  // ground feet after landing, by leg and in leg order
  LegMask down = s;
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(s, i)) by_leg[i] = terrain_.foothold(x.foot[i]);
  for (int k = 0; k < n_swing; ++k) down |= leg_bit(swing[k]);

  // An upper bound on SM after landing, whatever the combination: the polygon lies in the
  // hull of the support feet and every kept candidate, and SM <= its support function
  // max_q u.(q - COG) in any direction u. A combination whose KM term plus this bound
  // cannot beat the kept scores is skipped without computing its polygon (exactly the same
  // result as scoring it: the bound is padded by more than rounding).
  double sm_bound = std::numeric_limits<double>::infinity();
  long combinations = 1;
  for (int k = 0; k < n_swing; ++k) combinations *= size[k];
  if (combinations > 1) {  // a single combination needs no bound
    auto& rel = scratch_points_;
    rel.clear();
    for (int i = 0; i < kLegs; ++i)
      if (has_leg(s, i)) rel.push_back(by_leg[i] - next.body);
    for (int k = 0; k < n_swing; ++k)
      for (int c = 0; c < size[k]; ++c) rel.push_back(terrain_.foothold(scratch_candidates_[swing[k]][c].id) - next.body);
    constexpr int kDirections = 16;
    for (int u = 0; u < kDirections; ++u) {
      const double ux = kBoundDirections[u][0], uy = kBoundDirections[u][1];
      double h = -std::numeric_limits<double>::infinity();
      for (const Vec2& q : rel) h = std::max(h, ux * q.x() + uy * q.y());
      sm_bound = std::min(sm_bound, h);
    }
    sm_bound += 1e-9;
  }
  while (true) {
    bool distinct = true;
    double km_sum = 0;
    for (int k = 0; k < n_swing && distinct; ++k) {
      const Candidate& c = scratch_candidates_[swing[k]][pick[k]];
      for (int j = 0; j < k; ++j) distinct = distinct && scratch_candidates_[swing[j]][pick[j]].id != c.id;
      km_sum += c.km;
    }
    const double mean_km = n_swing > 0 ? km_sum / n_swing : 0.0;
    const bool hopeless = n_best == count && params_.w_km * mean_km + params_.w_sm * sm_bound <= best[count - 1].score;
    if (distinct && !hopeless) {
      for (int k = 0; k < n_swing; ++k) by_leg[swing[k]] = terrain_.foothold(scratch_candidates_[swing[k]][pick[k]].id);
      int n = 0;
      for (int i = 0; i < kLegs; ++i)
        if (has_leg(down, i)) pts[n++] = by_leg[i];
      // The COG is inside the support polygon (SM_s >= BM_min at the new pose), so with the
      // feet in leg order around it the star-shaped pass applies.
      const double sm = feet_in_angular_order_ ? star_hull_margin(pts.data(), n, next.body)
                                               : hull_margin(pts.data(), n, next.body);
      const double score = params_.w_km * mean_km + params_.w_sm * sm;
      // Insert into the sorted top list (strictly better moves ahead).
      int pos = n_best;
      while (pos > 0 && score > best[pos - 1].score) --pos;
      if (pos < count) {
        for (int j = std::min(n_best, count - 1); j > pos; --j) best[j] = best[j - 1];
        best[pos] = {score, sm, pick};
        n_best = std::min(n_best + 1, count);
      }
    }
    int k = 0;  // next combination (mixed radix: the last swing leg changes fastest)
    for (k = n_swing - 1; k >= 0; --k) {
      if (++pick[k] < size[k]) break;
      pick[k] = 0;
    }
    if (k < 0) break;
  }
  if (n_best == 0) return false;  // swing legs compete for the same single footholds
  for (int j = 0; j < n_best; ++j) {
    HexState y = next;
    for (int k = 0; k < n_swing; ++k) y.foot[swing[k]] = scratch_candidates_[swing[k]][best[j].pick[k]].id;
    y.margin = best[j].margin;
    out.push_back(y);
  }
  return true;
}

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

double TransitionModel::foothold_score(const HexState& x, LegMask swing) const {
  double km = 0;
  int n = 0;
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(swing, i)) {
      km += kinematic_margin(x, i);
      ++n;
    }
  return params_.w_km * (n > 0 ? km / n : 0.0) + params_.w_sm * x.margin;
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

bool TransitionModel::random_step(const HexState& x, Rng& rng, HexState& next) const {
  // Slots (support state, step, combination) over the whole table: rejection sampling
  // keeps the draw uniform over the valid actions while evaluating only the support
  // states it draws (each at most once).
  const int per = params_.footholds_per_action;
  const auto& table = support_state_table();
  std::vector<std::uint32_t>& slots = slot_buffer_;
  slots = slots_by_ground_[x.contact()];
  std::array<double, kLegs> km;
  kinematic_margins(x, km);
  const Vec2 md = motion_direction(x.body);
  if (x.broken & x.contact()) {
    // Broken legs still down: the fault rule needs every support state, so draw from the
    // whole action space (rare: only until those legs are lifted).
    successors(x, scratch_states_);
    if (scratch_states_.empty()) return false;
    next = scratch_states_[rng.below(static_cast<std::uint32_t>(scratch_states_.size()))];
    return true;
  }
  HeadingKm hk;
  HeadingKm* sway = nullptr;
  if (headings_.size() > 1) {
    init_heading_km(x, md, km, hk);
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
    if (!known[k]) known[k] = evaluate_support(x, table[k], km, md, true, option[k], sway) ? 1 : -1;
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
  std::array<double, kLegs> km;
  kinematic_margins(x, km);
  SupportOption opt;
  if (!evaluate_support(x, support, km, motion_direction(x.body), /*loop_rule=*/false, opt, nullptr)) {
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
