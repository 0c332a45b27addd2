// Keeps the page and its address in step (urlstate.js reads and writes the hash): a change
// of view (a run, a comparison, another map: shown.js decides) pushes a new entry, a change
// of method, seed, parameters or step rewrites the current one, and an entry the page did
// not write or is not showing (a pasted link, Back, Forward) is applied to the page: the
// map is loaded when it differs, the settings are set, the entry's comparison is shown
// again (by its runs' ids), an opened run is opened again, and a link with a step (or
// run=1) plans again and shows that step; a link to a continued run continues the run it
// names again.
import { $, toast } from './ui.js';
import { readUrl, writeUrl } from './urlstate.js';
import { DEFAULT_MAP } from './mappanel.js';

export function installUrlSync(ctx) {
  const { app, methods, player } = ctx;
  let applying = null; // the restore in progress (a second hash waits for it)
  let queued = false;

  function save(push = false) {
    if (app.restoring) return;
    // a step still to be shown (an opened link whose plan is coming) stays in the address
    let step = app.pendingStep !== undefined ? app.pendingStep : player.n ? player.step : null;
    const r = ctx.run.run;
    // the address names a plan (its step, its continuation) only with the seed it was planned with
    const planned = !(r && r.request && r.request.seed !== ctx.runs.seedValue());
    if (!planned) step = null;
    // an entry that names a plan is never overwritten by one that does not (another seed,
    // the run dropped by a change of legs or of the map): that is a new entry, so Back
    // shows the plan again
    const prev = history.state && history.state.hexplan ? history.state : null;
    if (!push && prev && prev.plan && step === null) push = true;
    const st = { ...ctx.shown.entryState(push), plan: step !== null };
    writeUrl({
      map: app.doc.source && !app.doc.dirty ? app.doc.source : null,
      method: methods.method, seed: ctx.runs.seedValue(), broken: [...app.broken].sort(),
      params: methods.values, step, continue: planned && r && r.continued ? r.continued : null,
    }, push, st);
    app.lastHash = location.hash;
    app.entryN = st.n;
  }

  // Writes the address of the run shown as it was asked for (its method, seed, parameters,
  // legs and continuation, not the panel's settings now) at the step shown: the entry Back
  // returns to from a replan. A run the page did not start (an opened comparison) has the
  // panel's settings.
  function saveRun() {
    const r = ctx.run.run;
    if (app.restoring || !r || !r.request) { save(); return; }
    const st = { ...ctx.shown.entryState(false), plan: !!player.n };
    writeUrl({
      map: app.doc.source && !app.doc.dirty ? app.doc.source : null,
      method: r.request.method, seed: r.request.seed, broken: r.request.broken.slice().sort(),
      params: r.request.params, step: player.n ? player.step : null, continue: r.continued,
    }, false, st);
    app.lastHash = location.hash;
    app.entryN = st.n;
  }

  async function restore() {
    const u = readUrl();
    const entry = history.state && history.state.hexplan ? history.state : null;
    app.restoring = true;
    let planning = false;
    try {
      if (ctx.run.active) await ctx.run.cancel();
      if (u.method) methods.method = u.method;
      $('#seed').value = String(u.seed !== null ? u.seed : 1);
      methods.setValues(u.params || {});
      app.broken = new Set(u.broken || []);
      ctx.legs.update();
      const name = u.map && app.mapList.some((m) => m.name === u.map) ? u.map : DEFAULT_MAP;
      if (u.map && name !== u.map) toast(`No map named "${u.map}": showing ${DEFAULT_MAP}.`, 'error');
      if (app.doc.source === name && !app.doc.dirty) ctx.runs.clearRunView();
      else if (app.mapList.some((m) => m.name === name)) await ctx.mapPanel.loadMap(name, { quiet: true });
      else if (app.mapList.length) await ctx.mapPanel.loadMap(app.mapList[0].name, { quiet: true });
      $('#map-select').value = app.doc.source || '';
      if (u.problem) toast(`${u.problem}: showing the map without a plan.`, 'error', 9000);
      planning = !u.problem && (u.step !== null || u.run || !!u.continue);
      app.pendingStep = u.step !== null ? u.step : undefined;
      app.followLive = u.step === null;
      ctx.runs.update();
      // the entry's comparison: kept when it is the one shown, else fetched by its runs' ids
      await ctx.shown.restoreCompare(entry);
    } finally {
      app.restoring = false;
    }
    if (entry && entry.compare) ctx.showTab('compare');
    // a run opened from the comparison: opened again (it is on the server's disk)
    let opened = false;
    if (planning && entry && entry.opened && !u.continue) {
      opened = await ctx.runs.openRun(entry.opened.id, entry.opened.method, { push: false, quiet: true });
      if (opened) ctx.showTab('search');
    }
    if (opened) { /* shown */ }
    else if (planning && u.continue) await ctx.runs.startContinued(u.continue, { step: u.step });
    else if (planning) await ctx.runs.startRun('run');
    else if (!u.problem) save();
    app.lastHash = location.hash;
    app.entryN = history.state && history.state.n;
  }

  // A hash the page did not write itself: apply it (one at a time, the latest wins).
  async function onHashChange() {
    const n = history.state && history.state.hexplan ? history.state.n : null;
    if (location.hash === app.lastHash && n === app.entryN) return;
    if (applying) { queued = true; return; }
    applying = restore();
    try { await applying; } finally { applying = null; }
    if (queued) { queued = false; onHashChange(); }
  }

  function bind() {
    window.addEventListener('hashchange', onHashChange);
    // Back/Forward between entries pushed by the page (a run, a comparison, a map)
    window.addEventListener('popstate', onHashChange);
  }

  return { save, saveRun, restore, bind, get busy() { return !!applying; } };
}
