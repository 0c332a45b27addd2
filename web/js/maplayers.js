// The overlay layers of the map, drawn in this order over the terrain: compare paths, the
// plan's body path and footprints, ghost rollouts, the clicked tree node, the start and goal,
// and the robot with its sectors and support polygons. `app` gives read access to the application state.
import { nominalFeet, legFrame, LEGS } from './geom.js';
import { drawRobot, drawGhostBody, linePath, LEG_COLOURS } from './robotdraw.js';
import { fmt } from './ui.js';
import { NONE } from './tree.js';

// How long a stepped rollout takes to draw itself on the map (ms).
export const GHOST_GROW_MS = 700;

// The rollout the map highlights: of the latest group (one iteration's rollouts: Fast-MCTS
// rolls out every new child), the farthest, the first of equals, as the caption and the
// teaching table name it (caption.js fastChoice); -1 when there is none.
export function highlightedGhost(ghosts) {
  if (!ghosts.length) return -1;
  const group = ghosts[ghosts.length - 1].group;
  let hi = -1;
  ghosts.forEach((g, i) => { if (g.group === group && (hi < 0 || g.advance > ghosts[hi].advance)) hi = i; });
  return hi;
}

export function installMapLayers(view, app) {
  view.addLayer((ctx, v) => {
    // compare paths
    for (const p of app.comparePaths()) {
      linePath(ctx, v, p.points);
      ctx.strokeStyle = p.colour; ctx.lineWidth = 2; ctx.globalAlpha = 0.8; ctx.stroke(); ctx.globalAlpha = 1;
    }
  });
  view.addLayer((ctx, v) => {
    const states = app.states();
    if (!states || !states.length) return;
    if (app.layers.footprints) {
      for (let k = 0; k < states.length; k++) {
        const s = states[k];
        for (let i = 0; i < LEGS; i++) {
          if (!s.contact[i]) continue;
          const [x, y] = v.w2s(s.feet[i][0], s.feet[i][1]);
          ctx.beginPath(); ctx.arc(x, y, 2.5, 0, Math.PI * 2);
          ctx.strokeStyle = LEG_COLOURS[i]; ctx.globalAlpha = 0.6; ctx.lineWidth = 1; ctx.stroke();
        }
      }
      ctx.globalAlpha = 1;
    }
    if (app.layers.path) {
      linePath(ctx, v, states.map((s) => s.body));
      ctx.strokeStyle = '#37474f'; ctx.lineWidth = 1.5; ctx.stroke();
      for (const s of states) {
        const [x, y] = v.w2s(s.body[0], s.body[1]);
        ctx.fillStyle = '#37474f'; ctx.fillRect(x - 1.5, y - 1.5, 3, 3);
      }
    }
  });
  view.addLayer((ctx, v) => {
    if (!app.layers.ghosts || !app.ghosts().length) return;
    const robot = app.robot();
    let growing = false;
    const gs = app.ghosts(), hi = highlightedGhost(gs);
    const groupSize = hi >= 0 ? gs.filter((g) => g.group === gs[hi].group).length : 0;
    // the highlighted one last, on top of the others
    const order = gs.map((g, i) => i).filter((i) => i !== hi).concat(hi >= 0 ? [hi] : []);
    order.forEach((gi) => {
      let g = gs[gi];
      const fresh = gi === hi;
      const alpha = fresh ? 0.9 : 0.25;
      // a stepped rollout is drawn as it happens: its states appear one by one over
      // GHOST_GROW_MS (g.t0 set), the others at once
      let pts = g.points;
      if (g.t0 !== undefined) {
        const k = Math.min(pts.length, 1 + Math.floor(((performance.now() - g.t0) / GHOST_GROW_MS) * pts.length));
        if (k < pts.length) { pts = pts.slice(0, k); growing = true; }
      }
      g = { ...g, points: pts };
      linePath(ctx, v, g.points);
      ctx.strokeStyle = '#7b1fa2'; ctx.globalAlpha = alpha; ctx.lineWidth = fresh ? 2 : 1; ctx.setLineDash([4, 3]); ctx.stroke(); ctx.setLineDash([]);
      ctx.globalAlpha = 1;
      if (fresh && g.points.length) {
        g.points.forEach((p, k) => { if (k) drawGhostBody(ctx, v, robot, p[0], p[1], 0, '#7b1fa2', 0.35); });
        const e = g.points[g.points.length - 1];
        const [x, y] = v.w2s(e[0], e[1]);
        ctx.fillStyle = '#7b1fa2'; ctx.font = '10px "DejaVu Sans", sans-serif';
        // the label above the path line, on a white halo, so no line crosses its figures
        if (!growing) {
          const text = groupSize > 1 ? `farthest rollout (node ${g.node}): ${fmt(g.advance, 3)} m` : `rollout end (node ${g.node}): ${fmt(g.advance, 3)} m`;
          ctx.textBaseline = 'bottom'; ctx.textAlign = 'left';
          ctx.lineWidth = 3; ctx.strokeStyle = 'rgba(255,255,255,0.92)'; ctx.lineJoin = 'round';
          ctx.strokeText(text, x + 6, y - 9);
          ctx.fillText(text, x + 6, y - 9);
        }
      }
    });
    if (growing) requestAnimationFrame(() => v.invalidate());
  });
  view.addLayer((ctx, v) => {
    // the clicked tree node: its body position, and its ancestors' positions
    const id = app.selectedNode();
    if (id === NONE || !app.tree.has(id)) return;
    const path = app.tree.pathFromRoot(id).filter((a) => app.tree.has(a));
    linePath(ctx, v, path.map((a) => [app.tree.x[a], app.tree.y[a]]));
    ctx.strokeStyle = 'rgba(173,20,87,0.85)'; ctx.lineWidth = 2; ctx.stroke();
    const robot = app.robot();
    const st = app.nodeState();
    if (st && st.id === id) {
      // the server's state of the node: the whole robot as it stands there
      const pose = {
        body: st.body, feet: st.feet, contact: st.contact, fault: st.fault, support: st.support || st.contact,
        lift: st.contact.map((c) => (c ? 0 : robot.swing_clearance)),
      };
      drawRobot(ctx, v, pose, { robot, broken: app.broken(), bmMin: app.bmMin(), sectors: false, polygons: true, alpha: 0.85, hoverLeg: -1, label: `node ${id} · SM ${st.margin.toFixed(3)} m` });
      return;
    }
    drawGhostBody(ctx, v, robot, app.tree.x[id], app.tree.y[id], 0, '#ad1457', 0.9);
    const sup = app.tree.node(id).support;
    for (let i = 0; i < LEGS; i++) {
      const f = legFrame(robot, [app.tree.x[id], app.tree.y[id], 0], i);
      const [x, y] = v.w2s(f.apex[0], f.apex[1]);
      ctx.beginPath(); ctx.arc(x, y, 4, 0, Math.PI * 2);
      ctx.fillStyle = sup[i] === '1' ? '#f2c200' : '#1b1b1b'; ctx.fill();
      ctx.strokeStyle = '#ad1457'; ctx.lineWidth = 1; ctx.stroke();
    }
  });
  view.addLayer((ctx, v) => {
    const m = app.map();
    const robot = app.robot();
    // start pad and the markers
    for (const f of nominalFeet(robot, [m.start.x, m.start.y, m.start.yaw || 0])) {
      const [x, y] = v.w2s(f[0], f[1]);
      ctx.beginPath(); ctx.arc(x, y, 4, 0, Math.PI * 2); ctx.strokeStyle = 'rgba(80,80,80,0.5)'; ctx.lineWidth = 1; ctx.stroke();
    }
    const [sx, sy] = v.w2s(m.start.x, m.start.y);
    ctx.strokeStyle = '#1565c0'; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.arc(sx, sy, 8, 0, Math.PI * 2); ctx.stroke();
    ctx.fillStyle = '#1565c0'; ctx.font = 'bold 10px "DejaVu Sans", sans-serif'; ctx.fillText('start', sx - 12, sy + Math.max(20, 1.25 * v.scale));
    const [gx, gy] = v.w2s(m.goal.x, m.goal.y);
    ctx.strokeStyle = '#2e7d32'; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(gx, gy); ctx.lineTo(gx, gy - 22); ctx.stroke();
    ctx.fillStyle = '#2e7d32'; ctx.beginPath(); ctx.moveTo(gx, gy - 22); ctx.lineTo(gx + 13, gy - 17); ctx.lineTo(gx, gy - 12); ctx.fill();
    ctx.beginPath(); ctx.arc(gx, gy, 3, 0, Math.PI * 2); ctx.fill();
    ctx.fillText('goal', gx - 10, gy + 14);
    // the robot
    const pose = app.pose();
    drawRobot(ctx, v, pose, {
      robot, broken: app.broken(), bmMin: app.bmMin(),
      sectors: app.layers.sectors, polygons: app.layers.polygons, hoverLeg: app.hoverLeg(),
      label: pose.margin !== undefined && Number.isFinite(pose.margin) ? `SM ${pose.margin.toFixed(3)} m` : '',
    });
    app.setLastPose(pose);
  });
}
