// hexplan front end: builds the views and the run, then hands each panel its part of the
// page. The panels (mappanel, legpanel, runpanel, searchpanel, playbackpanel, urlsync)
// reach each other through `ctx` at call time; this module holds the application state,
// what is drawn where (the current plan, robot, legs and pose), the keyboard and start-up.
// What the page shows now (the map the results belong to, the run, the comparison, the
// selection, the history entry) has one owner, shown.js: every change of map, run or
// method goes through it.
import { api } from './api.js';
import { $, $$, toast } from './ui.js';
import { MapDoc, emptyMap } from './mapmodel.js';
import { MapView } from './mapview.js';
import { Editor } from './editor.js';
import { robotFrom, nominalFeet, LEGS } from './geom.js';
import { RunController, NONE } from './run.js';
import { TreeView } from './treeview.js';
import { GaitChart } from './gaitchart.js';
import { Player, poseAt } from './playback.js';
import { MethodPanel } from './methodpanel.js';
import { Compare } from './compare.js';
import { installHook } from './hook.js';
import { installMapLayers } from './maplayers.js';
import { installMapPanel } from './mappanel.js';
import { installLegPanel } from './legpanel.js';
import { installRunPanel } from './runpanel.js';
import { installSearchPanel } from './searchpanel.js';
import { installPlaybackPanel } from './playbackpanel.js';
import { installUrlSync } from './urlsync.js';
import { installShown } from './shown.js';
import { installGlossary } from './glossary.js';
import { loadLimits, missingLimitMessage, hasLimit, limit } from './limits.js';
import { loadLegsets, onLegsets } from './legsets.js';

const app = {
  doc: new MapDoc(emptyMap()),
  broken: new Set(),
  layers: { sectors: true, polygons: true, path: true, ghosts: true, footprints: false },
  ghosts: [],          // recent rollouts: {points, node}
  followLive: true,
  hoverLeg: -1,
  mapList: [],
  selectedNode: NONE,
  nodeState: null,     // GET /api/runs/{id}/nodes/{n} of the clicked node
  errors: [],
};
window.__hexplanApp = app; // for debugging in the console only; tests use window.hexplan

const ctx = { app };
const view = new MapView($('#map-canvas'), app.doc);
const gait = new GaitChart($('#gait-chart'), $('#gait-tip'));
const player = new Player(() => ctx.playback.onFrame());
const methods = new MethodPanel({ select: $('#method-select'), help: $('#method-help'), params: $('#params'), showAll: $('#show-all-params') },
  () => { ctx.runs.update(); ctx.legs.update(); ctx.search.setPhase(null); ctx.url.save(); });

const run = new RunController({
  changed: () => ctx.runs.update(),
  begun: () => ctx.shown.runBegun(),
  tree: () => { treeView.hl = run.highlights; treeView.invalidateData(); ctx.search.updateTreeStats(); },
  states: (states) => ctx.runs.onLiveStates(states),
  gait: (rows) => { if (rows) gait.set(rows); else gait.clear(); },
  gaitRow: (k, legs) => gait.put(k, legs),
  phase: (p) => { if (p === 'select') { app.ghosts = []; view.invalidate(); } ctx.search.setPhase(p); },
  caption: (html) => ctx.search.setCaption(html),
  teach: () => ctx.search.renderTeach(),
  rollout: (ev, first) => ctx.runs.addGhost(ev, first),
  finished: (r) => ctx.runs.onFinished(r),
  error: (e) => ctx.runs.showError(e),
  isSearch: (m) => methods.isSearch(m),
  paramDefault: (name) => { const p = methods.params.find((q) => q.name === name); return p ? p.default : undefined; },
});
const treeView = new TreeView($('#tree-view'), run.tree);
app.run = run;

const editor = new Editor(view, app.doc, {
  message: (t, kind) => ctx.toast(t, kind),
  brush: () => Math.max(0.02, Number($('#brush').value) || 0.15),
  shapeKind: () => $('input[name=shape-kind]:checked').value,
  changed: () => { ctx.mapPanel.updateMapUi(); view.invalidate(); },
  canEdit: () => !run.active,
  legAt: (w) => ctx.legs.legAt(w),
  toggleLeg: (n) => ctx.legs.toggleLeg(n),
  hover: (w) => ctx.legs.onMapHover(w),
});
const compare = new Compare({ methods: $('#compare-methods'), grid: $('#compare-grid'), run: $('#compare-run'), clear: $('#compare-clear') }, {
  body: (m) => ctx.runs.runBody(m, 'run'),
  doc: app.doc,
  changed: () => view.invalidate(),
  message: (t, k) => ctx.toast(t, k),
  open: (id, method) => { showTab('search'); ctx.runs.openRun(id, method); },
  began: () => ctx.shown.compareBegun(),
  committed: (push) => ctx.url.save(push),
});

