// hexplan front end: wires the map editor, the robot, the method panel, the run and its
// search view, the gait chart, playback, compare and the URL together. Each of those lives
// in its own module; this one only holds the application state and the glue.
import { api } from './api.js';
import { $, $$, toast, fmt, fmtCount, download } from './ui.js';
import { MapDoc, emptyMap, validateMap, validName, describeShape, distToSegment } from './mapmodel.js';
import { MapView } from './mapview.js';
import { Editor } from './editor.js';
import { robotFrom, nominalFeet, legFrame, standProblem, LEGS } from './geom.js';
import { RunController, NONE } from './run.js';
import { TreeView } from './treeview.js';
import { GaitChart, gaitFromStates } from './gaitchart.js';
import { Player, poseAt } from './playback.js';
import { MethodPanel } from './methodpanel.js';
import { Compare, summary } from './compare.js';
import { readUrl, writeUrl } from './urlstate.js';
import { installHook } from './hook.js';
import { installMapLayers } from './maplayers.js';

const DEFAULT_MAP = 'hole';

const app = {
  doc: new MapDoc(emptyMap()),
  broken: new Set(),
  layers: { sectors: true, polygons: true, path: true, ghosts: true, footprints: false },
  ghosts: [],          // recent rollouts: {points, node}
  followLive: true,
  hoverLeg: -1,
  mapList: [],
  selectedNode: NONE,
  errors: [],
};
window.__hexplanApp = app; // for debugging in the console only; tests use window.hexplan

// ---- views --------------------------------------------------------------------------------
const view = new MapView($('#map-canvas'), app.doc);
const gait = new GaitChart($('#gait-chart'), $('#gait-tip'));
const player = new Player(() => onFrame());
const methods = new MethodPanel({ select: $('#method-select'), help: $('#method-help'), params: $('#params'), showAll: $('#show-all-params') }, () => { updateButtons(); saveUrl(); });

const run = new RunController({
  changed: () => updateRunUi(),
  tree: () => { treeView.hl = run.highlights; treeView.invalidate(); updateTreeStats(); },
  states: (states) => onLiveStates(states),
  gait: (rows) => { if (rows) gait.set(rows.map((r) => r || ['swing', 'swing', 'swing', 'swing', 'swing', 'swing'])); else gait.clear(); },
  gaitRow: (k, legs) => gait.put(k, legs),
  phase: (p) => { if (p === 'select') { app.ghosts = []; view.invalidate(); } setPhase(p); },
  caption: (html) => { const c = $('#caption'); c.innerHTML = html || defaultCaption(); c.scrollTop = c.scrollHeight; },
  rollout: (ev, first) => addGhost(ev, first),
  finished: (r) => onFinished(r),
  error: (e) => showError(e),
  isSearch: (m) => methods.isSearch(m),
});
const treeView = new TreeView($('#tree-view'), run.tree);
app.run = run;
treeView.onSelect = (id) => selectNode(id);
treeView.onDrawn = () => updateTreeStats();

const editor = new Editor(view, app.doc, {
  message: (t, kind) => toast(t, kind),
  brush: () => Math.max(0.02, Number($('#brush').value) || 0.15),
  shapeKind: () => $('input[name=shape-kind]:checked').value,
  changed: () => { updateMapUi(); view.invalidate(); },
  canEdit: () => !run.active,
  legAt: (w) => legAt(w),
  toggleLeg: (n) => toggleLeg(n),
  hover: (w) => onMapHover(w),
});
const compare = new Compare({ methods: $('#compare-methods'), grid: $('#compare-grid'), run: $('#compare-run'), clear: $('#compare-clear') }, {
  body: (m) => runBody(m, 'run'),
  doc: app.doc,
  changed: () => view.invalidate(),
  message: (t, k) => toast(t, k),
});

installMapLayers(view, {
  comparePaths: () => compare.paths(),
  states: () => currentStates(),
  layers: app.layers,
  ghosts: () => app.ghosts,
  robot: () => currentRobot(),
  tree: run.tree,
  selectedNode: () => app.selectedNode,
  map: () => app.doc.map,
  pose: () => currentPose(),
  broken: () => currentBroken(),
  bmMin: () => methods.value('bm_min') ?? 0.05,
  setLastPose: (p) => { app.lastPose = p; },
  hoverLeg: () => app.hoverLeg,
});

