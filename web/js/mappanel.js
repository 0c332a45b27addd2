// The map panel: the map list, loading, saving, import/export, the random field, the
// edit-panel summary (counts, shapes, undo/redo) and Clear. `ctx` is the application
// context of main.js; other panels are reached through it at call time.
import { api } from './api.js';
import { $, $$, toast, download } from './ui.js';
import { emptyMap, validateMap, validName, describeShape } from './mapmodel.js';
import { limitOrUndefined, missingLimitMessage } from './limits.js';

export const DEFAULT_MAP = 'hole';

export function installMapPanel(ctx) {
  const { app, view } = ctx;
  const doc = app.doc;
  const builtin = (name) => app.mapList.some((m) => m.name === name && m.builtin);

  async function refreshMapList(select) {
    try {
      app.mapList = await api.maps();
    } catch (e) { ctx.runs.showError(e); return; }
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
    sel.value = select !== undefined ? select : doc.source || '';
  }

  // `push`: the user chose another map, a change of view (a new history entry); a map
  // loaded for a history entry or a link replaces the entry.
  async function loadMap(name, { quiet = false, push = false } = {}) {
    try {
      const m = await api.map(name);
      // the random field first: a failure leaves the current map as it is
      const random = m.random ? await fetchRandom(m.random.count, m.random.seed) : null;
      doc.replace(m, name, `load ${name}`);
      app.mapOrigin = name;
      if (random) doc.setRandomPoints(m.random.count, m.random.seed, random.points || []);
      $('#map-name').value = builtin(name) ? '' : name;
      afterMapLoad(push);
      if (!quiet) toast(`Loaded ${name}${doc.undoStack.length ? ' (Ctrl+Z brings the previous map back)' : ''}.`, 'info', 2500);
      return true;
    } catch (e) {
      ctx.runs.showError(e);
      $('#map-select').value = doc.source || '';
      return false;
    }
  }

  // POST /api/maps/random with a busy indicator: a large field takes seconds to generate,
  // send and parse, so the panel says what it is doing and for how long.
  async function fetchRandom(count, seed) {
    const box = $('#random-progress');
    const t0 = performance.now();
    box.hidden = false;
    const tick = () => { box.textContent = `generating ${count.toLocaleString('en')} footholds (seed ${seed})… ${((performance.now() - t0) / 1000).toFixed(1)} s`; };
    tick();
    const timer = setInterval(tick, 200);
    $('#random-go').disabled = true;
    try {
      return await api.randomMap(count, seed);
    } finally {
      clearInterval(timer);
      box.hidden = true;
      $('#random-go').disabled = ctx.run.active;
    }
  }

  function afterMapLoad(push = false) {
    view.fit();
    ctx.runs.clearRunView();
    updateMapUi();
    ctx.url.save(push);
  }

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
    // another saved map of that name is replaced only when the user says so (saving the map
    // opened from it again asks nothing)
    if (app.mapList.some((m) => m.name === name) && app.mapOrigin !== name
      && !window.confirm(`A saved map named "${name}" exists on the server. Replace it with this map?`)) { toast(`Not saved: "${name}" is kept as it was.`, 'info'); return; }
    const problem = validateMap(doc.map);
    if (problem) { toast(`Not saved: ${problem}`, 'error'); return; }
    const body = { ...structuredClone(doc.map), name };
    const size = JSON.stringify(body).length;
    if (size > 1024 * 1024) { toast(`Not saved: the map is ${(size / 1048576).toFixed(1)} MiB, over the server's 1 MiB limit. Use regions or a random field instead of so many listed points.`, 'error'); return; }
    const version = doc.version;
    try {
      const r = await api.saveMap(name, body);
      app.mapOrigin = name;
      if (doc.version === version) {
        // the page's state and its address change together: the map is named saved and the
        // address names it in the same task, before the map list is fetched again (a link
        // copied right after the save opens this map)
        if (!app.mapList.some((m) => m.name === name)) app.mapList = [...app.mapList, { name, builtin: false, description: doc.map.description || '' }];
        doc.map.name = name;
        doc.markSaved(name);
        ctx.url.save();
      }
      await refreshMapList(doc.version === version ? name : '');
      toast(`Saved "${r.name || name}".`, 'ok');
      updateMapUi();
      ctx.url.save();
    } catch (e) {
      // the drawing stays exactly as it is
      toast(`Not saved: ${e.message}`, 'error');
    }
  }

  function exportMap() {
    const name = $('#map-name').value.trim() || doc.map.name || 'map';
    download(`${name}.json`, JSON.stringify({ ...doc.map, name }, null, 1));
  }

  async function importMap(file) {
    try {
      const text = await file.text();
      let m;
      try { m = JSON.parse(text); } catch (e) { throw new Error(`${file.name} is not valid JSON (${e.message})`); }
      if (!m || m.format !== 'hexplan.map/1') throw new Error(`${file.name}: format must be "hexplan.map/1"`);
      // a map says where it lies and where the robot starts and goes: nothing is made up
      const missing = ['bounds', 'start', 'goal'].filter((k) => !m[k] || typeof m[k] !== 'object');
      if (missing.length) throw new Error(`${file.name}: it has no ${missing.join(', ')} (a hexplan.map/1 map needs bounds, start and goal)`);
      const draft = { ...emptyMap(), ...m };
      const problem = validateMap({ ...draft, points: draft.points || [], regions: draft.regions || [], holes: draft.holes || [] });
      if (problem) throw new Error(`${file.name}: ${problem}`);
      const random = draft.random ? await fetchRandom(draft.random.count, draft.random.seed) : null;
      doc.replace(draft, null, `import ${file.name}`);
      app.mapOrigin = null;
      if (random) doc.setRandomPoints(draft.random.count, draft.random.seed, random.points || []);
      $('#map-name').value = (m.name && validName(m.name) && !builtin(m.name)) ? m.name : '';
      afterMapLoad(true);
      doc.savedVersion = -1; // imported: not saved on the server yet
      updateMapUi();
      toast(`Imported ${file.name}.`, 'ok');
    } catch (e) {
      toast(`Import failed: ${e.message}`, 'error');
    }
  }

  async function randomField() {
    const count = Number($('#random-count').value), seed = Number($('#random-seed').value);
    // the server's random-field limit (GET /api/health limits.map_max_random_count)
    const MAX_RANDOM = limitOrUndefined('map_max_random_count');
    if (MAX_RANDOM === undefined) { toast(`Random field: ${missingLimitMessage('map_max_random_count')}`, 'error'); return; }
    if (!Number.isInteger(count) || count < 0 || count > MAX_RANDOM) { toast(`Random field: count must be a whole number in [0, ${MAX_RANDOM}].`, 'error'); return; }
    if (!Number.isInteger(seed) || seed < 0) { toast('Random field: seed must be a whole number >= 0.', 'error'); return; }
    try {
      const r = await fetchRandom(count, seed);
      doc.setRandomPoints(count, seed, r.points || []);
      const problem = doc.apply(`random field ${count}`, (m) => {
        // the listed footholds are replaced; the drawn regions and holes stay (as the
        // button's tooltip says)
        m.random = { count, seed };
        m.points = [];
        m.description = `the paper's random foothold field: ${count} points, seed ${seed}`;
        if (r.bounds) m.bounds = r.bounds;
        if (r.resolution) m.resolution = r.resolution;
      });
      if (problem) toast(problem, 'error');
      updateMapUi();
      view.fit();
      ctx.url.save();
    } catch (e) { ctx.runs.showError(e); }
  }

  function clearMap() {
    if (ctx.run.active) return;
    doc.apply('clear', (m) => {
      if (!m.points.length && !m.regions.length && !m.holes.length && !m.random && !m.description) return false;
      m.points = []; m.regions = []; m.holes = []; m.description = '';
      delete m.random;
    });
    updateMapUi();
    ctx.url.save();
  }

  function updateMapUi() {
    const c = doc.counts();
    const m = doc.map;
    $('#map-stats').textContent = `${c.points} listed point${c.points === 1 ? '' : 's'}${m.random ? ` (random field ${m.random.count}, seed ${m.random.seed})` : ''}, ${c.regions} region${c.regions === 1 ? '' : 's'} (${doc.terrain().missing ? `grid points not resolved: the server did not give limits.${doc.terrain().missing}` : `${c.gridPoints} grid points at ${m.resolution} m`}), ${c.holes} hole${c.holes === 1 ? '' : 's'}`;
    $('#map-description').textContent = m.description || '';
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
        del.disabled = ctx.run.active;
        del.addEventListener('click', () => { doc.apply(`delete ${key}`, (d) => { d[key].splice(i, 1); }); updateMapUi(); view.invalidate(); });
        li.appendChild(span); li.appendChild(del);
        list.appendChild(li);
      });
    }
    $('#map-dirty').hidden = !doc.dirty;
    $('#undo').disabled = !doc.undoStack.length;
    $('#redo').disabled = !doc.redoStack.length;
    $('#undo').title = doc.undoStack.length ? `Undo ${doc.undoStack[doc.undoStack.length - 1].label} (Ctrl+Z)` : 'Nothing to undo';
    $('#redo').title = doc.redoStack.length ? `Redo ${doc.redoStack[doc.redoStack.length - 1].label} (Ctrl+Shift+Z)` : 'Nothing to redo';
    const sel = $('#map-select');
    if (doc.source && sel.value !== doc.source) sel.value = doc.source;
    if (!doc.source) sel.value = '';
    $$('#tools button').forEach((b) => b.classList.toggle('active', b.dataset.tool === ctx.editor.tool));
    view.invalidate();
  }

  // A saved map was deleted on the server: the list drops it; when it is the open map, the
  // map stays in the editor as an unsaved one and the address no longer names it.
  async function onDeleted(name) {
    app.mapList = app.mapList.filter((m) => m.name !== name);
    if (app.mapOrigin === name) app.mapOrigin = null;
    if (doc.source === name) { doc.source = null; doc.savedVersion = -1; }
    if ($('#map-name').value.trim() === name) $('#map-name').value = '';
    toast(`Deleted "${name}" from the server${doc.source ? '' : ': the map stays open, unsaved'}.`, 'info', 4000);
    updateMapUi();
    ctx.url.save();
  }

  function undo() {
    if (ctx.run.active) return;
    const label = doc.undo();
    if (label) toast(`Undid ${label}.`, 'info', 1500);
    updateMapUi();
  }
  function redo() {
    if (ctx.run.active) return;
    const label = doc.redo();
    if (label) toast(`Redid ${label}.`, 'info', 1500);
    updateMapUi();
  }

  function bind() {
    $('#map-select').addEventListener('change', (e) => { if (e.target.value) loadMap(e.target.value, { push: true }); });
    $('#save-map').addEventListener('click', saveMap);
    $('#export-map').addEventListener('click', exportMap);
    $('#import-map').addEventListener('change', (e) => { const f = e.target.files[0]; if (f) importMap(f); e.target.value = ''; });
    $('#map-name').addEventListener('input', (e) => e.target.classList.toggle('bad', e.target.value !== '' && !validName(e.target.value.trim())));
    $('#map-name').addEventListener('keydown', (e) => { if (e.key === 'Enter') saveMap(); });
    for (const b of $$('#tools button')) b.addEventListener('click', () => { ctx.editor.setTool(b.dataset.tool); updateMapUi(); });
    $('#undo').addEventListener('click', undo);
    $('#redo').addEventListener('click', redo);
    $('#clear-map').addEventListener('click', clearMap);
    $('#random-go').addEventListener('click', randomField);
    doc.onChange(() => { $('#map-dirty').hidden = !doc.dirty; });
    document.addEventListener('hexplan:map-deleted', (e) => onDeleted(e.detail));
  }

  return { refreshMapList, loadMap, saveMap, updateMapUi, undo, redo, builtin, bind };
}
