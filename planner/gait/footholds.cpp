// Foothold choice (docs/model.md §6.3-§6.4): the candidates of each swing leg, the
// exhaustive (or top-k) search over their combinations by the foothold score, with an
// exact upper bound that skips hopeless combinations; legs without a foothold held up.
#include "gait/transition.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace hexplan {

namespace {
// The exhaustive foothold search covers at most this many combinations (docs/model.md §6.3).
constexpr long kExhaustiveCombinations = 64;
// m, the score penalty of a landing after which the next leg cannot be lifted: larger than
// any difference of two foothold scores (KM < 2 m, |SM| < 20 m on any map).
constexpr double kNoNextLift = 100.0;
// The window walk of land(): the footholds it aims to read per leg (the least count whose
// square exceeds kExhaustiveCombinations; it reads up to twice that), the step (m) by which
// it moves a leg's KM threshold, and the first threshold's depth below the largest KM bound
// of a whole walk (m).
constexpr int kWindowTarget = 9;
constexpr double kWindowStep = 0.02, kWindowDepth = 0.3;
// Unit vectors every 22.5 degrees: the directions of the support-function bound in land().
constexpr int kBoundCount = 16;
constexpr double kBoundDirections[kBoundCount][2] = {
    {1, 0}, {0.9238795325112867, 0.3826834323650898}, {0.7071067811865476, 0.7071067811865476},
    {0.3826834323650898, 0.9238795325112867}, {0, 1}, {-0.3826834323650898, 0.9238795325112867},
    {-0.7071067811865476, 0.7071067811865476}, {-0.9238795325112867, 0.3826834323650898}, {-1, 0},
    {-0.9238795325112867, -0.3826834323650898}, {-0.7071067811865476, -0.7071067811865476},
    {-0.3826834323650898, -0.9238795325112867}, {0, -1}, {0.3826834323650898, -0.9238795325112867},
    {0.7071067811865476, -0.7071067811865476}, {0.9238795325112867, -0.3826834323650898}};
// The support function max_q u.q of a set of points q (relative to the COG) in the 16
// directions at once, one packed maximum per point: SM of any polygon on those points is
// at most its least value (least()).
class SupportBound {
  using Directions = Eigen::Array<double, kBoundCount, 1>;

public:
  void add(const Vec2& q) { h_ = h_.max(ux_ * q.x() + uy_ * q.y()); }
  // The corners of the box [lo, hi]: at least the support function of any point in it.
  void add_box(const Vec2& lo, const Vec2& hi) {
    add(lo);
    add(hi);
    add(Vec2(lo.x(), hi.y()));
    add(Vec2(hi.x(), lo.y()));
  }
  double least() const { return h_.minCoeff(); }

private:
  static inline const Directions ux_ = Directions::NullaryExpr([](Eigen::Index u) { return kBoundDirections[u][0]; });
  static inline const Directions uy_ = Directions::NullaryExpr([](Eigen::Index u) { return kBoundDirections[u][1]; });
  Directions h_ = Directions::Constant(-std::numeric_limits<double>::infinity());
};
// Sorts [first, last) by `less`, a strict total order (so the result is std::sort's),
// by insertion: for the short lists of land() (up to about 20 candidates), without the
// library's call to memmove per element moved.
template <class T, class Less>
void insertion_sort(T* first, T* last, Less&& less) {
  if (last - first < 2) return;
  for (T* i = first + 1; i < last; ++i) {
    const T v = *i;
    T* j = i;
    for (; j > first && less(v, *(j - 1)); --j) *j = *(j - 1);
    *j = v;
  }
}
}  // namespace

bool TransitionModel::land(const HexState& x, const SupportOption& opt, double step, int count,
                           std::vector<HexState>& out, bool fault_tolerant) const {
  return land_at(x, opt.support, x.body + step * opt.dir, step, count, out, fault_tolerant);
}