// ---- state accessors ----------------------------------------------------------------------
function currentPlan() { return run.plan; }
function currentStates() {
  const p = currentPlan();
  if (p) return p.states;
  return run.states.length ? run.states.filter(Boolean) : null;
}
function currentRobot() { const p = currentPlan(); return robotFrom(p && p.robot); }
function currentBroken() {
  const p = currentPlan();
  if (p && p.broken_legs) return new Set(p.broken_legs);
  if (run.run) return new Set(run.brokenAtStart || []);
  return app.broken;
}
function currentPose() {
  const states = currentStates();
  const robot = currentRobot();
  const broken = currentBroken();
  if (states && states.length) return poseAt(states, robot, player.t, broken);
  const m = app.doc.map;
  const body = [m.start.x, m.start.y, m.start.yaw || 0];
  const contact = Array.from({ length: LEGS }, (_, i) => !broken.has(i + 1));
  return { body, feet: nominalFeet(robot, body), lift: contact.map((c) => (c ? 0 : robot.swing_clearance)), contact, fault: contact.map((c) => !c), support: contact };
}

// ---- map list, loading, saving ----------------------------------------------------------
async function refreshMapList(select) {
  try {
    app.mapList = await api.maps();
  } catch (e) { showError(e); return; }
  const sel = $('#map-select');
  sel.innerHTML = '';
  const groups = [['Built-in', app.mapList.filter((m) => m.builtin)], ['Saved', app.mapList.filter((m) => !m.builtin)]];
  for (const [label, list] of groups) {
    if (!list.length) continue;
    const g = document.createElement('optgroup'); g.label = label;
    for (const m of list) {
      const o = document.createElement('option');
      o.value = m.name; o.textContent = m.name; o.title = m.description || '';
      g.appendChild(o);
    }
    sel.appendChild(g);
  }
  const none = document.createElement('option'); none.value = ''; none.textContent = '(unsaved map)'; none.hidden = true;
  sel.appendChild(none);
  sel.value = select !== undefined ? select : app.doc.source || '';
}

async function loadMap(name, { quiet = false } = {}) {
  try {
    const m = await api.map(name);
    app.doc.replace(m, name, `load ${name}`);
    $('#map-name').value = builtin(name) ? '' : name;
    if (m.random) await expandRandom(m.random.count, m.random.seed);
    afterMapLoad();
    if (!quiet) toast(`Loaded ${name}${app.doc.undoStack.length ? ' (Ctrl+Z brings the previous map back)' : ''}.`, 'info', 2500);
    return true;
  } catch (e) {
    showError(e);
    $('#map-select').value = app.doc.source || '';
    return false;
  }
}
async function expandRandom(count, seed) {
  const r = await api.randomMap(count, seed);
  app.doc.setRandomPoints(count, seed, r.points || []);
}
function afterMapLoad() {
  view.fit();
  clearRunView();
  updateMapUi();
  saveUrl();
}
const builtin = (name) => app.mapList.some((m) => m.name === name && m.builtin);

async function saveMap() {
  const name = $('#map-name').value.trim();
  if (!validName(name)) {
    toast('Map name: 1-64 characters of A-Z a-z 0-9 _ - (for example my-field).', 'error');
    $('#map-name').classList.add('bad');
    $('#map-name').focus();
    return;
  }
  $('#map-name').classList.remove('bad');
  if (builtin(name)) { toast(`"${name}" is a built-in map: save under another name.`, 'error'); return; }
  const problem = validateMap(app.doc.map);
  if (problem) { toast(`Not saved: ${problem}`, 'error'); return; }
  const body = { ...structuredClone(app.doc.map), name };
  const size = JSON.stringify(body).length;
  if (size > 1024 * 1024) { toast(`Not saved: the map is ${(size / 1048576).toFixed(1)} MiB, over the server's 1 MiB limit. Use regions or a random field instead of so many listed points.`, 'error'); return; }
  const version = app.doc.version;
  try {
    const r = await api.saveMap(name, body);
    if (app.doc.version === version) { app.doc.map.name = name; app.doc.markSaved(name); }
    await refreshMapList(app.doc.version === version ? name : '');
    toast(`Saved "${r.name || name}".`, 'ok');
    updateMapUi();
    saveUrl();
  } catch (e) {
    // the drawing stays exactly as it is
    toast(`Not saved: ${e.message}`, 'error');
  }
}

