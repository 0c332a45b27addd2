// Drawing the hexapod in the top view: body, legs (hip -> coxa end -> foot), workspace
// sectors, support polygon, reduced polygon and the COG with its margin. A lifted foot is
// drawn as a ring whose size grows with its height; a broken leg is red and held up.
import { LEGS, legFrame, supportGeometry, centroidArea } from './geom.js';

export const LEG_COLOURS = ['#1565c0', '#2e7d32', '#6a1b9a', '#ef6c00', '#00838f', '#ad1457'];
// a leg held up for want of a foothold (not broken): grey and dotted
export const HELD_COLOUR = '#8a8a8a';

// pose: { body:[x,y,yaw], feet:[[x,y]x6], lift:[m x6], contact:[bool x6], fault:[bool x6],
//         support:[bool x6] (the legs whose polygon to show) }
// opts: { robot, broken:Set(1..6), bmMin, sectors, polygons, alpha, hoverLeg, label }
export function drawRobot(ctx, view, pose, opts) {
  const robot = opts.robot;
  const body = pose.body;
  const s = view.scale;
  ctx.globalAlpha = opts.alpha ?? 1;
  const frames = Array.from({ length: LEGS }, (_, i) => legFrame(robot, body, i));

  if (opts.sectors) {
    const half = (robot.workspace_half_angle_deg * Math.PI) / 180;
    for (let i = 0; i < LEGS; i++) {
      const f = frames[i];
      const [ax, ay] = view.w2s(f.apex[0], f.apex[1]);
      // screen y is flipped: angles negate
      const a0 = -(f.bearing + half), a1 = -(f.bearing - half);
      ctx.beginPath();
      ctx.arc(ax, ay, robot.workspace_r_max * s, a0, a1);
      ctx.arc(ax, ay, robot.workspace_r_min * s, a1, a0, true);
      ctx.closePath();
      const broken = opts.broken.has(i + 1);
      ctx.fillStyle = broken ? 'rgba(211,47,47,0.05)' : hexA(LEG_COLOURS[i], 0.07);
      ctx.fill();
      ctx.strokeStyle = broken ? 'rgba(211,47,47,0.35)' : hexA(LEG_COLOURS[i], opts.hoverLeg === i ? 0.9 : 0.35);
      ctx.lineWidth = opts.hoverLeg === i ? 2 : 1;
      ctx.setLineDash(broken ? [4, 3] : []);
      ctx.stroke();
      ctx.setLineDash([]);
    }
  }

  const cog = [body[0], body[1]];
  if (opts.polygons && pose.support) {
    const g = supportGeometry(pose.feet, pose.support, cog, opts.bmMin);
    if (g.hull.length >= 3) {
      polyPath(ctx, view, g.hull);
      ctx.fillStyle = 'rgba(242, 194, 0, 0.18)'; ctx.fill();
      ctx.strokeStyle = 'rgba(190, 140, 0, 0.9)'; ctx.lineWidth = 1.5; ctx.stroke();
      if (g.reduced.length >= 3) {
        polyPath(ctx, view, g.reduced);
        ctx.setLineDash([5, 3]);
        ctx.strokeStyle = 'rgba(150, 100, 0, 0.9)'; ctx.lineWidth = 1; ctx.stroke();
        ctx.setLineDash([]);
        const { centroid } = centroidArea(g.reduced);
        const [cx, cy] = view.w2s(centroid[0], centroid[1]);
        ctx.strokeStyle = 'rgba(150,100,0,0.9)';
        ctx.beginPath(); ctx.moveTo(cx - 3, cy - 3); ctx.lineTo(cx + 3, cy + 3); ctx.moveTo(cx + 3, cy - 3); ctx.lineTo(cx - 3, cy + 3); ctx.stroke();
      }
    }
    pose.margin = g.margin;
  }

  // body: the hexagon through the hips
  ctx.beginPath();
  frames.forEach((f, k) => {
    const [x, y] = view.w2s(f.hip[0], f.hip[1]);
    if (k) ctx.lineTo(x, y); else ctx.moveTo(x, y);
  });
  ctx.closePath();
  ctx.fillStyle = 'rgba(55, 71, 79, 0.22)'; ctx.fill();
  ctx.strokeStyle = '#37474f'; ctx.lineWidth = 1.6; ctx.stroke();
  // heading tick
  const yaw = body[2] || 0;
  const [bx, by] = view.w2s(body[0], body[1]);
  const [hx, hy] = view.w2s(body[0] + 0.3 * Math.cos(yaw), body[1] + 0.3 * Math.sin(yaw));
  ctx.beginPath(); ctx.moveTo(bx, by); ctx.lineTo(hx, hy); ctx.strokeStyle = '#37474f'; ctx.lineWidth = 1; ctx.stroke();

  // legs
  for (let i = 0; i < LEGS; i++) {
    const f = frames[i];
    const foot = pose.feet[i];
    const lift = pose.lift ? pose.lift[i] : 0;
    const broken = opts.broken.has(i + 1);
    // up and faulty: broken (red, dashed, crossed) or held up for want of a foothold (grey, dotted)
    const fault = broken || (pose.fault && pose.fault[i]);
    const held = fault && !broken;
    const down = pose.contact ? pose.contact[i] && lift <= 1e-6 : !fault;
    const col = held ? HELD_COLOUR : fault ? '#d32f2f' : LEG_COLOURS[i];
    const [h1, h2] = view.w2s(f.hip[0], f.hip[1]);
    const [c1, c2] = view.w2s(f.apex[0], f.apex[1]);
    const [f1, f2] = view.w2s(foot[0], foot[1]);
    ctx.strokeStyle = col; ctx.lineWidth = opts.hoverLeg === i ? 3.5 : 2.2;
    ctx.setLineDash(held ? [1.5, 2.5] : fault ? [4, 3] : []);
    ctx.beginPath(); ctx.moveTo(h1, h2); ctx.lineTo(c1, c2); ctx.lineTo(f1, f2); ctx.stroke();
    ctx.setLineDash([]);
    const r0 = Math.max(2.5, robot.foot_radius * s * 1.6);
    if (down) {
      ctx.beginPath(); ctx.arc(f1, f2, r0, 0, Math.PI * 2);
      ctx.fillStyle = col; ctx.fill();
    } else {
      // a lifted foot: shadow dot on the ground and a ring that grows with the height
      const z = fault ? robot.swing_clearance : lift;
      const ring = r0 * (1 + 3 * z / Math.max(0.01, robot.swing_clearance));
      ctx.beginPath(); ctx.arc(f1, f2, 1.5, 0, Math.PI * 2); ctx.fillStyle = 'rgba(0,0,0,0.35)'; ctx.fill();
      ctx.beginPath(); ctx.arc(f1, f2, ring, 0, Math.PI * 2);
      ctx.strokeStyle = col; ctx.lineWidth = 1.8; ctx.stroke();
      if (fault && !held) {
        ctx.beginPath();
        ctx.moveTo(f1 - ring * 0.6, f2 - ring * 0.6); ctx.lineTo(f1 + ring * 0.6, f2 + ring * 0.6);
        ctx.moveTo(f1 + ring * 0.6, f2 - ring * 0.6); ctx.lineTo(f1 - ring * 0.6, f2 + ring * 0.6);
        ctx.stroke();
      }
    }
    if (s >= 35) {
      ctx.fillStyle = col; ctx.font = 'bold 10px "DejaVu Sans", sans-serif';
      ctx.textAlign = 'center'; ctx.textBaseline = 'middle';
      const lx = f.apex[0] + 0.12 * Math.cos(f.bearing), ly = f.apex[1] + 0.12 * Math.sin(f.bearing);
      const [tx, ty] = view.w2s(lx, ly);
      ctx.fillText('L' + (i + 1), tx + (Math.cos(f.bearing) < 0 ? -10 : 10), ty - (Math.sin(f.bearing) >= 0 ? 8 : -8));
    }
  }

  // COG
  ctx.beginPath(); ctx.arc(bx, by, 4.5, 0, Math.PI * 2);
  ctx.fillStyle = '#fff'; ctx.fill();
  ctx.strokeStyle = '#111'; ctx.lineWidth = 1.5; ctx.stroke();
  ctx.beginPath();
  ctx.moveTo(bx, by); ctx.arc(bx, by, 4.5, 0, Math.PI / 2); ctx.closePath();
  ctx.moveTo(bx, by); ctx.arc(bx, by, 4.5, Math.PI, Math.PI * 1.5); ctx.closePath();
  ctx.fillStyle = '#111'; ctx.fill();
  if (opts.label && s >= 30) {
    ctx.font = '10px "DejaVu Sans", sans-serif'; ctx.fillStyle = '#222'; ctx.textAlign = 'left';
    ctx.fillText(opts.label, bx + 8, by - 8);
  }
  ctx.globalAlpha = 1;
}

