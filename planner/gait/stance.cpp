#include "gait/stance.h"

#include "gait/support_state.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace hexplan {

namespace {
// Grid points of a leg's workspace sector (body at the origin), boundaries included.
std::vector<Vec2> sector_grid(const Robot& robot, int leg, int n) {
  const AnnularSector s = robot.workspace(leg, Vec2::Zero(), 0.0);
  std::vector<Vec2> out;
  for (int a = 0; a < n; ++a)
    for (int r = 0; r < n; ++r) {
      const double rad = s.r_min + (s.r_max - s.r_min) * r / (n - 1);
      const double bearing = s.heading - s.half_angle + 2 * s.half_angle * a / (n - 1);
      out.push_back(s.apex + rad * Vec2(std::cos(bearing), std::sin(bearing)));
    }
  return out;
}

// The largest COG margin over every choice of one grid point per leg of `legs`, or the
// first margin found that is >= enough (the caller needs only to know that one is: the
// search stops there, so only an answer below `enough` is the maximum).
double best_margin(const std::vector<std::vector<Vec2>>& grids, double enough) {
  const int m = static_cast<int>(grids.size());
  std::vector<std::size_t> pick(static_cast<std::size_t>(m), 0);
  double best = -std::numeric_limits<double>::infinity();
  std::array<Vec2, kLegs> pts;
  while (true) {
    for (int k = 0; k < m; ++k) pts[static_cast<std::size_t>(k)] = grids[static_cast<std::size_t>(k)][pick[static_cast<std::size_t>(k)]];
    best = std::max(best, hull_margin(pts.data(), m, Vec2::Zero()));
    if (best >= enough) return best;
    int k = m - 1;
    for (; k >= 0; --k) {
      if (++pick[static_cast<std::size_t>(k)] < grids[static_cast<std::size_t>(k)].size()) break;
      pick[static_cast<std::size_t>(k)] = 0;
    }
    if (k < 0) break;
  }
  return best;
}
}  // namespace

StanceCheck check_stance(const Robot& robot, LegMask working, double bm_min, int grid) {
  StanceCheck out;
  const int n = leg_count(working);
  std::ostringstream msg;
  msg.precision(3);
  msg << std::fixed;
  if (n < 4) {
    out.possible = false;
    msg << "only " << n << " working legs: while one swings, fewer than three hold the body";
    out.reason = msg.str();
    return out;
  }
  const int g = n >= 6 ? 3 : (n == 5 ? std::max(3, grid - 2) : grid);
  for (int leg = 0; leg < kLegs; ++leg) {
    if (!has_leg(working, leg)) continue;
    std::vector<std::vector<Vec2>> grids;
    for (int i = 0; i < kLegs; ++i)
      if (has_leg(working, i) && i != leg) grids.push_back(sector_grid(robot, i, g));
    const double m = best_margin(grids, bm_min);
    if (m < bm_min) {
      out.possible = false;
      out.leg = leg;
      out.best_margin = m;
      msg << "no statically stable stance lets L" << leg + 1 << " swing: with their feet anywhere in their workspaces ("
          << g << "x" << g << " grid per sector) the other working legs " << leg_list(static_cast<LegMask>(working & ~leg_bit(leg)))
          << (m < 0 ? " leave the COG at best " : " hold the COG at best ") << std::abs(m)
          << (m < 0 ? " m outside their polygon" : " m inside their polygon") << ", less than BM_min " << bm_min << " m";
      out.reason = msg.str();
      return out;
    }
  }
  return out;
}

}  // namespace hexplan