function exportMap() {
  const name = $('#map-name').value.trim() || app.doc.map.name || 'map';
  download(`${name}.json`, JSON.stringify({ ...app.doc.map, name }, null, 1));
}
async function importMap(file) {
  try {
    const text = await file.text();
    let m;
    try { m = JSON.parse(text); } catch (e) { throw new Error(`${file.name} is not valid JSON (${e.message})`); }
    if (!m || m.format !== 'hexplan.map/1') throw new Error(`${file.name}: format must be "hexplan.map/1"`);
    const draft = { ...emptyMap(), ...m };
    const problem = validateMap({ ...draft, points: draft.points || [], regions: draft.regions || [], holes: draft.holes || [] });
    if (problem) throw new Error(`${file.name}: ${problem}`);
    app.doc.replace(draft, null, `import ${file.name}`);
    if (draft.random) await expandRandom(draft.random.count, draft.random.seed);
    $('#map-name').value = (m.name && validName(m.name) && !builtin(m.name)) ? m.name : '';
    afterMapLoad();
    app.doc.savedVersion = -1; // imported: not saved on the server yet
    updateMapUi();
    toast(`Imported ${file.name}.`, 'ok');
  } catch (e) {
    toast(`Import failed: ${e.message}`, 'error');
  }
}

async function randomField() {
  const count = Number($('#random-count').value), seed = Number($('#random-seed').value);
  if (!Number.isInteger(count) || count < 0 || count > 100000) { toast('Random field: count must be a whole number in [0, 100000].', 'error'); return; }
  if (!Number.isInteger(seed) || seed < 0) { toast('Random field: seed must be a whole number >= 0.', 'error'); return; }
  try {
    const r = await api.randomMap(count, seed);
    app.doc.setRandomPoints(count, seed, r.points || []);
    const problem = app.doc.apply(`random field ${count}`, (m) => {
      m.random = { count, seed };
      m.points = [];
      m.regions = [];
      m.holes = [];
      if (r.bounds) m.bounds = r.bounds;
      if (r.resolution) m.resolution = r.resolution;
    });
    if (problem) toast(problem, 'error');
    updateMapUi();
    view.fit();
  } catch (e) { showError(e); }
}

function updateMapUi() {
  const c = app.doc.counts();
  const m = app.doc.map;
  $('#map-stats').textContent = `${c.points} listed point${c.points === 1 ? '' : 's'}${m.random ? ` (random field ${m.random.count}, seed ${m.random.seed})` : ''}, ${c.regions} region${c.regions === 1 ? '' : 's'} (${c.gridPoints} grid points at ${m.resolution} m), ${c.holes} hole${c.holes === 1 ? '' : 's'}`;
  const list = $('#shape-list');
  list.innerHTML = '';
  for (const key of ['regions', 'holes']) {
    m[key].forEach((s, i) => {
      const li = document.createElement('li');
      const span = document.createElement('span');
      span.innerHTML = `<b class="kind-${key === 'holes' ? 'hole' : 'region'}">${key === 'holes' ? 'hole' : 'region'}</b> `;
      span.appendChild(document.createTextNode(describeShape(s)));
      const del = document.createElement('button');
      del.textContent = '✕'; del.title = 'Delete this shape';
      del.disabled = run.active;
      del.addEventListener('click', () => { app.doc.apply(`delete ${key}`, (d) => { d[key].splice(i, 1); }); updateMapUi(); view.invalidate(); });
      li.appendChild(span); li.appendChild(del);
      list.appendChild(li);
    });
  }
  $('#map-dirty').hidden = !app.doc.dirty;
  $('#undo').disabled = !app.doc.undoStack.length;
  $('#redo').disabled = !app.doc.redoStack.length;
  $('#undo').title = app.doc.undoStack.length ? `Undo ${app.doc.undoStack[app.doc.undoStack.length - 1].label} (Ctrl+Z)` : 'Nothing to undo';
  $('#redo').title = app.doc.redoStack.length ? `Redo ${app.doc.redoStack[app.doc.redoStack.length - 1].label} (Ctrl+Shift+Z)` : 'Nothing to redo';
  const sel = $('#map-select');
  if (app.doc.source && sel.value !== app.doc.source) sel.value = app.doc.source;
  if (!app.doc.source) sel.value = '';
  $$('#tools button').forEach((b) => b.classList.toggle('active', b.dataset.tool === editor.tool));
  view.invalidate();
}
app.doc.onChange(() => { $('#map-dirty').hidden = !app.doc.dirty; });

