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

// What a set of broken legs allows (can it stand, can it walk: docs/model.md §6.6, §7.4) is
// the server's answer, GET /api/legsets (legsets.js), computed by the planner's own
// check_stance; the page does not copy that search.

// Quintic blend with zero velocity and acceleration at both ends (docs/model.md §11).
export const quintic = (u) => u * u * u * (10 - 15 * u + 6 * u * u);
