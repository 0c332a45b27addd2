// The legs panel: break and mend legs (buttons laid out as the legs lie in the top view,
// keys 1-6, or a click on a leg on the map), the message about what the leg set allows,
// and the map's hover (coordinates, the leg under the cursor).
import { $, $$ } from './ui.js';
import { distToSegment } from './mapmodel.js';
import { legFrame, LEGS } from './geom.js';
import { legset, legsetError } from './legsets.js';

const names = (legs, sep) => legs.map((l) => 'L' + l).join(sep);
const sorted = (set) => [...set].sort((a, b) => a - b);

// Whether legs (1-6) are neighbours in a row around the body (L6 and L1 are neighbours).
function inARow(legs) {
  const s = new Set(legs);
  return legs.some((l) => legs.every((_, k) => s.has(((l - 1 + k) % LEGS) + 1)));
}

// Where the COG lies in the polygon of `legs`, in words: never a negative "margin".
function where(m, verb) {
  const x = Math.abs(m).toFixed(3);
  if (x === '0.000') return `${verb} the COG on the edge of their polygon`;
  return m < 0 ? `${verb} the COG outside their polygon by ${x} m` : `${verb} the COG only ${x} m inside their polygon`;
}

// Why a set of broken legs cannot walk (docs/model.md §7.4), or null when it can: {set, why},
// set like "L1+L3", why a clause like "when L2 swings, L4 L5 L6 must hold the body, ...".
// `a` is the server's answer for the set (GET /api/legsets, legsets.js): the planner's
// check_stance says which leg cannot swing, which legs would hold the body, and the best
// margin they reach; this only puts it in words.
export function walkVerdict(a) {
  if (!a || a.walk.possible) return null;
  const set = names(a.broken, '+');
  const w = a.walk;
  if (w.leg === null) {
    return { set, why: `only ${a.working.length} legs work (${names(a.working, ' ')}), and while one of them swings fewer than three are left to hold the body` };
  }
  const who = `when L${w.leg} swings, ${names(w.holders, ' ')} must hold the body`;
  const need = `bm_min ${a.bm_min} m inside`;
  if (w.holders.length === 3 && inARow(w.holders) && w.margin < 0) {
    return { set, why: `${who}, and three neighbouring legs, wherever their feet stand, leave the COG outside their polygon by at least ${Math.abs(w.margin).toFixed(3)} m (it must be ${need}; docs/model.md §7.4)` };
  }
  return { set, why: `${who}, and wherever their feet stand in their workspaces (the planner's search over a grid of each) they ${where(w.margin, 'leave')} at best, where it must be ${need} (docs/model.md §7.4)` };
}

// The sentence for a set that cannot stand at the start with its legs up (docs/model.md
// §6.6, `fault_standing` 0), or null; `a` as for walkVerdict.
export function standVerdict(a) {
  if (!a || a.stand.possible) return null;
  const m = a.stand.margin === null ? -Infinity : a.stand.margin;
  return `${names(a.broken, '+')} cannot stand: with the broken legs up from the start, ${names(a.stand.usable, ' ')} at their nominal footholds ${where(m, 'leave')}, where it must be bm_min ${a.bm_min} m inside (docs/model.md §6.6). The plan will end at step 0 as stuck.`;
}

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
    const bmMin = ctx.methods.value('bm_min');  // the server's default until the user sets one
    const usable = LEGS - app.broken.size;
    const list = names(sorted(app.broken), ', ');
    // the server's answer for this set (legsets.js); undefined until it has come
    const a = bmMin !== undefined && app.broken.size ? legset(bmMin, app.broken) : null;
    if (usable === 0) message('Impossible: all six legs are broken. The server will refuse this run.', 'error');
    else if (usable < 3) message(`Impossible: only ${usable} usable leg${usable === 1 ? '' : 's'}: at least three must support the body. The server will refuse this run.`, 'error');
    else if (bmMin === undefined) message('', 'info');  // GET /api/params has not answered: no verdict yet
    else if (a === undefined && legsetError(bmMin)) message(`Broken: ${list}. What these legs allow is not known: GET /api/legsets failed (${legsetError(bmMin)}).`, 'error');
    else if (a === undefined) message(`Broken: ${list}. Asking the server what these legs allow…`, 'info');
    else {
      // legs broken at the start stand on the ground (`fault_standing` 1, the extended
      // model) or are up from the first instant (0, the paper): only then can the robot
      // fail to stand at all
      const up = ctx.methods.value('fault_standing') === 0;
      const stand = up ? standVerdict(a) : null;
      const walk = stand ? null : walkVerdict(a);
      if (stand) message(stand, 'error');
      else if (walk) message(`${walk.set} cannot walk: ${walk.why}. The robot stops where that leg first has to swing.`, 'error');
      else if (app.broken.size) message(`Broken: ${list} (${up ? 'up from the start, never lands' : 'holds the body still while it stands, never lands again once lifted'}).`, 'info');
      else message('', 'info');
    }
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