// ---- legs -------------------------------------------------------------------------------
function legAt(w) {
  const pose = app.lastPose;
  if (!pose || run.active || run.plan) return 0;
  const robot = currentRobot();
  let best = 0, bd = 0.12;
  for (let i = 0; i < LEGS; i++) {
    const f = legFrame(robot, pose.body, i);
    const d = Math.min(distToSegment(w, f.hip, f.apex), distToSegment(w, f.apex, pose.feet[i]));
    if (d < bd) { bd = d; best = i + 1; }
  }
  return best;
}
function toggleLeg(n) {
  if (run.active) { legMessage('Legs cannot change during a run: cancel it first.', 'error'); return; }
  if (app.broken.has(n)) app.broken.delete(n); else app.broken.add(n);
  if (run.plan || run.run) clearRunView();
  updateLegs();
  saveUrl();
}
function updateLegs() {
  for (const b of $$('#legs button')) {
    const n = Number(b.dataset.leg);
    b.setAttribute('aria-pressed', app.broken.has(n) ? 'true' : 'false');
    b.disabled = run.active;
  }
  const problem = standProblem(currentRobot(), app.broken, methods.value('bm_min') ?? 0.05);
  const usable = LEGS - app.broken.size;
  if (usable < 3) legMessage(`Impossible: ${problem}. The server will refuse this run.`, 'error');
  else if (problem) legMessage(problem, 'info');
  else legMessage(app.broken.size ? `Broken: ${[...app.broken].sort().map((l) => 'L' + l).join(', ')} (held up for the whole run).` : '', 'info');
  view.invalidate();
}
function legMessage(text, kind) {
  const el = $('#leg-message');
  el.textContent = text;
  el.className = 'message' + (kind === 'info' ? ' info' : '');
}

function onMapHover(w) {
  $('#coords').textContent = w ? `x ${w[0].toFixed(2)}  y ${w[1].toFixed(2)} m` : '';
  const leg = w && editor.tool === 'pan' ? legAt(w) - 1 : -1;
  if (leg !== app.hoverLeg) {
    app.hoverLeg = leg;
    view.canvas.style.cursor = leg >= 0 ? 'pointer' : editor.tool === 'pan' ? 'grab' : 'crosshair';
    view.invalidate();
  }
}

// ---- runs ---------------------------------------------------------------------------------
function runBody(method, mode) {
  const body = { map: app.doc.source && !app.doc.dirty ? app.doc.source : mapForRun(), method, seed: seedValue(), mode };
  const params = methods.requestParams(method);
  if (Object.keys(params).length) body.params = params;
  if (app.broken.size) body.broken_legs = [...app.broken].sort((a, b) => a - b);
  return body;
}
function mapForRun() {
  const m = structuredClone(app.doc.map);
  return m;
}
function seedValue() {
  const v = Number($('#seed').value);
  return Number.isInteger(v) && v >= 0 ? v : 1;
}
function preflight() {
  const seedText = $('#seed').value;
  if (!/^\d+$/.test(seedText)) { toast('Seed: a whole number >= 0.', 'error'); return false; }
  const p = methods.problem();
  if (p) { toast(p, 'error'); return false; }
  if (!(app.doc.source && !app.doc.dirty)) {
    const problem = validateMap(app.doc.map);
    if (problem) { toast(`The map is not valid: ${problem}`, 'error'); return false; }
  }
  return true;
}
async function startRun(mode) {
  if (!preflight()) return false;
  app.ghosts = [];
  app.selectedNode = NONE;
  app.followLive = app.pendingStep === undefined;
  player.clear();
  const body = runBody(methods.method, mode);
  run.brokenAtStart = body.broken_legs || [];
  const ok = await run.start(body);
  updateRunUi();
  saveUrl();
  return ok;
}
async function onRun() {
  if (run.active && run.run.mode === 'step' && run.run.status === 'paused') { await run.pauseOrResume(); return; }
  if (run.active) return;
  await startRun('run');
}
async function onStep(n) {
  if (run.busy) return;
  if (!run.active || run.run.mode !== 'step') {
    if (run.active) return;
    if (!(await startRun('step'))) return;
  }
  await run.step(n);
}
function clearRunView() {
  run.reset();
  app.ghosts = [];
  app.selectedNode = NONE;
  player.clear();
  $('#node-info').textContent = '';
  updateRunUi();
}
function showError(e) {
  const msg = e && e.message ? e.message : String(e);
  toast(msg, 'error');
  if (e && e.status === 422 && /leg/i.test(msg)) legMessage(msg, 'error');
  if (run.uiStatus === 'error') $('#metrics').textContent = `error: ${msg}`;
}

