// Keeps the page and its address in step (urlstate.js reads and writes the hash): every
// change of map, method, seed, legs, parameters or step rewrites the hash in place, and a
// hash the page did not write (a pasted link, Back, Forward) is applied to the page:
// the map is loaded when it differs, the settings are set, and a link with a step (or
// run=1) plans again and shows that step.
import { $, toast } from './ui.js';
import { readUrl, writeUrl } from './urlstate.js';
import { DEFAULT_MAP } from './mappanel.js';

export function installUrlSync(ctx) {
  const { app, methods, player } = ctx;
  let applying = null; // the restore in progress (a second hash waits for it)
  let queued = false;

  function save() {
    if (app.restoring) return;
    // a step still to be shown (an opened link whose plan is coming) stays in the address
    const step = app.pendingStep !== undefined ? app.pendingStep : player.n ? player.step : null;
    writeUrl({
      map: app.doc.source && !app.doc.dirty ? app.doc.source : null,
      method: methods.method, seed: ctx.runs.seedValue(), broken: [...app.broken].sort(),
      params: methods.values, step,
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
      planning = u.step !== null || u.run;
      app.pendingStep = u.step !== null ? u.step : undefined;
      app.followLive = u.step === null;
      ctx.runs.update();
    } finally {
      app.restoring = false;
    }
    if (planning) await ctx.runs.startRun('run');
    else save();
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
  }

  return { save, restore, bind, get busy() { return !!applying; } };
}
