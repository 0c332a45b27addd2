// Planar geometry of the robot and its support polygons (docs/model.md §2 and §5), for drawing.
// The planner is the authority; these functions only reproduce what it computes so the UI
// can show it: workspace sectors, the support polygon (convex hull of the support feet),
// the reduced polygon (inward offset by bm_min) and the COG's stability margin.

export const LEGS = 6;
export const LEG_NAMES = ['L1', 'L2', 'L3', 'L4', 'L5', 'L6'];

// Elspider defaults (assets/robots/elspider.json); a plan's `robot` overrides them.
export const DEFAULT_ROBOT = {
  body_radius: 0.40, body_height: 0.50, coxa: 0.18, thigh: 0.50, shank: 0.50, foot_radius: 0.025,
  hip_bearing_deg: [30, 90, 150, -150, -90, -30],
  workspace_r_min: 0.20, workspace_r_max: 0.86, workspace_half_angle_deg: 45,
  nominal_reach: 0.50, swing_clearance: 0.15,
};

const rad = (d) => (d * Math.PI) / 180;

export function robotFrom(r) {
  return { ...DEFAULT_ROBOT, ...(r || {}) };
}

// Leg i (0-based) in the world, for a body pose [x, y, yaw]: hip, coxa end (the sector's
// apex), nominal foothold, bearing.
export function legFrame(robot, body, i) {
  const yaw = body[2] || 0;
  const th = rad(robot.hip_bearing_deg[i]) + yaw;
  const c = Math.cos(th), s = Math.sin(th);
  const hipR = robot.body_radius, apexR = robot.body_radius + robot.coxa;
  const nomR = apexR + robot.nominal_reach;
  return {
    bearing: th,
    hip: [body[0] + hipR * c, body[1] + hipR * s],
    apex: [body[0] + apexR * c, body[1] + apexR * s],
    nominal: [body[0] + nomR * c, body[1] + nomR * s],
  };
}

// The nominal stance: every foot at its nominal foothold.
export function nominalFeet(robot, body) {
  return Array.from({ length: LEGS }, (_, i) => legFrame(robot, body, i).nominal);
}

// Whether a point lies in leg i's workspace sector at the given body pose.
export function inSector(robot, body, i, p) {
  const f = legFrame(robot, body, i);
  const dx = p[0] - f.apex[0], dy = p[1] - f.apex[1];
  const r = Math.hypot(dx, dy);
  if (r < robot.workspace_r_min - 1e-9 || r > robot.workspace_r_max + 1e-9) return false;
  let d = Math.atan2(dy, dx) - f.bearing;
  d = Math.atan2(Math.sin(d), Math.cos(d));
  return Math.abs(d) <= rad(robot.workspace_half_angle_deg) + 1e-9;
}

// Convex hull (counter-clockwise, no collinear points), Andrew's monotone chain.
export function convexHull(points) {
  const pts = points.map((p) => [p[0], p[1]]).sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  if (pts.length < 3) return pts;
  const cross = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  const lower = [], upper = [];
  for (const p of pts) {
    while (lower.length >= 2 && cross(lower[lower.length - 2], lower[lower.length - 1], p) <= 1e-12) lower.pop();
    lower.push(p);
  }
  for (let k = pts.length - 1; k >= 0; k--) {
    const p = pts[k];
    while (upper.length >= 2 && cross(upper[upper.length - 2], upper[upper.length - 1], p) <= 1e-12) upper.pop();
    upper.push(p);
  }
  upper.pop(); lower.pop();
  return lower.concat(upper);
}

// Signed distance of p to the nearest edge of a counter-clockwise convex polygon (positive
// inside); -Infinity for fewer than three vertices.
export function stabilityMargin(hull, p) {
  if (hull.length < 3) return -Infinity;
  let m = Infinity;
  for (let k = 0; k < hull.length; k++) {
    const a = hull[k], b = hull[(k + 1) % hull.length];
    const ex = b[0] - a[0], ey = b[1] - a[1];
    const len = Math.hypot(ex, ey) || 1;
    // inward normal of a CCW polygon is (-ey, ex)
    const d = ((p[0] - a[0]) * -ey + (p[1] - a[1]) * ex) / len;
    m = Math.min(m, d);
  }
  return m;
}