function addGhost(ev, first) {
  if (first) app.ghosts = app.ghosts.slice(-12);
  app.ghosts.push({ points: ev.points || [], advance: ev.advance, node: ev.node });
  if (app.ghosts.length > 40) app.ghosts.shift();
  view.invalidate();
}

function onLiveStates(states) {
  if (run.plan) return;
  const list = states.filter(Boolean);
  player.states = list;
  if (app.followLive) player.t = Math.max(0, list.length - 1);
  onFrame();
}

function onFinished(r) {
  const plan = r.plan;
  if (plan && plan.states) {
    gait.set(gaitFromStates(plan.states));
    player.load(plan.states);
    const pending = app.pendingStep;
    app.pendingStep = undefined;
    if (pending !== undefined) player.seek(pending);
    else if (app.followLive) player.seek(player.n);
  }
  updateRunUi();
  updateLegs();
  view.invalidate();
}

function updateRunUi() {
  const st = run.uiStatus;
  const el = $('#status');
  el.textContent = st;
  el.dataset.state = st;
  const active = run.active;
  const r = run.run;
  const stepMode = r && r.mode === 'step';
  $('#run').disabled = run.busy || (active && !(stepMode && r.status === 'paused'));
  for (const id of ['#step-1', '#step-10', '#step-100']) $(id).disabled = run.busy || (active && !stepMode) || (active && r.status === 'running');
  const pause = $('#pause');
  pause.disabled = !active || run.busy;
  pause.textContent = active && r.status === 'paused' ? 'Resume' : 'Pause';
  pause.title = active && r.status === 'paused' ? (stepMode ? 'Resume: run the stepped search to the end (P)' : 'Resume the search (P)') : 'Pause the running search (P)';
  $('#cancel').disabled = !active;
  $('#method-select').disabled = active;
  $('#seed').disabled = active;
  for (const b of $$('#legs button')) b.disabled = active;
  // progress
  const p = r && r.progress;
  const m = app.doc.map;
  const goalDist = Math.hypot(m.goal.x - m.start.x, m.goal.y - m.start.y) || 1;
  $('#progress-bar').style.width = `${p ? Math.min(100, (100 * (p.advance || 0)) / goalDist) : 0}%`;
  $('#progress-text').textContent = p
    ? `iteration ${p.iterations} · ${fmtCount(p.nodes)} nodes · ${p.steps} steps · advance ${fmt(p.advance, 2)} m · frontier ${fmt(p.frontier, 2)} m · ${fmt(p.elapsed_s, 1)} s`
    : r ? `${r.method}: starting…` : 'no run';
  $('#run-id').textContent = r ? `${r.id} · ${r.method} · ${r.mode} mode` : '';
  // metrics
  const res = (run.plan && run.plan.result) || (r && r.result);
  const metrics = $('#metrics');
  if (res) {
    metrics.innerHTML = '';
    const head = document.createElement('span');
    head.className = res.status;
    head.textContent = `${r ? r.method : ''} ${res.status}${res.reached_goal ? ' (goal reached)' : ''}`;
    metrics.appendChild(head);
    metrics.appendChild(document.createTextNode(`\n${summary(res)}\n${res.reason || ''}`));
  } else if (st === 'error' && run.error) {
    metrics.textContent = `error: ${run.error.message}`;
  } else if (!r) {
    metrics.textContent = '';
  } else {
    metrics.textContent = '';
  }
  if (!r || r.mode !== 'step') $('#caption').innerHTML = defaultCaption();
  treeView.emptyText = r && !methods.isSearch(r.method) ? `${r.method} is a gait: it does not search, so there is no tree.` : '';
  for (const b of $$('#shape-list button, #tools-panel > .row button')) if (b.id !== 'undo' && b.id !== 'redo') b.disabled = active;
  $('#map-select').disabled = active;
  $('#random-go').disabled = active;
  $('#import-map').disabled = active;
  if (active) { $('#undo').disabled = true; $('#redo').disabled = true; }
  else { $('#undo').disabled = !app.doc.undoStack.length; $('#redo').disabled = !app.doc.redoStack.length; }
  updateTreeStats();
  updatePlayback();
}