std::uint64_t TransitionModel::memo_hash(LegMask s, LegMask broken, std::uint8_t fault_tolerant,
                                        const std::array<FootholdId, kLegs>& foot, std::uint64_t body_x,
                                        std::uint64_t body_y, std::uint64_t step) {
  constexpr std::uint64_t kMix = 0x9E3779B97F4A7C15ull;
  std::uint64_t h = s | std::uint64_t{broken} << 6 | std::uint64_t{fault_tolerant} << 12;
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(s, i)) h = (h ^ static_cast<std::uint32_t>(foot[i])) * kMix;
  h = (h ^ body_x) * kMix;
  h = (h ^ body_y) * kMix;
  return (h ^ step) * kMix;
}

void TransitionModel::set_landing(const HexState& x, LegMask s, const Vec2& body, double step, HexState& y) const {
  y.body = body;
  y.support = s;
  y.step = step;
  y.index = static_cast<std::uint16_t>(std::min<int>(x.index + 1, 65535));
  y.broken = faults_.at(y.index);
  y.replaced = step < params_.progress_eps;
  y.advance = advance_of(body);
}

bool TransitionModel::land_at(const HexState& x, LegMask s, const Vec2& body, double step, int count,
                              std::vector<HexState>& out, bool fault_tolerant) const {
  if (count != 1) return land_uncached(x, s, body, step, count, out, fault_tolerant);
  // The result depends on the support state, the broken legs, the feet of the support
  // legs, the body after the move, the step and fault tolerance; of x's index only
  // through the result's index and broken legs (set below).
  std::uint64_t body_x, body_y, step_bits;
  std::memcpy(&body_x, &body.x(), 8);
  std::memcpy(&body_y, &body.y(), 8);
  std::memcpy(&step_bits, &step, 8);
  const std::uint8_t ft = fault_tolerant ? kMemoFaultTolerant : 0;
  // The memo starts small (a run of a few steps pays nothing for it) and doubles, keeping
  // its entries, each time it has missed as many landings as it holds, up to its limit.
  if (landing_memo_.empty()) {
    memo_bits_now_ = std::min(landing_memo_bits_, kLandingMemoStartBits);
    landing_memo_.resize(std::size_t{1} << memo_bits_now_);
    memo_tags_.resize(landing_memo_.size());
  } else if (memo_misses_ >= landing_memo_.size() && memo_bits_now_ < landing_memo_bits_) {
    std::vector<LandingMemo> old(std::size_t{1} << ++memo_bits_now_);
    old.swap(landing_memo_);
    memo_tags_.assign(landing_memo_.size(), 0);
    for (const LandingMemo& e : old)
      if (e.flags & kMemoUsed) {
        const std::uint64_t h = memo_hash(e.support, e.broken, e.flags & kMemoFaultTolerant, e.foot, e.body_x, e.body_y, e.step);
        landing_memo_[memo_slot(h)] = e;
        memo_tags_[memo_slot(h)] = memo_tag(h);
      }
    memo_misses_ = 0;
  }
  const std::uint64_t hash = memo_hash(s, x.broken, ft, x.foot, body_x, body_y, step_bits);
  const std::size_t slot = memo_slot(hash);
  const std::uint16_t tag = memo_tag(hash);
  LandingMemo& m = landing_memo_[slot];
  // (&&: the entry is not read when the tags differ.)
  bool hit = memo_tags_[slot] == tag && (m.flags & (kMemoUsed | kMemoFaultTolerant)) == (kMemoUsed | ft) &&
             m.support == s && m.broken == x.broken && m.body_x == body_x && m.body_y == body_y && m.step == step_bits;
  for (int i = 0; i < kLegs && hit; ++i) hit = !has_leg(s, i) || m.foot[i] == x.foot[i];
  if (hit) {
    if (!(m.flags & kMemoLanded)) return false;
    HexState& y = out.emplace_back();
    set_landing(x, s, body, step, y);
    y.margin = m.margin;
    y.foot = m.foot;
    return true;
  }
  const std::size_t before = out.size();
  const bool landed = land_uncached(x, s, body, step, 1, out, fault_tolerant);
  ++memo_misses_;
  memo_tags_[slot] = tag;
  m.flags = kMemoUsed | ft | (landed ? kMemoLanded : 0);
  m.support = s;
  m.broken = x.broken;
  m.body_x = body_x;
  m.body_y = body_y;
  m.step = step_bits;
  if (landed) {
    m.foot = out[before].foot;
    m.margin = out[before].margin;
  } else {
    for (int i = 0; i < kLegs; ++i) m.foot[i] = has_leg(s, i) ? x.foot[i] : kNoFoothold;
  }
  return landed;
}