// The inward offset of a CCW convex polygon by d: the points whose margin is >= d. Clips the
// polygon by each edge's shifted half-plane, so it shrinks to nothing cleanly.
export function offsetInward(hull, d) {
  if (hull.length < 3) return [];
  let poly = hull.slice();
  for (let k = 0; k < hull.length && poly.length; k++) {
    const a = hull[k], b = hull[(k + 1) % hull.length];
    const ex = b[0] - a[0], ey = b[1] - a[1];
    const len = Math.hypot(ex, ey) || 1;
    const nx = -ey / len, ny = ex / len;
    const side = (p) => (p[0] - a[0]) * nx + (p[1] - a[1]) * ny - d;
    const out = [];
    for (let j = 0; j < poly.length; j++) {
      const p = poly[j], q = poly[(j + 1) % poly.length];
      const sp = side(p), sq = side(q);
      if (sp >= 0) out.push(p);
      if ((sp >= 0) !== (sq >= 0)) {
        const t = sp / (sp - sq);
        out.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
      }
    }
    poly = out;
  }
  return poly.length >= 3 ? poly : [];
}

// Area-weighted centroid and area of a polygon (paper eqs. 1-3).
export function centroidArea(poly) {
  let a = 0, cx = 0, cy = 0;
  for (let k = 0; k < poly.length; k++) {
    const p = poly[k], q = poly[(k + 1) % poly.length];
    const c = p[0] * q[1] - q[0] * p[1];
    a += c; cx += (p[0] + q[0]) * c; cy += (p[1] + q[1]) * c;
  }
  a /= 2;
  if (Math.abs(a) < 1e-12) return { area: 0, centroid: poly[0] || [0, 0] };
  return { area: Math.abs(a), centroid: [cx / (6 * a), cy / (6 * a)] };
}

// Support polygon, reduced polygon and COG margin for the given feet and support flags.
export function supportGeometry(feet, support, cog, bmMin) {
  const pts = feet.filter((_, i) => support[i]);
  const hull = convexHull(pts);
  // bm_min comes from GET /api/params: until it has answered there is no reduced polygon.
  const reduced = Number.isFinite(bmMin) ? offsetInward(hull, bmMin) : [];
  const margin = stabilityMargin(hull, cog);
  return { hull, reduced, margin };
}

// Whether the robot can stand at the start with these legs up (docs/model.md §6.6, the
// paper's start, `fault_standing` 0): the usable legs' nominal feet must hold the COG at
// least bm_min inside. Returns null when they do, else {usable, margin} (legs 1-6, m; the
// margin negative when the COG lies outside their polygon, -Infinity for fewer than three).
export function standProblem(robot, broken, bmMin) {
  const usable = [];
  for (let i = 0; i < LEGS; i++) if (!broken.has(i + 1)) usable.push(i);
  if (usable.length < 3) return { usable: usable.map((i) => i + 1), margin: -Infinity };
  const feet = nominalFeet(robot, [0, 0, 0]);
  const hull = convexHull(usable.map((i) => feet[i]));
  const sm = stabilityMargin(hull, [0, 0]);
  return sm < bmMin ? { usable: usable.map((i) => i + 1), margin: sm } : null;
}