function updateTreeStats() {
  const t = run.tree;
  const lay = treeView.lay;
  const r = run.run;
  $('#tree-stats').textContent = t.count
    ? `${fmtCount(t.count)} nodes · root ${t.root}${lay ? ` · ${fmtCount(lay.nodes)} shown` : ''}${r ? ` · iteration ${r.progress ? r.progress.iterations : run.iterations}` : ''}`
    : '';
  $('#value-range').textContent = Number.isFinite(t.vmin) ? `value ${t.vmin.toFixed(2)} … ${t.vmax.toFixed(2)}` : 'value';
  $('#phase-next').disabled = !run.phasesPending;
}

function setPhase(p) {
  const labels = methods.method.startsWith('fast')
    ? { select: 'backtrack', expand: 'expand all', rollout: 'rollouts', backup: 'master branch' }
    : { select: 'select', expand: 'expand', rollout: 'rollout', backup: 'backup' };
  const order = ['select', 'expand', 'rollout', 'backup'];
  const idx = p ? order.indexOf(p) : -1;
  for (const el of $$('#phase-bar .phase')) {
    const k = order.indexOf(el.dataset.phase);
    el.textContent = labels[el.dataset.phase];
    el.classList.toggle('current', k === idx);
    el.classList.toggle('done', idx >= 0 && k < idx);
  }
  updateTreeStats();
}
function defaultCaption() {
  const r = run.run;
  if (r && r.mode === 'run' && run.active) return 'Planning to the end: the tree grows live from the event stream. The phases of each iteration (select, expand, rollout, backup) are streamed only in step mode: use <b>Step</b> to follow them.';
  if (r && !run.active && run.plan) return `Finished: ${run.plan.states.length - 1} steps committed. Click a node to see its numbers and position on the map; scrub the timeline or press <b>Space</b> to replay the plan.`;
  return methods.isSearch()
    ? 'Press <b>Step 1</b> to run one iteration of the search phase by phase; the caption explains each phase.'
    : 'This method is a gait, not a search: each step is one transition. Pick an MCTS method to see a tree.';
}

function selectNode(id) {
  app.selectedNode = id;
  const n = run.tree.node(id);
  if (!n) { $('#node-info').textContent = ''; view.invalidate(); return; }
  const t = run.tree;
  const broken = currentBroken();
  const legs = n.support.split('').map((c, i) => `L${i + 1} ${c === '1' ? 'support' : broken.has(i + 1) ? 'broken' : 'swing'}`).join(', ');
  $('#node-info').textContent =
    `node ${n.id}   parent ${n.parent ?? '—'}   depth ${n.depth}   children ${n.children}\n` +
    `visits ${n.visits}   value ${fmt(n.value, 4)}\n` +
    `step ${fmt(n.step, 3)} m   advance ${fmt(n.advance, 3)} m   body (${fmt(n.x, 3)}, ${fmt(n.y, 3)})\n` +
    `support ${n.support}: ${legs}` +
    (id === t.root ? '\nthis is the current search root' : '') +
    (t.masterBranch.includes(id) ? '\non the master branch' : '');
  view.invalidate();
}

// ---- playback -------------------------------------------------------------------------------
function onFrame() {
  updatePlayback();
  view.invalidate();
}
function updatePlayback() {
  const slider = $('#playback');
  const n = player.n;
  slider.max = String(n);
  slider.disabled = n === 0;
  if (document.activeElement !== slider || player.playing) slider.value = String(player.t);
  const k = player.step;
  const states = currentStates();
  const pose = n && states ? poseAt(states, currentRobot(), player.t, currentBroken()) : null;
  $('#step-label').textContent = n ? `step ${k} / ${n}${pose ? ` · x ${fmt(pose.body[0], 2)} m` : ''}` : 'step 0 / 0';
  $('#play').textContent = player.playing ? '▮▮' : '▶';
  $('#play').disabled = n === 0;
  $('#prev-step').disabled = n === 0;
  $('#next-step').disabled = n === 0;
  gait.setCursor(n ? k : -1);
}
gait.onPick = (k) => { app.followLive = false; player.pause(); player.seek(k); saveUrl(); };
gait.describe = (k) => {
  const s = currentStates();
  const st = s && s[k];
  return st ? `step ${fmt(st.step, 3)} m · margin ${fmt(st.margin, 3)} m · body x ${fmt(st.body[0], 2)} m` : '';
};

