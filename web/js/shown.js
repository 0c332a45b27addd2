// What the page shows now, owned in one place: the map the shown results belong to, the
// run on view, the comparison and the selection (clicked node, rollout ghosts, step), and
// the history entry that describes them. Every change of map, run, comparison or method
// goes through it, so nothing drawn can outlive what it belongs to.
//
// The rule. The map has an epoch that moves on every change of its content (load, import,
// an edit, undo, redo, Clear, Random field; saving keeps it: the content is the same).
// Each result is stamped with the epoch it was made on when it begins (runBegun,
// compareBegun). A change of epoch drops every result of another epoch at once: the run
// view is cleared (plan, tree, gait chart, playback, selection), the comparison is
// cancelled and cleared, and the run box says what was dropped and why. What the map
// layers draw is read through current()/compareCurrent(), so a result of another epoch is
// never drawn even for a frame. A run that ends after its map changed is not shown.
//
// History. A change of view pushes an entry: a run started, stepped from scratch, opened
// from the comparison or continued; a comparison started; another map loaded; the run
// dropped by an edit or a change of legs. A change within a view (step, seed, a
// parameter, the method) replaces it. The entry's state holds what the hash cannot: the
// comparison (its runs' ids: ended runs are kept on the server's disk) and an opened
// run's id, so Back and Forward (and a reload of the entry) show them again.
const PAGE = Math.random().toString(36).slice(2, 10); // this document's comparisons' keys

export function installShown(ctx) {
  const { app } = ctx;
  const doc = app.doc;
  let epoch = 0;
  let runEpoch = -1;
  let compareEpoch = -1;
  let note = '';        // why the last result was dropped, for the run box
  let entrySeq = 0;     // history entries this document pushed

  // ---- the map and what belongs to it ---------------------------------------------------
  function runBegun() { runEpoch = epoch; note = ''; }
  function compareBegun() { compareEpoch = epoch; }
  const current = () => runEpoch === epoch;
  const compareCurrent = () => compareEpoch === epoch;
  const hasRun = () => !!(ctx.run.run || ctx.run.plan);

  function describeRun() {
    const r = ctx.run.run;
    if (!r) return 'the plan';
    const steps = ctx.run.plan ? ctx.run.plan.states.length - 1 : null;
    return `the ${r.method} plan${steps !== null ? ` (${plural(steps, 'step')})` : ''}`;
  }

  // doc.onChange: the content changed, so every result of the map before is dropped.
  function mapChanged(reason) {
    if (reason === 'saved' || reason === 'random') return;
    epoch++;
    const dropped = [];
    if (hasRun() && !ctx.run.active) dropped.push(describeRun());
    if (ctx.compare.entries.length) dropped.push('the comparison');
    if (!dropped.length) return;
    // another map loaded: nothing of the old one is expected; an edit: say what went and why
    note = reason === 'load' ? '' : `The map changed after the run: ${dropped.join(' and ')} belonged to the map before and ${dropped.length > 1 ? 'are' : 'is'} no longer shown. Run plans this map; Undo brings the old map back.`;
    if (ctx.compare.entries.length) ctx.compare.clear();
    if (hasRun() && !ctx.run.active) dropRun();
    if (reason === 'load') return;
    // an edit ended the view: a new history entry, so Back returns to the run on its map
    // (at once, before the edit's own rewrite of the entry, which then lands on the new one)
    if (!app.restoring) ctx.url.save(true);
  }

  // Clears the run view and everything selected in it.
  function dropRun() {
    ctx.runs.clearRunView();
  }

  // The legs changed: the shown run was planned with other legs.
  function legsChanged() {
    if (!hasRun()) return false;
    dropRun();
    note = '';
    return true;
  }

  // ---- history ----------------------------------------------------------------------------
  // The state of the entry for what is shown now. `n` tells entries with the same hash
  // apart (the page before a comparison and the comparison).
  function entryState(push) {
    const prev = history.state && history.state.hexplan ? history.state : null;
    const n = push || !prev ? `${PAGE}:${++entrySeq}` : prev.n;
    const c = ctx.compare;
    const compare = c.entries.length ? { key: `${PAGE}:${c.generation}`, methods: c.entries.map((e) => e.method), ids: c.entries.map((e) => e.id) } : null;
    const r = ctx.run.run;
    const opened = r && r.opened ? { id: r.id, method: r.method } : null;
    return { hexplan: 1, n, compare, opened };
  }
  const compareKey = () => `${PAGE}:${ctx.compare.generation}`;

  // The comparison of an entry: kept when it is the one shown, else fetched again by its
  // runs' ids; an entry without one clears the comparison shown.
  async function restoreCompare(st) {
    const c = st && st.compare;
    if (!c) { if (ctx.compare.entries.length) ctx.compare.clear(); return; }
    if (c.key === compareKey() && ctx.compare.entries.length) { compareBegun(); return; }
    await ctx.compare.restore(c.methods, c.ids);
  }

  return {
    mapChanged, legsChanged, runBegun, compareBegun, current, compareCurrent, entryState, restoreCompare,
    compareKey,
    get note() { return note; },
    clearNote() { note = ''; },
  };
}

export function plural(n, word) { return `${n} ${word}${n === 1 ? '' : 's'}`; }