// ---- what is drawn: the current plan, robot, legs and pose ----------------------------
// Only a run of the map shown now is drawn (shown.js stamps each run with its map).
function currentPlan() { return ctx.shown.current() ? run.plan : null; }
function currentStates() {
  if (!ctx.shown.current()) return null;
  const p = currentPlan();
  if (p) return p.states;
  return run.states.length ? run.states.filter(Boolean) : null;
}
function currentRobot() { const p = currentPlan(); return robotFrom(p && p.robot); }
function currentBroken() {
  const p = currentPlan();
  if (p && p.broken_legs) {
    // legs broken at the start, and those broken mid-walk (plan.faults) once they are up
    // after their fault step (before that they still carry load, docs/model.md §7.3)
    const out = new Set(p.broken_legs);
    const k = player.step, st = p.states[Math.min(k, p.states.length - 1)];
    for (const f of p.faults || []) if (f.step <= k && st && !st.contact[f.leg - 1]) out.add(f.leg);
    return out;
  }
  if (run.run) return new Set(run.brokenAtStart || []);
  return app.broken;
}
// The planner's gait rows and swing profile for the states shown (docs/api.md): what the
// playback animates the legs by.
function currentMotion() {
  const p = currentPlan();
  if (p) return { gait: p.gait, swing: p.swing_profile };
  return { gait: run.gaitRows, swing: run.swingProfile };
}
function currentPose() {
  const states = currentStates();
  const robot = currentRobot();
  const broken = currentBroken();
  if (states && states.length) return poseAt(states, robot, player.t, broken, currentMotion());
  const m = app.doc.map;
  const body = [m.start.x, m.start.y, m.start.yaw || 0];
  const contact = Array.from({ length: LEGS }, (_, i) => !broken.has(i + 1));
  return { body, feet: nominalFeet(robot, body), lift: contact.map((c) => (c ? 0 : robot.swing_clearance)), contact, fault: contact.map((c) => !c), support: contact };
}

Object.assign(ctx, { view, gait, player, methods, run, treeView, editor, compare, currentStates, currentMotion, currentRobot, currentBroken, currentPose });
ctx.toast = toast;
ctx.mapPanel = installMapPanel(ctx);
ctx.legs = installLegPanel(ctx);
ctx.runs = installRunPanel(ctx);
ctx.search = installSearchPanel(ctx);
ctx.playback = installPlaybackPanel(ctx);
ctx.url = installUrlSync(ctx);
// an answer about sets of broken legs came (another bm_min, legsets.js): say it
onLegsets(() => { ctx.legs.update(); ctx.playback.update(); });
ctx.shown = installShown(ctx);
ctx.showTab = showTab;
app.doc.onChange((reason) => ctx.shown.mapChanged(reason));

installMapLayers(view, {
  comparePaths: () => (ctx.shown.compareCurrent() ? compare.paths() : []),
  states: () => currentStates(),
  layers: app.layers,
  ghosts: () => app.ghosts,
  robot: () => currentRobot(),
  tree: run.tree,
  selectedNode: () => app.selectedNode,
  nodeState: () => app.nodeState,
  map: () => app.doc.map,
  pose: () => currentPose(),
  broken: () => currentBroken(),
  bmMin: () => methods.value('bm_min'),  // undefined until GET /api/params has answered
  setLastPose: (p) => { app.lastPose = p; },
  hoverLeg: () => app.hoverLeg,
});

// ---- page-wide controls ---------------------------------------------------------------
function showTab(name) {
  for (const o of $$('.tabs button')) o.classList.toggle('active', o.dataset.tab === name);
  for (const body of $$('.tab-body')) body.hidden = body.dataset.tabBody !== name;
}

function bindControls() {
  ctx.mapPanel.bind();
  ctx.legs.bind();
  ctx.runs.bind();
  ctx.search.bind();
  ctx.playback.bind();
  ctx.url.bind();
  $('#seed').addEventListener('change', () => ctx.url.save());
  $('#fit-view').addEventListener('click', () => view.fit());
  for (const c of $$('#layers input[data-layer]')) {
    c.checked = app.layers[c.dataset.layer];
    c.addEventListener('change', () => { app.layers[c.dataset.layer] = c.checked; view.invalidate(); });
  }
  $('#share').addEventListener('click', share);
  $('#help-button').addEventListener('click', () => $('#help-dialog').showModal());
  installGlossary();
  for (const b of $$('.tabs button')) b.addEventListener('click', () => showTab(b.dataset.tab));
  document.addEventListener('keydown', onKey);
  // leaving the page cancels its active run, so it does not hold one of the server's run slots
  window.addEventListener('pagehide', () => {
    if (run.active) fetch(`/api/runs/${encodeURIComponent(run.id)}`, { method: 'DELETE', keepalive: true }).catch(() => {});
  });
  window.addEventListener('beforeunload', (e) => { if (app.doc.dirty) { e.preventDefault(); e.returnValue = ''; } });
}