bool TransitionModel::land_uncached(const HexState& x, LegMask s, const Vec2& body, double step, int count,
                                    std::vector<HexState>& out, bool fault_tolerant) const {
  HexState next;
  set_landing(x, s, body, step, next);
  const Vec2 back = -motion_direction(next.body);

  // Candidate footholds of each swing leg, best kinematic margin first.
  std::array<FootholdId, kLegs> occupied_ids;
  int n_occupied = 0;
  for (int j = 0; j < kLegs; ++j)
    if (has_leg(s, j)) occupied_ids[n_occupied++] = x.foot[j];
  for (int i = 0; i < kLegs; ++i) next.foot[i] = has_leg(s, i) ? x.foot[i] : kNoFoothold;
  // The legs land() places: the swing legs that are not broken (a broken leg is lifted for
  // good, never lands again).
  const LegMask to_place = static_cast<LegMask>(kAllLegs & ~s & ~x.broken);
  std::array<AnnularSector, kLegs> sectors;
  // Leg i's candidates: the free footholds of its workspace, each with an upper bound on
  // its KM; with km_floor > 0, only those whose bound reaches km_floor, read from the
  // cells that can hold them (the window walk, below). Returns the largest bound of a
  // whole walk (0 for a window).
  const auto gather = [&](int i, double km_floor) {
    const AnnularSector& ws = sectors[i];
    auto& cand = scratch_candidates_[i];
    cand.clear();
    // The bound, without square root or division, padded far beyond rounding: KM =
    // max(0, min(t_outer, t_inner, t_lo, t_hi)) (exit_distance_inside), and with
    // q = p - apex, qd = q.back, h2 = |q|^2 - qd^2: t_outer = -qd + sqrt(r_max^2 - h2)
    // <= -qd + r_max - h2 / (2 r_max) (sqrt concave), and each ray term is linear in q.
    const double rate_lo = cross(ws.ray_lo, back), rate_hi = cross(back, ws.ray_hi);
    const double inv_lo = rate_lo < 0 ? -1.0 / rate_lo : 0.0, inv_hi = rate_hi < 0 ? -1.0 / rate_hi : 0.0;
    const double half_inv_r = 0.5 / ws.r_max;
    const auto km_bound = [&](const Vec2& p) {
      const Vec2 q = p - ws.apex;
      const double qd = q.dot(back);
      double t = -qd + ws.r_max - (q.squaredNorm() - qd * qd) * half_inv_r;
      if (rate_lo < 0) t = std::min(t, cross(ws.ray_lo, q) * inv_lo);
      if (rate_hi < 0) t = std::min(t, cross(q, ws.ray_hi) * inv_hi);
      return std::max(0.0, t) * (1 + 1e-12) + 1e-7;
    };
    double largest = 0;
    if (km_floor > 0) {
      // The window: a point whose KM reaches km_floor stays in the sector while it moves
      // km_floor along `back`, so it lies in the sector's box and in that box moved by
      // -km_floor back (both widened by 1 um against rounding).
      auto& hits = scratch_hits_;
      const auto [lo, hi] = ws.bounds();
      const Vec2 shift = -km_floor * back, widen = Vec2::Constant(1e-6);
      terrain_.collect_in(ws, lo.cwiseMax(lo + shift) - widen, hi.cwiseMin(hi + shift) + widen, hits);
      cand.resize(hits.size());
      std::size_t n = 0;
      for (const Terrain::Hit& h : hits) {  // each written, kept when its bound reaches the floor
        const double bound = km_bound(h.p);
        cand[n] = {h.id, 0.0, bound};
        n += bound >= km_floor;
      }
      cand.resize(n);
    } else {
      terrain_.for_each_in(ws, [&](FootholdId id, const Vec2& p) {
        // (Filled in place: a pushed temporary costs a store-forwarding stall per point.)
        Candidate& c = cand.emplace_back();
        c.id = id;
        c.km = 0;
        c.km_bound = km_bound(p);
        largest = std::max(largest, c.km_bound);
      });
    }
    // Minus the footholds a support foot already stands on: those in the sector were
    // visited (for_each_in visits exactly the points contains() admits). Rarely any: with
    // disjoint workspaces a support foot stands in its own leg's sector only.
    for (int j = 0; j < n_occupied; ++j) {
      if (!ws.contains(terrain_.foothold(occupied_ids[j]))) continue;
      for (std::size_t c = 0; c < cand.size(); ++c)
        if (cand[c].id == occupied_ids[j]) {
          cand[c] = cand.back();
          cand.pop_back();
          break;
        }
    }
    return largest;
  };
  // Candidates best kinematic margin first; ties: nearer the nominal foothold, then lower x,
  // then lower y. Distinct footholds differ in position, so this is a strict total order and
  // the kept prefix does not depend on the order the terrain listed them in: above 64
  // combinations only the top k of each leg are ordered (the rest is never read).
  // The distance to the nominal foothold is computed only for a tie in KM.
  Vec2 nominal = Vec2::Zero();  // the nominal foothold of the leg being ordered
  const auto better = [&](const Candidate& a, const Candidate& b) {
    if (a.km != b.km) return a.km > b.km;
    const Vec2 &pa = terrain_.foothold(a.id), &pb = terrain_.foothold(b.id);
    const double na = (pa - nominal).norm(), nb = (pb - nominal).norm();
    if (na != nb) return na < nb;
    return pa.x() != pb.x() ? pa.x() < pb.x() : pa.y() < pb.y();
  };
  // Puts the best `keep` (<= 16) of leg i's candidates first, in order, with their exact KM,
  // by insertion, and returns how many it kept (keep, or fewer when the leg has fewer): a
  // candidate whose KM bound is below the last kept KM cannot enter (it is worse by KM), so
  // its exact KM is never needed. With a foothold cell c > 0 (docs/model.md §6.3) at most
  // one candidate of each cell of the c-grid is kept, the best of that cell: the kept ones
  // are the best `keep` of the cells' best. (A skipped candidate cannot be its cell's best
  // among the kept either: every kept one has a KM at least the last kept KM.)
  const double cell = params_.foothold_cell;
  using Cell = std::array<std::int64_t, 2>;
  const auto cell_of = [&](FootholdId id) {
    const Vec2& p = terrain_.foothold(id);  // cells centred on the multiples of c
    return Cell{static_cast<std::int64_t>(std::floor(p.x() / cell + 0.5)),
                static_cast<std::int64_t>(std::floor(p.y() / cell + 0.5))};
  };
  const auto keep_best = [&](int i, int keep) {
    auto& cand = scratch_candidates_[i];
    const AnnularSector& ws = sectors[i];
    nominal = next.body + nominal_offset_[i];
    std::array<Candidate, 16> top;
    std::array<Cell, 16> top_cell;
    int n_top = 0;
    for (Candidate& c : cand) {
      if (n_top == keep && c.km_bound < top[keep - 1].km) continue;
      c.km = ws.exit_distance_inside(terrain_.foothold(c.id), back);
      Cell cc{};
      int same = -1;  // the kept candidate of c's cell
      if (cell > 0) {
        cc = cell_of(c.id);
        for (int j = 0; j < n_top && same < 0; ++j)
          if (top_cell[j] == cc) same = j;
      }
      // c enters at the slot it frees: its cell's (when better than that one), else the end.
      int pos;
      if (same >= 0) {
        if (!better(c, top[same])) continue;
        pos = same;
      } else {
        if (n_top == keep && !better(c, top[keep - 1])) continue;
        pos = n_top < keep ? n_top++ : keep - 1;
      }
      for (; pos > 0 && better(c, top[pos - 1]); --pos) {
        top[pos] = top[pos - 1];
        top_cell[pos] = top_cell[pos - 1];
      }
      top[pos] = c;
      top_cell[pos] = cc;
    }
    std::copy(top.begin(), top.begin() + n_top, cand.begin());
    return n_top;
  };
  // The window walk, when two or more legs are placed (so that the top-k rule of §6.3 may
  // apply): leg i reads only the footholds whose KM bound reaches window_km_[i], and keeps
  // them when the k-th best of them (k = top_k) has an exact KM that reaches it. Every
  // foothold better than those k (by KM first) is then among them, so they are the leg's
  // top k, and the leg has at least as many candidates as were read. When the product of
  // those counts exceeds 64 the top-k rule applies whatever the true counts, and the
  // landing is exactly the one the whole walk gives; otherwise the legs read through the
  // window are walked again in whole. The threshold is a guess, moved after each landing
  // towards kWindowTarget..2 kWindowTarget footholds read (9 * 9 > 64): it changes how
  // much is read, never the result.
  // With one leg to place (the single window) the leg reads through its window the same
  // way, all of what it read is exact and ordered, and the search below runs over it; the
  // result stands when the footholds not read provably cannot change it (after the search),
  // else the leg is walked again in whole and the search repeated. Its proof bounds an
  // unread foothold's score through its KM, so it needs w_km > 0.
  const int top_k = params_.foothold_top_k;
  const int n_place = leg_count(to_place);
  const bool try_window = n_place >= 2 && top_k >= 1 && top_k <= kWindowTarget;
  // (The single window's proof is stated for the top k by KM alone: with foothold cells the
  // leg is walked in whole.)
  const bool try_single = n_place == 1 && top_k >= 1 && top_k <= kWindowTarget && params_.w_km > 0 && cell <= 0;
  LegMask windowed = 0;  // legs whose top k came through the window
  int single = -1, single_read = 0;  // the leg read through the single window, and how many it read
  // The threshold's moves: after a window that stood, towards kWindowTarget..2 kWindowTarget
  // footholds read; after one that did not, two steps down.
  const auto window_stood = [](double& floor, int read) {
    if (read > 2 * kWindowTarget) floor += kWindowStep;
    if (read < kWindowTarget) floor = std::max(0.0, floor - kWindowStep);
  };
  const auto window_fell = [](double& floor) { floor = std::max(0.0, floor - 2 * kWindowStep); };
  for (int i = 0; i < kLegs; ++i) {
    if (!has_leg(to_place, i)) continue;
    sectors[i] = workspace(i, next.body);
    auto& cand = scratch_candidates_[i];
    double& floor = window_km_[i];
    if (try_window && floor > 0) {
      gather(i, floor);
      const int read = static_cast<int>(cand.size());
      if (read >= top_k) {
        if (keep_best(i, top_k) == top_k && cand[static_cast<std::size_t>(top_k - 1)].km >= floor) {
          windowed |= leg_bit(i);
          window_stood(floor, read);
          continue;
        }
      }
      window_fell(floor);
    }
    if (try_single && floor > 0) {
      gather(i, floor);
      const int read = static_cast<int>(cand.size());
      if (read >= top_k) {
        nominal = next.body + nominal_offset_[i];
        for (Candidate& c : cand) c.km = sectors[i].exit_distance_inside(terrain_.foothold(c.id), back);
        insertion_sort(cand.data(), cand.data() + cand.size(), better);
        if (cand[static_cast<std::size_t>(top_k - 1)].km >= floor) {
          single = i;
          single_read = read;
          continue;
        }
      }
      window_fell(floor);
    }
    const double largest = gather(i, 0.0);
    if ((try_window || try_single) && floor <= 0 && cand.size() >= 2 * kWindowTarget)
      floor = std::max(0.0, largest - kWindowDepth);
  }
  std::array<int, kLegs> swing{};
  int n_swing = 0;
  long product = 1;
  const auto count_swing_legs = [&] {
    n_swing = 0;
    product = 1;
    for (int i = 0; i < kLegs; ++i) {
      if (!has_leg(to_place, i) || scratch_candidates_[i].empty()) continue;
      swing[n_swing++] = i;
      product = std::min(product * static_cast<long>(scratch_candidates_[i].size()), kExhaustiveCombinations + 1);
    }
  };
  count_swing_legs();
  if (windowed && product <= kExhaustiveCombinations) {  // the counts read do not settle the rule
    for (int i = 0; i < kLegs; ++i)
      if (has_leg(windowed, i)) gather(i, 0.0);
    windowed = 0;
    count_swing_legs();
  }
  // A leg without a free foothold in reach makes the transition impossible, or with fault
  // tolerance is held up: an environmental fault leg, floating at its nominal position.
  if (!fault_tolerant)
    for (int i = 0; i < kLegs; ++i)
      if (has_leg(to_place, i) && scratch_candidates_[i].empty()) return false;

  struct Scored {
    double score, margin;
    std::array<int, kLegs> pick;
  };
  std::array<Scored, 8> best;
  int n_best = 0;
  count = std::clamp(count, 1, 8);
  std::array<Vec2, kLegs> by_leg, pts;  // ground feet after landing, by leg and in leg order
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(s, i)) by_leg[i] = terrain_.foothold(x.foot[i]);
  LegMask down = s;
  int next_lift = -1;
  int first_edge = 0;  // star_hull_margin_until's hint: the hull edge of the last least distance
  // The support feet's part of both SM bounds below (they stay where they are).
  SupportBound support_feet;
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(s, i)) support_feet.add(by_leg[i] - next.body);
  // The search over the combinations, once, or twice when the single window's footholds
  // turn out not to settle the result (below): then again over the whole walk.
  while (true) {
    std::array<int, kLegs> size{};
    // ordered[k]: how many of the kept candidates of swing leg k are in their final order
    // (the rest of the kept ones follow, unordered, and are ordered on first read: the search
    // below usually stops after the first one or two of a long list).
    std::array<int, kLegs> ordered{};
    for (int k = 0; k < n_swing; ++k) {
      auto& cand = scratch_candidates_[swing[k]];
      nominal = next.body + nominal_offset_[swing[k]];
      const AnnularSector& ws = sectors[swing[k]];
      const int n = static_cast<int>(cand.size());
      size[k] = product > kExhaustiveCombinations ? std::min(n, params_.foothold_top_k) : n;
      if (has_leg(windowed, swing[k]) || swing[k] == single) {  // its top k are first, in order (keep_best, sort)
        ordered[k] = size[k];
        continue;
      }
      if (product > kExhaustiveCombinations && cell > 0) {  // the top k of the cells' best
        size[k] = keep_best(swing[k], size[k]);
        ordered[k] = size[k];
        continue;
      }
      if (size[k] == n || size[k] > 16) {
        for (Candidate& c : cand) c.km = ws.exit_distance_inside(terrain_.foothold(c.id), back);
        if (size[k] < n) {
          std::partial_sort(cand.begin(), cand.begin() + size[k], cand.end(), better);
          ordered[k] = size[k];
        } else if (n <= 8) {
          insertion_sort(cand.data(), cand.data() + n, better);
          ordered[k] = n;
        }  // else ordered on first read
        continue;
      }
      ordered[k] = size[k];
      keep_best(swing[k], size[k]);
    }

    // Exhaustive search over the (kept) combinations; the best `count` distinct ones win.
    // Ties keep the earlier combination in candidate order (higher KM for lower legs).
    n_best = 0;
    std::array<int, kLegs> pick{};
    down = s;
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
      SupportBound h = support_feet;
      // A leg of few kept candidates adds them all; one of many adds the corners of their
      // bounding box instead, which contains them (a support function at least as large:
      // still an upper bound, for a fraction of the work).
      constexpr int kBoxAbove = 4;
      for (int k = 0; k < n_swing; ++k) {
        const auto& cand = scratch_candidates_[swing[k]];
        if (size[k] <= kBoxAbove) {
          for (int c = 0; c < size[k]; ++c) h.add(terrain_.foothold(cand[c].id) - next.body);
          continue;
        }
        Vec2 lo = terrain_.foothold(cand[0].id), hi = lo;
        for (int c = 1; c < size[k]; ++c) {
          const Vec2& p = terrain_.foothold(cand[c].id);
          lo = lo.cwiseMin(p);
          hi = hi.cwiseMax(p);
        }
        h.add_box(lo - next.body, hi - next.body);
      }
      sm_bound = h.least() + 1e-9;
    }
    // With sway (the extended model, docs/model.md §6.3/§7.2) and four or five feet on the
    // ground after landing, the margin term is taken in the polygon that will carry the COG
    // when the next leg lifts: the feet on the ground after landing without R, the support leg of least KM along MD at the new pose (a broken leg
    // still on the ground first: it is the next to lift, §7.3). The recorded margin is
    // still SM over every foot on the ground.
    next_lift = -1;
    if (headings_.size() > 1 && leg_count(down) > 3 && leg_count(down) < kLegs) {
      double least = std::numeric_limits<double>::infinity();
      for (int i = 0; i < kLegs; ++i) {
        if (!has_leg(s, i)) continue;
        const double km = has_leg(x.broken, i) ? -1.0 : workspace(i, next.body).exit_distance(by_leg[i], back);
        if (km < least) {
          least = km;
          next_lift = i;
        }
      }
    }
    while (true) {
      bool distinct = true;
      double km_sum = 0;
      for (int k = 0; k < n_swing; ++k)
        if (pick[k] >= ordered[k]) {  // order the next stretch of leg k's kept candidates
          auto& cand = scratch_candidates_[swing[k]];
          nominal = next.body + nominal_offset_[swing[k]];
          const int upto = std::min(size[k], std::max(pick[k] + 1, 2 * ordered[k] + 4));
          std::partial_sort(cand.begin() + ordered[k], cand.begin() + upto, cand.begin() + size[k], better);
          ordered[k] = upto;
        }
      for (int k = 0; k < n_swing; ++k) {
        const Candidate& c = scratch_candidates_[swing[k]][pick[k]];
        for (int j = 0; j < k; ++j) distinct = distinct && scratch_candidates_[swing[j]][pick[j]].id != c.id;
        km_sum += c.km;
      }
      const double mean_km = n_swing > 0 ? km_sum / n_swing : 0.0;
      const double km_term = params_.w_km * mean_km;  // the score's KM term (below)
      const bool hopeless = n_best == count && km_term + params_.w_sm * sm_bound <= best[count - 1].score;
      if (hopeless && params_.w_km >= 0) {
        // Candidates come in non-increasing KM, and rounding is monotone, so every later
        // combination that agrees with this one before its last nonzero pick t (and has any
        // picks after t, all of which now stand at 0) has a KM sum <= this one's: hopeless
        // too, against scores that only grow. Skip them: the same result, fewer polygons.
        int t = n_swing - 1;
        while (t > 0 && pick[t] == 0) --t;
        if (t <= 0 && pick[0] == 0) break;  // every combination left is hopeless
        for (int k = std::max(t, 0); k < n_swing; ++k) pick[k] = size[k] - 1;
      } else if (distinct) {
        for (int k = 0; k < n_swing; ++k) by_leg[swing[k]] = terrain_.foothold(scratch_candidates_[swing[k]][pick[k]].id);
        int n = 0;
        for (int i = 0; i < kLegs; ++i)
          if (has_leg(down, i)) pts[n++] = by_leg[i];
        // The COG is inside the support polygon (SM_s >= BM_min at the new pose), so with the
        // feet in leg order around it the star-shaped pass applies.
        double sm, sm_score;
        if (next_lift < 0) {
          // A combination that cannot enter the winners may stop at any edge whose distance
          // already makes its score no better than the last winner's (the margin only falls
          // with more edges, and w_sm >= 0 keeps the score monotone in it).
          // (0.0 + km_term: the score below with keeps_lift = 0, the same rounding.)
          const bool may_give_up = n_best == count && params_.w_sm >= 0;
          sm = feet_in_angular_order_
                   ? star_hull_margin_until(pts.data(), n, next.body,
                                            [&](double least) {
                                              return may_give_up && 0.0 + km_term + params_.w_sm * least <= best[count - 1].score;
                                            },
                                            first_edge)
                   : hull_margin(pts.data(), n, next.body);
          sm_score = sm;
        } else {  // the margin over every foot is computed for the winners only (below)
          std::array<Vec2, kLegs> rest;
          int m = 0;
          for (int i = 0; i < kLegs; ++i)
            if (has_leg(down, i) && i != next_lift) rest[m++] = by_leg[i];
          sm_score = hull_margin(rest.data(), m, next.body);
          sm = sm_score;
        }
        // A landing after which R cannot be lifted (SM' < BM_min) ranks after every one after
        // which it can (the penalty only lowers a score, so the bound above still holds).
        const double keeps_lift = next_lift < 0 || sm_score >= params_.bm_min - kMarginTolerance ? 0.0 : -kNoNextLift;
        const double score = keeps_lift + km_term + params_.w_sm * sm_score;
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
    if (single < 0) break;
    // The single window read the footholds whose KM bound reaches the threshold f, and its
    // top k (by KM) are among them. The result is the whole walk's when (a) each winner is
    // among those top k (the top-k rule, if it applies, chooses among them) and (b) no
    // foothold left unread can enter the winners: its KM < f and its SM is at most the
    // support function bound over the support feet and the corners of the sector's box,
    // so its score <= w_km f + w_sm bound (rounding is monotone), which must be below the
    // last winner's (ties keep the earlier combination, and an unread one may come first).
    double& floor = window_km_[single];
    bool settled = n_best == count;
    for (int j = 0; j < n_best; ++j) settled = settled && best[j].pick[0] < top_k;
    if (settled) {
      SupportBound h = support_feet;
      const auto [lo, hi] = sectors[single].bounds();
      h.add_box(lo - next.body, hi - next.body);
      settled = params_.w_km * floor + params_.w_sm * (h.least() + 1e-9) < best[count - 1].score;
    }
    if (settled) {
      window_stood(floor, single_read);
      break;
    }
    window_fell(floor);
    gather(single, 0.0);
    single = -1;
    count_swing_legs();
  }
  if (n_best == 0) return false;  // swing legs compete for the same single footholds
  for (int j = 0; j < n_best; ++j) {
    HexState y = next;
    for (int k = 0; k < n_swing; ++k) y.foot[swing[k]] = scratch_candidates_[swing[k]][best[j].pick[k]].id;
    y.margin = best[j].margin;
    if (next_lift >= 0) {  // SM over every foot on the ground (§6.4)
      int n = 0;
      for (int i = 0; i < kLegs; ++i)
        if (has_leg(down, i)) pts[n++] = terrain_.foothold(y.foot[i]);
      y.margin = feet_in_angular_order_ ? star_hull_margin(pts.data(), n, y.body) : hull_margin(pts.data(), n, y.body);
    }
    out.push_back(y);
  }
  return true;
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

}  // namespace hexplan
