// A small read-only test hook: window.hexplan.state is a plain snapshot of what the UI
// shows, so end-to-end tests can assert exact numbers (tree nodes, committed steps, the gait
// chart's cells per leg, the map's counts) without guessing from pixels.
// Nothing in it drives the page or measures it: tests act through the page's controls, and
// the benchmarks measure frames with their own requestAnimationFrame counter.

import { highlightedGhost } from './maplayers.js';
import { servedLimits } from './limits.js';

export function installHook(app, parts) {
  const { run, gait, player, treeView, methods, compare, doc } = parts;
  const state = () => {
    const t = run.tree;
    const counts = doc.counts();
    const r = run.run;
    return {
      ready: !!app.ready,
      status: run.uiStatus,
      run: r ? { id: r.id, mode: r.mode, method: r.method, status: r.status, progress: r.progress ? { ...r.progress } : null, result: r.result ? { ...r.result } : null } : null,
      iterations: run.iterations,
      searchResets: run.searchResets || 0,
      tree: { nodes: t.count, root: t.root, shown: treeView.lay ? treeView.lay.nodes : 0, folded: treeView.lay ? treeView.lay.collapsed : 0, masterBranch: t.masterBranch.length, selected: treeView.selected, autoFit: treeView.autoFit, top: treeView.lay ? treeView.lay.top : -1 },
      teach: run.teach ? structuredClone(run.teach) : null,
      nodeState: app.nodeState ? structuredClone(app.nodeState) : null,
      hash: location.hash,
      committedSteps: Math.max(0, (run.plan ? run.plan.states.length : run.states.filter(Boolean).length) - 1),
      gait: gait.rows(),
      gaitColumns: gait.columns.length,
      playback: { t: player.t, step: player.step, steps: player.n, playing: player.playing },
      map: { name: doc.source, dirty: doc.dirty, undo: doc.undoStack.length, redo: doc.redoStack.length, ...counts },
      broken: [...app.broken].sort(),
      // the legs drawn broken at the step shown (up from the start, or up after a mid-walk fault)
      brokenShown: [...parts.currentBroken()].sort(),
      method: methods.method,
      phasesPending: run.phasesPending,
      caption: document.querySelector('#caption').textContent,
      // the rollout the map highlights (with its label), of the latest iteration's rollouts
      rollout: (() => { const gs = app.ghosts || [], i = highlightedGhost(gs); return i >= 0 ? { node: gs[i].node, advance: gs[i].advance, group: gs.filter((g) => g.group === gs[i].group).length } : null; })(),
      compare: compare.snapshot(),
      // the server's limits as the page read them (GET /api/health)
      limits: servedLimits(),
    };
  };
  window.hexplan = Object.freeze({
    get state() { return state(); },
    // Geometry helpers (read-only): where things are drawn, in CSS px of their canvas.
    mapToScreen: (x, y) => parts.view.w2s(x, y),
    treeNode: (id) => {
      const tv = treeView;
      if (!tv.store.has(id) || !tv.lay || tv.lay.scope[id] !== 1) return null;
      return [tv.px(id) / tv.dpr, tv.py(id) / tv.dpr];
    },
    // The tree view's canvas rectangle holds the search root's place on screen (CSS px).
    treeTop: () => {
      const tv = treeView;
      if (!tv.lay || !tv.store.has(tv.lay.top)) return null;
      return [tv.px(tv.lay.top) / tv.dpr, tv.py(tv.lay.top) / tv.dpr];
    },
    // The tree view's labels as drawn: [{id, text, x, y, w, h}] in CSS px of its canvas.
    treeLabels: () => (treeView.placed || []).map((l) => ({ ...l })),
    gaitCell: (k, leg) => {
      const g = gait.geometry();
      return [30 + (k - 0.5) * g.cw, 6 + (leg - 0.5) * g.rh];
    },
    version: '0.1',
  });
}