// The COG's margin in the convex hull of n points (planner/geometry/polygon.cpp
// hull_margin): over every ordered pair that is a hull edge (the other points on its left),
// the least signed distance of p to it (positive inside). Coincident points add no edge.
function hullMargin(pts, p) {
  const n = pts.length;
  if (n < 2) return -Infinity;
  let sm = Infinity;
  for (let a = 0; a < n; a++) {
    for (let b = 0; b < n; b++) {
      if (a === b) continue;
      const ex = pts[b][0] - pts[a][0], ey = pts[b][1] - pts[a][1];
      const len2 = ex * ex + ey * ey;
      if (len2 === 0) continue;
      const inv = 1 / Math.sqrt(len2);
      let edge = true;
      for (let c = 0; c < n && edge; c++) {
        edge = c === a || c === b || (ex * (pts[c][1] - pts[a][1]) - ey * (pts[c][0] - pts[a][0])) * inv >= -1e-9;
      }
      if (edge) sm = Math.min(sm, (ex * (p[1] - pts[a][1]) - ey * (p[0] - pts[a][0])) * inv);
    }
  }
  return sm;
}

// Grid points of leg i's workspace sector, body at the origin (g radii x g bearings,
// boundaries included), as planner/gait/stance.cpp's sector_grid.
function sectorGrid(robot, i, g) {
  const f = legFrame(robot, [0, 0, 0], i);
  const half = rad(robot.workspace_half_angle_deg);
  const out = [];
  for (let a = 0; a < g; a++) {
    for (let r = 0; r < g; r++) {
      const rr = robot.workspace_r_min + (robot.workspace_r_max - robot.workspace_r_min) * r / (g - 1);
      const b = f.bearing - half + 2 * half * a / (g - 1);
      out.push([f.apex[0] + rr * Math.cos(b), f.apex[1] + rr * Math.sin(b)]);
    }
  }
  return out;
}

// The largest COG margin over every choice of one grid point per leg (stops as soon as one
// reaches `enough`: then only "possible" matters, not the figure).
function bestMargin(grids, enough) {
  const m = grids.length;
  const pick = new Array(m).fill(0);
  const pts = new Array(m);
  let best = -Infinity;
  for (;;) {
    for (let k = 0; k < m; k++) pts[k] = grids[k][pick[k]];
    best = Math.max(best, hullMargin(pts, [0, 0]));
    if (best >= enough) return best;
    let k = m - 1;
    for (; k >= 0; k--) {
      if (++pick[k] < grids[k].length) break;
      pick[k] = 0;
    }
    if (k < 0) return best;
  }
}

// Whether the robot can walk at all with these legs broken (docs/model.md §7.4, the
// planner's check_stance in planner/gait/stance.cpp, reproduced on the same grid): every
// working leg must swing again, so for each the other working legs must be able to hold
// the COG at least bm_min inside their polygon with their feet somewhere in their
// workspaces. Returns null when they can, else {leg, holders, margin, grid} (legs 1-6:
// the first working leg that can never swing, the legs that would have to hold the body
// meanwhile, the best margin they reach, m, negative when the COG stays outside), or
// {working} when fewer than four legs work (one swinging leaves fewer than three).
const walkCache = new Map();
export function walkProblem(robot, broken, bmMin) {
  const working = [];
  for (let i = 0; i < LEGS; i++) if (!broken.has(i + 1)) working.push(i);
  if (working.length < 4) return { working: working.map((i) => i + 1) };
  const key = JSON.stringify([robot.body_radius, robot.coxa, robot.hip_bearing_deg, robot.workspace_r_min,
    robot.workspace_r_max, robot.workspace_half_angle_deg, working, bmMin]);
  if (walkCache.has(key)) return walkCache.get(key);
  const g = working.length >= 6 ? 3 : working.length === 5 ? 5 : 7;
  const grids = new Map(working.map((i) => [i, sectorGrid(robot, i, g)]));
  let out = null;
  for (const leg of working) {
    const holders = working.filter((i) => i !== leg);
    const m = bestMargin(holders.map((i) => grids.get(i)), bmMin);
    if (m < bmMin) {
      out = { leg: leg + 1, holders: holders.map((i) => i + 1), margin: m, grid: g };
      break;
    }
  }
  walkCache.set(key, out);
  return out;
}

// Quintic blend with zero velocity and acceleration at both ends (docs/model.md §11).
export const quintic = (u) => u * u * u * (10 - 15 * u + 6 * u * u);