// ---- URL --------------------------------------------------------------------------------------
function saveUrl() {
  if (app.restoring) return;
  writeUrl({
    map: app.doc.source && !app.doc.dirty ? app.doc.source : null,
    method: methods.method, seed: seedValue(), broken: [...app.broken].sort(),
    params: methods.values, step: player.n ? player.step : null,
  });
}
async function restoreUrl() {
  const u = readUrl();
  app.restoring = true;
  try {
    if (u.method) methods.method = u.method;
    if (u.seed !== null) $('#seed').value = String(u.seed);
    if (u.params) methods.setValues(u.params);
    app.broken = new Set(u.broken || []);
    updateLegs();
    const name = u.map && app.mapList.some((m) => m.name === u.map) ? u.map : DEFAULT_MAP;
    if (u.map && name !== u.map) toast(`No map named "${u.map}": showing ${DEFAULT_MAP}.`, 'error');
    if (app.mapList.some((m) => m.name === name)) await loadMap(name, { quiet: true });
    else if (app.mapList.length) await loadMap(app.mapList[0].name, { quiet: true });
    $('#map-select').value = app.doc.source || '';
  } finally {
    app.restoring = false;
  }
  if (u.step !== null || u.run) {
    app.pendingStep = u.step !== null ? u.step : undefined;
    app.followLive = u.step === null;
    await startRun('run');
  }
}

// ---- controls ----------------------------------------------------------------------------
function bindControls() {
  $('#map-select').addEventListener('change', (e) => { if (e.target.value) loadMap(e.target.value); });
  $('#save-map').addEventListener('click', saveMap);
  $('#export-map').addEventListener('click', exportMap);
  $('#import-map').addEventListener('change', (e) => { const f = e.target.files[0]; if (f) importMap(f); e.target.value = ''; });
  $('#map-name').addEventListener('input', (e) => e.target.classList.toggle('bad', e.target.value !== '' && !validName(e.target.value.trim())));
  $('#map-name').addEventListener('keydown', (e) => { if (e.key === 'Enter') saveMap(); });
  for (const b of $$('#tools button')) b.addEventListener('click', () => { editor.setTool(b.dataset.tool); updateMapUi(); });
  $('#undo').addEventListener('click', undo);
  $('#redo').addEventListener('click', redo);
  $('#clear-map').addEventListener('click', () => {
    if (run.active) return;
    app.doc.apply('clear', (m) => { if (!m.points.length && !m.regions.length && !m.holes.length && !m.random) return false; m.points = []; m.regions = []; m.holes = []; delete m.random; });
    updateMapUi();
  });
  $('#random-go').addEventListener('click', randomField);
  for (const b of $$('#legs button')) b.addEventListener('click', () => toggleLeg(Number(b.dataset.leg)));
  $('#run').addEventListener('click', onRun);
  $('#step-1').addEventListener('click', () => onStep(1));
  $('#step-10').addEventListener('click', () => onStep(10));
  $('#step-100').addEventListener('click', () => onStep(100));
  $('#pause').addEventListener('click', () => run.pauseOrResume());
  $('#cancel').addEventListener('click', () => run.cancel());
  $('#seed').addEventListener('change', saveUrl);
  $('#phase-next').addEventListener('click', () => run.nextPhase());
  $('#tree-scope').addEventListener('change', (e) => treeView.setScope(e.target.value));
  $('#tree-fit').addEventListener('click', () => treeView.fit());
  $('#fit-view').addEventListener('click', () => view.fit());
  for (const c of $$('#layers input[data-layer]')) {
    c.checked = app.layers[c.dataset.layer];
    c.addEventListener('change', () => { app.layers[c.dataset.layer] = c.checked; view.invalidate(); });
  }
  $('#play').addEventListener('click', () => { app.followLive = false; player.toggle(); });
  $('#prev-step').addEventListener('click', () => stepPlayback(-1));
  $('#next-step').addEventListener('click', () => stepPlayback(1));
  $('#playback').addEventListener('input', (e) => { app.followLive = false; player.pause(); player.seek(Number(e.target.value)); });
  $('#playback').addEventListener('change', saveUrl);
  $('#speed').addEventListener('change', (e) => { player.speed = Number(e.target.value); });
  $('#share').addEventListener('click', share);
  $('#help-button').addEventListener('click', () => $('#help-dialog').showModal());
  for (const b of $$('.tabs button')) {
    b.addEventListener('click', () => {
      for (const o of $$('.tabs button')) o.classList.toggle('active', o === b);
      for (const body of $$('.tab-body')) body.hidden = body.dataset.tabBody !== b.dataset.tab;
    });
  }
  document.addEventListener('keydown', onKey);
  // leaving the page cancels its active run, so it does not hold one of the server's run slots
  window.addEventListener('pagehide', () => {
    if (run.active) fetch(`/api/runs/${encodeURIComponent(run.id)}`, { method: 'DELETE', keepalive: true }).catch(() => {});
  });
  window.addEventListener('beforeunload', (e) => { if (app.doc.dirty) { e.preventDefault(); e.returnValue = ''; } });
}
function stepPlayback(d) {
  app.followLive = false;
  player.pause();
  const k = player.step;
  player.seek(d < 0 ? (Math.abs(player.t - k) > 1e-6 ? Math.floor(player.t) : k - 1) : Math.floor(player.t + 1e-9) + 1);
  saveUrl();
}
function undo() {
  if (run.active) return;
  const label = app.doc.undo();
  if (label) toast(`Undid ${label}.`, 'info', 1500);
  updateMapUi();
}
function redo() {
  if (run.active) return;
  const label = app.doc.redo();
  if (label) toast(`Redid ${label}.`, 'info', 1500);
  updateMapUi();
}
async function share() {
  saveUrl();
  const url = location.href + (location.hash.includes('step=') ? '' : '');
  try { await navigator.clipboard.writeText(url); toast('Link copied: it opens this map, method, seed and step.', 'ok'); } catch { toast(url, 'info', 8000); }
}