async function share() {
  ctx.url.save();
  const url = location.href;
  try { await navigator.clipboard.writeText(url); toast('Link copied: it opens this map, method, seed and step.', 'ok'); } catch { toast(url, 'info', 8000); }
}

function onKey(e) {
  const tag = (e.target.tagName || '').toLowerCase();
  const typing = tag === 'input' && !['checkbox', 'radio', 'range', 'button'].includes(e.target.type) || tag === 'select' || tag === 'textarea';
  const mod = e.ctrlKey || e.metaKey;
  if (mod && e.key.toLowerCase() === 's') { e.preventDefault(); ctx.mapPanel.saveMap(); return; }
  if (typing) return;
  // a dialog (help, glossary) takes the keys while it is open: Esc closes it and nothing
  // else (never the run), letters do not switch tools behind it
  if (document.querySelector('dialog[open]')) return;
  if (mod && e.key.toLowerCase() === 'z') { e.preventDefault(); if (e.shiftKey) ctx.mapPanel.redo(); else ctx.mapPanel.undo(); return; }
  if (mod && e.key.toLowerCase() === 'y') { e.preventDefault(); ctx.mapPanel.redo(); return; }
  if (mod || e.altKey) return;
  const tools = { h: 'pan', a: 'point', e: 'erase', b: 'rect', o: 'polygon', t: 'start', g: 'goal' };
  const k = e.key;
  if (tools[k.toLowerCase()] && !e.shiftKey) { editor.setTool(tools[k.toLowerCase()]); ctx.mapPanel.updateMapUi(); return; }
  if (k === 'Escape') { if (!editor.cancelDraft() && run.active) run.cancel(); return; }
  if (k === 'Enter' && editor.draft && editor.draft.kind === 'polygon') { editor.closePolygon(); return; }
  if (k === 'f' || k === 'F') { view.fit(); return; }
  if (k === 'r' || k === 'R') { ctx.runs.onRun(); return; }
  if (k === 'n') { ctx.runs.onStep(1); return; }
  if (k === 'N') { ctx.runs.onStep(10); return; }
  if (k === '.') { run.nextPhase(); return; }
  if (k === 'p' || k === 'P') { if (run.active) run.pauseOrResume(); return; }
  if (k === ' ') { e.preventDefault(); ctx.playback.toggle(); return; }
  if (k === 'ArrowLeft') { e.preventDefault(); ctx.playback.step(-1); return; }
  if (k === 'ArrowRight') { e.preventDefault(); ctx.playback.step(1); return; }
  if (k === '?') { $('#help-dialog').showModal(); return; }
  if (/^[1-6]$/.test(k)) { ctx.legs.toggleLeg(Number(k)); }
}

// ---- start ------------------------------------------------------------------------------
async function init() {
  bindControls();
  editor.setTool('pan');
  installHook(app, { run, gait, player, treeView, methods, compare, view, doc: app.doc, editor, url: ctx.url, currentBroken });
  try {
    const [ms, ps, health] = await Promise.all([api.methods(), api.params(), api.health()]);
    // the server's limits (compare's run slots, the time cap, parameter caps): from the
    // server, never copied into the page; a missing one is said, not guessed (limits.js)
    const missing = loadLimits(health);
    if (missing.length) { console.error(missingLimitMessage(missing)); toast(missingLimitMessage(missing), 'error', 15000); }
    if (hasLimit('map_max_random_count')) $('#random-count').max = String(limit('map_max_random_count'));
    ctx.mapPanel.updateMapUi();  // the map's checks and counts read the map format's limits
    methods.load(ms, ps);
    compare.renderChoices(ms);
    // what each set of broken legs allows at the default bm_min (GET /api/legsets): the
    // legs panel and the replan menu look it up as the legs change
    if (methods.value('bm_min') !== undefined) await loadLegsets(methods.value('bm_min'));
  } catch (e) {
    ctx.runs.showError(e);
  }
  await ctx.mapPanel.refreshMapList();
  ctx.search.setCaption('');
  await ctx.url.restore();
  ctx.legs.update();
  ctx.runs.update();
  app.ready = true;
  document.body.dataset.ready = '1';
}
init();
