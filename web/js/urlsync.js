// Keeps the page and its address in step (urlstate.js reads and writes the hash): every
// change of map, method, seed, legs, parameters or step rewrites the hash in place (a
// continued run, "replan from here", pushes a new entry), and a hash the page did not
// write (a pasted link, Back, Forward) is applied to the page: the map is loaded when it
// differs, the settings are set, and a link with a step (or run=1) plans again and shows
// that step; a link to a continued run continues the run it names again.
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
    const step = app.pendingStep !== undefined ? app.pendingStep : player.n ? player.step : null;
    const r = ctx.run.run;
    writeUrl({
      map: app.doc.source && !app.doc.dirty ? app.doc.source : null,
      method: methods.method, seed: ctx.runs.seedValue(), broken: [...app.broken].sort(),
      params: methods.values, step, continue: r && r.continued ? r.continued : null,
    }, push);
    app.lastHash = location.hash;
  }

  // Writes the address of the run shown as it was asked for (its method, seed, parameters,
  // legs and continuation, not the panel's settings now) at the step shown: the entry Back
  // returns to from a replan. A run the page did not start (an opened comparison) has the
  // panel's settings.
  function saveRun() {
    const r = ctx.run.run;
    if (app.restoring || !r || !r.request) { save(); return; }
    writeUrl({
      map: app.doc.source && !app.doc.dirty ? app.doc.source : null,
      method: r.request.method, seed: r.request.seed, broken: r.request.broken.slice().sort(),
      params: r.request.params, step: player.n ? player.step : null, continue: r.continued,
    });
    app.lastHash = location.hash;
  }

  async function restore() {
    const u = readUrl();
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
    } finally {
      app.restoring = false;
    }
    if (planning && u.continue) await ctx.runs.startContinued(u.continue, { step: u.step });
    else if (planning) await ctx.runs.startRun('run');
    else if (!u.problem) save();
    app.lastHash = location.hash;
  }

  // A hash the page did not write itself: apply it (one at a time, the latest wins).
  async function onHashChange() {
    if (location.hash === app.lastHash) return;
    if (applying) { queued = true; return; }
    applying = restore();
    try { await applying; } finally { applying = null; }
    if (queued) { queued = false; onHashChange(); }
  }

  function bind() {
    window.addEventListener('hashchange', onHashChange);
    // Back/Forward between entries pushed by the page (a continued run)
    window.addEventListener('popstate', onHashChange);
  }

  return { save, saveRun, restore, bind, get busy() { return !!applying; } };
}