function onKey(e) {
  const tag = (e.target.tagName || '').toLowerCase();
  const typing = tag === 'input' && !['checkbox', 'radio', 'range', 'button'].includes(e.target.type) || tag === 'select' || tag === 'textarea';
  const mod = e.ctrlKey || e.metaKey;
  if (mod && e.key.toLowerCase() === 's') { e.preventDefault(); saveMap(); return; }
  if (typing) return;
  if (mod && e.key.toLowerCase() === 'z') { e.preventDefault(); if (e.shiftKey) redo(); else undo(); return; }
  if (mod && e.key.toLowerCase() === 'y') { e.preventDefault(); redo(); return; }
  if (mod || e.altKey) return;
  const tools = { h: 'pan', a: 'point', e: 'erase', b: 'rect', o: 'polygon', t: 'start', g: 'goal' };
  const k = e.key;
  if (tools[k.toLowerCase()] && !e.shiftKey) { editor.setTool(tools[k.toLowerCase()]); updateMapUi(); return; }
  if (k === 'Escape') { if (!editor.cancelDraft() && run.active) run.cancel(); return; }
  if (k === 'Enter' && editor.draft && editor.draft.kind === 'polygon') { editor.closePolygon(); return; }
  if (k === 'f' || k === 'F') { view.fit(); return; }
  if (k === 'r' || k === 'R') { onRun(); return; }
  if (k === 'n') { onStep(1); return; }
  if (k === 'N') { onStep(10); return; }
  if (k === '.') { run.nextPhase(); return; }
  if (k === 'p' || k === 'P') { if (run.active) run.pauseOrResume(); return; }
  if (k === ' ') { e.preventDefault(); app.followLive = false; player.toggle(); return; }
  if (k === 'ArrowLeft') { e.preventDefault(); stepPlayback(-1); return; }
  if (k === 'ArrowRight') { e.preventDefault(); stepPlayback(1); return; }
  if (k === '?') { $('#help-dialog').showModal(); return; }
  if (/^[1-6]$/.test(k)) { toggleLeg(Number(k)); }
}

// ---- start ---------------------------------------------------------------------------------
async function init() {
  bindControls();
  editor.setTool('pan');
  installHook(app, { run, gait, player, treeView, methods, compare, view, doc: app.doc, editor });
  try {
    const [ms, ps] = await Promise.all([api.methods(), api.params()]);
    methods.load(ms, ps);
    compare.renderChoices(ms);
  } catch (e) {
    showError(e);
  }
  await refreshMapList();
  $('#caption').innerHTML = defaultCaption();
  await restoreUrl();
  updateLegs();
  updateRunUi();
  app.ready = true;
  document.body.dataset.ready = '1';
}
init();
