// The legs panel: break and mend legs (buttons laid out as the legs lie in the top view,
// keys 1-6, or a click on a leg on the map), the message about what the leg set allows,
// and the map's hover (coordinates, the leg under the cursor).
import { $, $$ } from './ui.js';
import { distToSegment } from './mapmodel.js';
import { legFrame, standProblem, LEGS } from './geom.js';

export function installLegPanel(ctx) {
  const { app, view } = ctx;

  // The leg (1-6) whose drawing passes within 12 cm of world point w, or 0.
  function legAt(w) {
    const pose = app.lastPose;
    if (!pose || ctx.run.active || ctx.run.plan) return 0;
    const robot = ctx.currentRobot();
    let best = 0, bd = 0.12;
    for (let i = 0; i < LEGS; i++) {
      const f = legFrame(robot, pose.body, i);
      const d = Math.min(distToSegment(w, f.hip, f.apex), distToSegment(w, f.apex, pose.feet[i]));
      if (d < bd) { bd = d; best = i + 1; }
    }
    return best;
  }

  function toggleLeg(n) {
    if (ctx.run.active) { message('Legs cannot change during a run: cancel it first.', 'error'); return; }
    if (app.broken.has(n)) app.broken.delete(n); else app.broken.add(n);
    // the shown run was planned with the other legs: it goes, and that is a change of view
    // (a new history entry: Back shows the run again)
    const dropped = ctx.shown.legsChanged();
    update();
    ctx.url.save(dropped);
  }

  function update() {
    for (const b of $$('#legs button')) {
      const n = Number(b.dataset.leg);
      b.setAttribute('aria-pressed', app.broken.has(n) ? 'true' : 'false');
      b.disabled = ctx.run.active;
    }
    const problem = standProblem(ctx.currentRobot(), app.broken, ctx.methods.value('bm_min') ?? 0.05);
    const usable = LEGS - app.broken.size;
    if (usable < 3) message(`Impossible: ${problem}. The server will refuse this run.`, 'error');
    else if (problem) message(problem, 'info');
    else message(app.broken.size ? `Broken: ${[...app.broken].sort().map((l) => 'L' + l).join(', ')} (holds the body still while it stands, never lands again once lifted).` : '', 'info');
    view.invalidate();
  }

  function message(text, kind) {
    const el = $('#leg-message');
    el.textContent = text;
    el.className = 'message' + (kind === 'info' ? ' info' : '');
  }

  function onMapHover(w) {
    $('#coords').textContent = w ? `x ${w[0].toFixed(2)}  y ${w[1].toFixed(2)} m` : '';
    const leg = w && ctx.editor.tool === 'pan' ? legAt(w) - 1 : -1;
    if (leg !== app.hoverLeg) {
      app.hoverLeg = leg;
      view.canvas.style.cursor = leg >= 0 ? 'pointer' : ctx.editor.tool === 'pan' ? 'grab' : 'crosshair';
      view.invalidate();
    }
  }

  function bind() {
    for (const b of $$('#legs button')) b.addEventListener('click', () => toggleLeg(Number(b.dataset.leg)));
  }

  return { legAt, toggleLeg, update, message, onMapHover, bind };
}
