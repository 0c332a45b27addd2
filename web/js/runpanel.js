// The run panel: Run / Step / Pause / Cancel, the run box (status, progress, metrics), the
// exports of a finished run (plan JSON, server-rendered pictures), and what the run's
// events do to the rest of the page (ghost rollouts, live states, the finished plan).
import { isFast } from './methodkind.js';
import { api } from './api.js';
import { $, $$, toast, fmt, fmtCount, download, downloadBlob, setText, setDisabled } from './ui.js';
import { validateMap } from './mapmodel.js';
import { NONE } from './tree.js';
import { summary } from './compare.js';
import { plural } from './shown.js';
import { limitOrUndefined } from './limits.js';

export function installRunPanel(ctx) {
  const { app, view, run, player, methods, gait } = ctx;

  function seedValue() {
    const v = Number($('#seed').value);
    return Number.isInteger(v) && v >= 0 ? v : 1;
  }
  // The POST /api/runs body for a method with the page's map, seed, parameters and legs.
  function runBody(method, mode) {
    const body = { map: app.doc.source && !app.doc.dirty ? app.doc.source : structuredClone(app.doc.map), method, seed: seedValue(), mode };
    const params = methods.requestParams(method);
    if (Object.keys(params).length) body.params = params;
    if (app.broken.size) body.broken_legs = [...app.broken].sort((a, b) => a - b);
    return body;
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

  // `push`: a run the user starts is a new history entry (Back shows the view before it); a
  // run planned again for an entry (urlsync.restore) replaces it.
  async function startRun(mode, { push = false } = {}) {
    if (!preflight()) return false;
    app.ghosts = [];
    app.selectedNode = NONE;
    app.followLive = app.pendingStep === undefined;
    player.clear();
    ctx.search.clearNode();
    const body = runBody(methods.method, mode);
    run.brokenAtStart = body.broken_legs || [];
    const ok = await run.start(body);
    updateRunUi();
    ctx.url.save(push);
    return ok;
  }
  async function onRun() {
    if (run.busy) return;
    if (run.active && run.run.mode === 'step' && run.run.status === 'paused') { await run.pauseOrResume(); return; }
    if (run.active) return;
    await startRun('run', { push: true });
  }
  async function onStep(n) {
    if (run.busy) return;
    if (!run.active || run.run.mode !== 'step') {
      if (run.active) return;
      // an ended run cannot advance: say so, and start a new step-mode run from the start
      if (run.run && !run.active) {
        const how = run.run.result ? run.run.result.status : run.run.status;
        toast(`The last run has ended (${how}): Step starts a new step-mode run from the start.`, 'info', 5000);
      }
      if (!(await startRun('step', { push: true }))) return;
    }
    await run.step(n);
  }

  // "Break & replan from here": leg breaks at step k of the ended run's plan; a new run
  // continues that plan from state k with the page's method, seed and parameters as they
  // are now (POST /api/runs continue). It is a new history entry: Back shows the run it
  // continues. A refused replan shows the old run again.
  async function replanFrom(k, leg) {
    if (run.busy || run.active || !run.plan || !run.run) return false;
    const from = run.run;
    ctx.url.saveRun();  // the entry Back returns to: the old run at step k
    const ok = await startContinued({ run: from.id, step: k, faults: [{ leg, step: k }] }, { push: true, brokenAtStart: run.plan.broken_legs || [] });
    if (!ok && run.error && run.error.status !== 404) {
      const err = run.error;
      app.pendingStep = k;
      if (await run.open(from.id, from.method, { continued: from.continued, request: from.request })) run.error = err;
      updateRunUi();
      ctx.url.save();
    }
    return ok;
  }

  // Continues state c.step of ended run c.run with the faults c.faults (each {leg, step}),
  // with the page's method, seed and parameters (sent always, so the server uses these and
  // not the old run's). `step`: the step to show once the plan is in (default c.step);
  // `push`: the URL becomes a new history entry. Returns true when the run was created.
  async function startContinued(c, { push = false, step, brokenAtStart = [] } = {}) {
    if (!/^\d+$/.test($('#seed').value)) { toast('Seed: a whole number >= 0.', 'error'); return false; }
    const p = methods.problem();
    if (p) { toast(p, 'error'); return false; }
    const body = {
      continue: { run: c.run, step: c.step }, faults: c.faults, method: methods.method, seed: seedValue(), mode: 'run',
      params: methods.requestParams(methods.method),
    };
    app.ghosts = [];
    app.selectedNode = NONE;
    app.pendingStep = step !== undefined && step !== null ? step : c.step;  // shown once the new plan is in
    app.followLive = false;
    player.clear();
    ctx.search.clearNode();
    run.brokenAtStart = brokenAtStart;
    const ok = await run.start(body);
    if (!ok) {
      app.pendingStep = undefined;
      if (run.error && run.error.status === 404) {
        // the continued run is gone (the server keeps the newest ended runs on disk)
        const kept = limitOrUndefined('max_saved_runs');
        const keeps = kept === undefined ? 'it keeps only the newest ended runs; how many, it did not say: limits.max_saved_runs' : `it keeps the newest ${kept} ended runs`;
        const msg = `Run ${c.run} is not on the server any more (${keeps}), so its continuation from step ${c.step} cannot be shown. Run plans this map from the start.`;
        run.error = { status: 404, code: run.error.code, message: msg };
        showError(run.error);
      }
    }
    updateRunUi();
    if (ok) ctx.url.save(push);
    return ok;
  }

  function clearRunView() {
    run.reset();
    app.ghosts = [];
    app.selectedNode = NONE;
    player.clear();
    ctx.search.clearNode();
    updateRunUi();
  }

  function showError(e) {
    const msg = e && e.message ? e.message : String(e);
    toast(msg, 'error');
    if (e && e.status === 422 && /leg/i.test(msg)) ctx.legs.message(msg, 'error');
    if (run.uiStatus === 'error') $('#metrics').textContent = `error: ${msg}`;
  }

  // `group`: the rollouts of one iteration (first: the group's first); the map highlights
  // the group's farthest (maplayers.js highlightedGhost). Older groups are trimmed first.
  let ghostGroup = 0;
  function addGhost(ev, first) {
    if (first) { app.ghosts = app.ghosts.slice(-12); ghostGroup++; }
    // one rollout of a Step 1 grows along its path; Step 10/100 and Fast-MCTS's fans at once
    const grow = run.animate && ev.points && ev.points.length > 1 && first && !isFast(run.method);
    app.ghosts.push({ points: ev.points || [], advance: ev.advance, node: ev.node, group: ghostGroup, t0: grow ? performance.now() : undefined });
    while (app.ghosts.length > 40 && app.ghosts[0].group !== ghostGroup) app.ghosts.shift();
    view.invalidate();
  }

  function onLiveStates(states) {
    if (run.plan) return;
    const list = states.filter(Boolean);
    player.states = list;
    if (app.followLive) player.t = Math.max(0, list.length - 1);
    ctx.playback.onFrame();
  }

  function onFinished(r) {
    const plan = r.plan;
    if (plan && plan.states) {
      gait.set(plan.gait);
      player.load(plan.states);
      const pending = app.pendingStep;
      app.pendingStep = undefined;
      if (pending !== undefined) player.seek(pending);
      else if (app.followLive) player.seek(player.n);
    }
    updateRunUi();
    ctx.legs.update();
    ctx.url.save();
    view.invalidate();
  }

  // Shows a run that already exists on the server (a compared plan) in the main view: a new
  // history entry (Back returns to the comparison), unless it is an entry being shown again.
  async function openRun(id, method, { push = true } = {}) {
    if (run.active) { toast('Cancel the current run before opening another.', 'error'); return false; }
    app.ghosts = [];
    app.selectedNode = NONE;
    app.followLive = true;
    ctx.search.clearNode();
    player.clear();
    const ok = await run.open(id, method);
    if (ok) {
      run.run.opened = true;  // the entry names it (shown.entryState): Forward opens it again
      methods.method = method;
      updateRunUi();
      ctx.url.save(push);
    }
    return ok;
  }

  function updateRunUi() {
    if (ctx.playback) ctx.playback.update();  // the replan control follows the run's state
    const st = run.uiStatus;
    const el = $('#status');
    setText(el, st);
    if (el.dataset.state !== st) el.dataset.state = st;
    const active = run.active;
    const r = run.run;
    const stepMode = r && r.mode === 'step';
    setDisabled($('#run'), run.busy || (active && !(stepMode && r.status === 'paused')));
    for (const id of ['#step-1', '#step-10', '#step-100']) setDisabled($(id), run.busy || (active && !stepMode) || (active && r.status === 'running'));
    const pause = $('#pause');
    setDisabled(pause, !active || run.busy);
    setText(pause, active && r.status === 'paused' ? 'Resume' : 'Pause');
    pause.title = active && r.status === 'paused' ? (stepMode ? 'Resume: run the stepped search to the end (P)' : 'Resume the search (P)') : 'Pause the running search (P)';
    setDisabled($('#cancel'), !active);
    setDisabled($('#method-select'), active);
    setDisabled($('#seed'), active);
    for (const b of $$('#legs button')) setDisabled(b, !!active);
    // progress
    const p = r && r.progress;
    const m = app.doc.map;
    const goalDist = Math.hypot(m.goal.x - m.start.x, m.goal.y - m.start.y) || 1;
    const width = `${p ? Math.min(100, (100 * (p.advance || 0)) / goalDist) : 0}%`;
    if ($('#progress-bar').style.width !== width) $('#progress-bar').style.width = width;
    setText($('#progress-text'), p
      ? `iteration ${p.iterations} · ${fmtCount(p.nodes)} nodes · ${plural(p.steps, 'step')} · advance ${fmt(p.advance, 2)} m · frontier ${fmt(p.frontier, 2)} m · ${fmt(p.elapsed_s, 1)} s`
      : r ? `${r.method}: starting…` : ctx.shown.note ? 'no run: the map changed' : 'no run');
    setText($('#run-id'), r ? `${r.id} · ${r.method} · ${r.mode} mode` : '');
    // metrics
    const res = (run.plan && run.plan.result) || (r && r.result);
    const metrics = $('#metrics');
    const key = res ? JSON.stringify(res) + (r ? r.method : '') : '';
    if (res && metrics.dataset.key === key) {
      // unchanged
    } else if (res) {
      metrics.dataset.key = key;
      metrics.innerHTML = '';
      const head = document.createElement('span');
      head.className = res.status;
      head.textContent = `${r ? r.method : ''} ${res.status}${res.reached_goal ? ' (goal reached)' : ''}`;
      metrics.appendChild(head);
      // a continued run's time is the continuation's: per step over its new steps only
      const from = r && r.continued ? r.continued.step : 0;
      metrics.appendChild(document.createTextNode(`\n${summary(res, { from })}\n${res.reason || ''}`));
    } else if (st === 'error' && run.error) {
      metrics.dataset.key = '';
      setText(metrics, `error: ${run.error.message}`);
    } else {
      metrics.dataset.key = '';
      // a result dropped because the map changed says so (shown.js), never silently
      setText(metrics, r ? '' : ctx.shown.note);
    }
    // exports: only an ended run with a plan
    const canExport = !!(run.plan && r && !active);
    setDisabled($('#export-plan'), !canExport);
    setDisabled($('#export-image'), !canExport);
    const treeOpt = $('#export-view option[value=tree]');
    if (treeOpt) setDisabled(treeOpt, !(r && methods.isSearch(r.method)));
    if (treeOpt && treeOpt.disabled && $('#export-view').value === 'tree') $('#export-view').value = 'top';
    for (const b of $$('#shape-list button, #tools-panel > .row button')) if (b.id !== 'undo' && b.id !== 'redo') setDisabled(b, !!active);
    setDisabled($('#map-select'), active);
    setDisabled($('#random-go'), active);
    setDisabled($('#import-map'), active);
    if (active) { setDisabled($('#undo'), true); setDisabled($('#redo'), true); }
    else { setDisabled($('#undo'), !app.doc.undoStack.length); setDisabled($('#redo'), !app.doc.redoStack.length); }
    ctx.search.update();
    ctx.playback.update();
  }

  // ---- exports ----------------------------------------------------------------------------
  // Names that tell plans apart: the map, method and seed, the legs broken from the start
  // (broken5) and those broken mid-walk with their step (L5at10), and a continuation's
  // start (from12).
  function exportName(ext) {
    const r = run.run;
    const p = run.plan || {};
    const map = app.doc.source || (p.map && p.map.name) || 'map';
    const start = (p.broken_legs || []).slice().sort((a, b) => a - b);
    const mid = (p.faults || []).filter((f) => f.step > 0 && !start.includes(f.leg)).map((f) => `L${f.leg}at${f.step}`);
    const parts = [`hexplan-${map}`, r.method, `seed${r.seed ?? seedValue()}`];
    if (start.length) parts.push(`broken${start.join('')}`);
    parts.push(...mid);
    if (r.continued) parts.push(`from${r.continued.step}`);
    return `${parts.join('-')}.${ext}`;
  }
  function exportPlan() {
    if (!run.plan) return;
    download(exportName('json'), JSON.stringify(run.plan, null, 1));
  }
  async function exportImage() {
    const r = run.run;
    if (!r || !run.plan) return;
    const v = $('#export-view').value;
    const q = new URLSearchParams({ view: v });
    if (v !== 'gait' && v !== 'tree' && player.n) q.set('step', String(player.step));
    const btn = $('#export-image');
    btn.disabled = true;
    try {
      // the gait chart is drawn here, as the page shows it (a leg held up for want of a
      // foothold grey, a broken one red); the other views are the server's rendering
      const blob = v === 'gait' ? await gait.picture(`Gait chart: ${r.method} on ${app.doc.source || 'the map'}, ${plural(gait.columns.length, 'step')}`) : await api.image(r.id, q.toString());
      downloadBlob(exportName(`${v}.png`).replace('.png', player.n && q.has('step') ? `-step${player.step}.png` : '.png'), blob);
      toast(`Downloaded the ${v} picture${q.has('step') ? ` at step ${player.step}` : ''}.`, 'ok', 2500);
    } catch (e) {
      showError(e);
    } finally {
      updateRunUi();
    }
  }

  function bind() {
    $('#run').addEventListener('click', onRun);
    $('#step-1').addEventListener('click', () => onStep(1));
    $('#step-10').addEventListener('click', () => onStep(10));
    $('#step-100').addEventListener('click', () => onStep(100));
    $('#pause').addEventListener('click', () => run.pauseOrResume());
    $('#cancel').addEventListener('click', () => run.cancel());
    $('#export-plan').addEventListener('click', exportPlan);
    $('#export-image').addEventListener('click', exportImage);
  }

  return { runBody, seedValue, startRun, replanFrom, startContinued, onRun, onStep, clearRunView, showError, addGhost, onLiveStates, onFinished, openRun, update: updateRunUi, bind };
}