export function polyPath(ctx, view, pts) {
  ctx.beginPath();
  pts.forEach((p, k) => {
    const [x, y] = view.w2s(p[0], p[1]);
    if (k) ctx.lineTo(x, y); else ctx.moveTo(x, y);
  });
  ctx.closePath();
}

export function linePath(ctx, view, pts) {
  ctx.beginPath();
  pts.forEach((p, k) => {
    const [x, y] = view.w2s(p[0], p[1]);
    if (k) ctx.lineTo(x, y); else ctx.moveTo(x, y);
  });
}

// A faint body outline at a position (ghost of a tree node or a rollout state).
export function drawGhostBody(ctx, view, robot, x, y, yaw, colour, alpha) {
  ctx.globalAlpha = alpha;
  ctx.beginPath();
  for (let i = 0; i < LEGS; i++) {
    const f = legFrame(robot, [x, y, yaw], i);
    const [sx, sy] = view.w2s(f.hip[0], f.hip[1]);
    if (i) ctx.lineTo(sx, sy); else ctx.moveTo(sx, sy);
  }
  ctx.closePath();
  ctx.strokeStyle = colour; ctx.lineWidth = 1.2; ctx.stroke();
  ctx.globalAlpha = 1;
}

export function hexA(hex, a) {
  const n = parseInt(hex.slice(1), 16);
  return `rgba(${(n >> 16) & 255}, ${(n >> 8) & 255}, ${n & 255}, ${a})`;
}
