// A small read-only test hook: window.hexplan.state is a plain snapshot of what the UI
// shows, so end-to-end tests can assert exact numbers (tree nodes, committed steps, the gait
// chart's cells per leg, the map's counts) without guessing from pixels.
// window.hexplan.bench.tree(n) measures layout and frame time on a synthetic n-node tree.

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
      method: methods.method,
      phasesPending: run.phasesPending,
      caption: document.querySelector('#caption').textContent,
      compare: compare.snapshot(),
      perf: { layoutMs: treeView.stats.layoutMs, drawMs: treeView.stats.drawMs, frames: treeView.stats.frames },
    };
  };
  const bench = {
    // Builds a synthetic tree of n nodes (branching like an MCTS tree: wide near the root)
    // through the same store, then times `frames` full redraws (layout once, then draws).
    tree(n = 100000, frames = 20) {
      const t = run.tree;
      t.reset();
      let seed = 12345;
      const rnd = () => { seed = (seed * 1103515245 + 12345) & 0x7fffffff; return seed / 0x7fffffff; };
      const t0 = performance.now();
      t.add({ id: 0, parent: null, depth: 0, support: '111111', visits: n, value: 0.5 });
      const depth = new Uint16Array(n);
      for (let id = 1; id < n; id++) {
        // a parent among the recent nodes, biased towards the older ones: a bushy, deep tree
        const p = Math.floor(Math.pow(rnd(), 1.6) * id);
        depth[id] = depth[p] + 1;
        t.add({ id, parent: p, depth: depth[id], support: '010101', visits: 1 + Math.floor(rnd() * 3), value: rnd() });
      }
      const buildMs = performance.now() - t0;
      treeView.autoFit = true;
      treeView.layKey = '';
      treeView.forceLayout = true;
      const l0 = performance.now();
      treeView.ensureLayout();
      const layoutMs = performance.now() - l0;
      const times = [];
      for (let k = 0; k < frames; k++) {
        const f0 = performance.now();
        treeView.draw();
        times.push(performance.now() - f0);
      }
      // incremental growth: add 1000 more nodes in batches of 100, relayout + draw each
      const grow = [];
      let id = n;
      for (let b = 0; b < 10; b++) {
        const g0 = performance.now();
        for (let k = 0; k < 100; k++, id++) {
          const p = Math.floor(rnd() * id);
          t.add({ id, parent: p, depth: t.depth[p] + 1, support: '101010', visits: 1, value: rnd() });
        }
        treeView.draw();
        grow.push(performance.now() - g0);
      }
      treeView.forceLayout = false;
      times.sort((a, b) => a - b);
      grow.sort((a, b) => a - b);
      return {
        nodes: t.count, buildMs, layoutMs,
        frameMedianMs: times[Math.floor(times.length / 2)], frameMaxMs: times[times.length - 1],
        growFrameMedianMs: grow[Math.floor(grow.length / 2)], growFrameMaxMs: grow[grow.length - 1],
      };
    },
  };
  window.hexplan = Object.freeze({
    get state() { return state(); },
    bench,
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
    gaitCell: (k, leg) => {
      const g = gait.geometry();
      return [30 + (k - 0.5) * g.cw, 6 + (leg - 0.5) * g.rh];
    },
    version: '0.1',
  });
}
