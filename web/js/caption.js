// Plain-words captions for the phases of one search iteration, so a student can follow the
// search without reading code. Each function gets the event and the tree as it was before
// the event was applied.
import { isFast, isStandard, rolloutPolicy } from './methodkind.js';
import { NONE } from './tree.js';
import { term } from './glossary.js';

const f3 = (v) => (Number.isFinite(v) ? v.toFixed(3) : '∞');
const f2 = (v) => (Number.isFinite(v) ? v.toFixed(2) : '—');
const legsOf = (mask) => {
  const sw = [];
  for (let i = 0; i < 6; i++) if (mask[i] === '0') sw.push('L' + (i + 1));
  return sw.length ? `swings ${sw.join(' ')}` : 'keeps all six feet down (a pure body shift)';
};

// Depth, said one way everywhere on the page (caption, UCB panel, node inspector, the tree's
// hover label): levels below the current search root, counted along the parent chain, so
// the search root is depth 0 and its children depth 1. A node above the search root (on the
// committed path) gets a negative depth; one in a branch the search no longer holds, null.
// The API's `depth` counts from the start state instead; the page never shows that one.
export function depthBelowRoot(tree, id) {
  if (!tree.has(id) || !tree.has(tree.root)) return null;
  let d = 0;
  for (let a = id; a !== NONE; a = tree.parent[a], d++) if (a === tree.root) return d;
  let up = 0;
  for (let a = tree.root; a !== NONE; a = tree.parent[a], up++) if (a === id) return -up;
  return null;
}
export function depthText(tree, id) {
  const d = depthBelowRoot(tree, id);
  return d === null ? 'depth — (not under the search root)' : `depth ${d}`;
}

// Figures that never contradict one another (issue 23 item 7). A number is shown to `d`
// decimals as the integer round(v * 10^d). In a row of the UCB table the value and the UCB
// are rounded so, and the exploration term is shown as their difference, so that the row's
// terms always add up to its UCB (the term may then differ from its own rounding by one in
// the last decimal). One level's figures take the fewest decimals (3 to 12) at which the
// chosen child's UCB leads every other compared child whose UCB is smaller by at least one
// unit of the last decimal, so its figure is visibly larger (never "by 0.000"); the lead is
// the difference of the two figures shown. Equal UCBs are a tie, which the search breaks by
// the children's order (the first of equals wins, planner/search/mcts_core.h).
export const fixedD = (v, d) => (Number.isFinite(v) ? (Math.round(v * 10 ** d) / 10 ** d).toFixed(d) : v === -Infinity ? '−∞' : '∞');
export function ucbDigits(rows) {
  const chosen = rows.find((r) => r.chosen && !r.skipped);
  if (!chosen || !Number.isFinite(chosen.ucb)) return 3;
  let lead = Infinity;  // the smallest positive lead over a compared child
  for (const r of rows) if (!r.chosen && !r.skipped && r.ucb < chosen.ucb) lead = Math.min(lead, chosen.ucb - r.ucb);
  for (let d = 3; d < 12; d++) if (lead * 10 ** d >= 1) return d;
  return 12;
}
// One row's figures in `d` decimals: value, exploration term (UCB − value as shown), UCB.
export function rowFigures(r, d) {
  if (!r.visits || !Number.isFinite(r.ucb)) return { mean: r.visits ? fixedD(r.mean, d) : '—', explore: fixedD(r.explore, d), ucb: fixedD(r.ucb, d) };
  const s = 10 ** d, m = Math.round(r.mean * s), u = Math.round(r.ucb * s);
  return { mean: fixedD(m / s, d), explore: fixedD((u - m) / s, d), ucb: fixedD(u / s, d) };
}

// The choices a select event made, level by level, with the numbers UCB compared: for each
// node on the path (but the last), every child with its visits n, value (X = passes / n for
// standard MCTS, max J for Sliding-MCTS), exploration term C·sqrt(2 ln N / n) and UCB, the
// chosen one marked and the children the search skipped as exhausted (ev.skipped). Level k
// decides at the node of depth k (below the search root, path[0]); `digits` is the level's
// number of decimals (ucbDigits).
export function selectLevels(ev, tree, c) {
  const path = ev.path || [];
  const skipped = new Set(ev.skipped || []);
  const levels = [];
  for (let k = 1; k < path.length; k++) {
    const parent = path[k - 1], chosen = path[k];
    const N = tree.has(parent) ? tree.visits[parent] : 0;
    const rows = [];
    let nskip = 0;
    if (tree.has(parent)) {
      for (let s = tree.first[parent]; s !== NONE; s = tree.next[s]) {
        const n = tree.visits[s], mean = tree.value[s];
        const explore = n ? c * Math.sqrt((2 * Math.log(Math.max(1, N))) / n) : Infinity;
        const skip = skipped.has(s);
        if (skip) nskip++;
        rows.push({ id: s, visits: n, mean, explore, ucb: n ? mean + explore : Infinity, skipped: skip, chosen: s === chosen });
      }
    }
    levels.push({ parent, chosen, depth: k - 1, parentVisits: N, c, rows, skipped: nskip, ucb: ev.ucb ? ev.ucb[k - 1] : NaN, digits: ucbDigits(rows) });
  }
  return levels;
}

// One level's choice in words: the chosen child's UCB, its lead over the runner-up (the
// best other child UCB compared; exhausted ones are skipped) or the tie and how it was
// broken, in the level's digits.
export function choiceWords(L) {
  const d = L.digits ?? 3, fx = (v) => fixedD(v, d);
  const me = L.rows.find((r) => r.chosen);
  const chosen = me ? me.ucb : L.ucb;
  let runner = null;
  for (const r of L.rows) if (!r.chosen && !r.skipped && (runner === null || r.ucb > runner.ucb)) runner = r;
  let margin;
  if (runner === null) margin = L.skipped ? ' (the only child not exhausted)' : ' (its only child)';
  else if (chosen === runner.ucb) {
    margin = chosen === Infinity
      ? `, tied with node ${runner.id} and every other unvisited child (UCB ∞: an unvisited child is tried first), the tie broken by the order the children were added: the first unvisited one`
      : `, tied with node ${runner.id} (${fx(runner.ucb)}), the tie broken by the order the children were added: the first of equals wins`;
  } else if (Number.isFinite(chosen) && Number.isFinite(runner.ucb)) {
    const s = 10 ** d;
    margin = ` by ${fixedD((Math.round(chosen * s) - Math.round(runner.ucb * s)) / s, d)} over node ${runner.id} (${fx(runner.ucb)})`;
  } else if (chosen === Infinity) margin = ` (unvisited, so UCB = ∞: tried before node ${runner.id} at ${fx(runner.ucb)})`;
  else margin = '';
  return `${fx(chosen)}${margin}`;
}

export function captionSelect(ev, tree, method, c) {
  const path = ev.path || [];
  if (path.length <= 1) {
    return `<b>Select.</b> The search root (node ${path[0] ?? '?'}, depth 0) still has untried actions, so the search stops there and expands it.`;
  }
  const levels = selectLevels(ev, tree, c);
  const parts = [];
  levels.slice(0, 4).forEach((L, k) => {
    const considered = L.rows.filter((r) => !r.skipped).length;
    const at = k === 0 ? 'UCB' : `at node ${L.parent} (depth ${k}) UCB`;
    parts.push(`${at} picked node ${L.chosen} (depth ${k + 1}) with ${choiceWords(L)}${considered > 1 ? `, among ${considered} children` : ''}${L.skipped ? ` (${L.skipped} exhausted skipped)` : ''}`);
  });
  if (path.length > 5) parts.push(`… ${path.length - 5} more levels`);
  return `<b>Select.</b> From the search root, node ${path[0]} (depth 0; every depth here counts levels below it): ${parts.join('; ')}. It stops at node ${path[path.length - 1]} (depth ${path.length - 1}), which is not fully expanded yet.`;
}

export function captionExpand(ev, tree, method) {
  if (ev.children && ev.children.length) {
    return `<b>Expand.</b> Node ${ev.node} (${depthText(tree, ev.node)}) gets all its children at once: ${ev.children.length} new nodes, one per feasible (support state, step) action.`;
  }
  if (ev.children && !ev.children.length && isFast(method)) {
    return `<b>Expand.</b> Node ${ev.node} (${depthText(tree, ev.node)}) has no new child (every action is already in the tree, or none is feasible).`;
  }
  const n = tree.node(ev.node);
  if (!n) return `<b>Expand.</b> New node ${ev.node}.`;
  return `<b>Expand.</b> One untried action of node ${n.parent} becomes node ${n.id} (${depthText(tree, n.id)}): ${term('support', 'support state')} ${n.support}, it ${legsOf(n.support)} and moves the body ${f2(n.step)} m (advance ${f2(n.advance)} m).`;
}

export function captionRollout(evs, tree, method) {
  if (evs.length > 1) {
    const best = evs.reduce((a, b) => (b.advance > a.advance ? b : a));  // the first of equals
    const worst = evs.reduce((a, b) => (b.advance < a.advance ? b : a));
    return `<b>Rollouts.</b> One rollout from each of the ${evs.length} new children; the farthest (from node ${best.node}, highlighted on the map) reached ${f3(best.advance)} m, the shortest ${f3(worst.advance)} m.`;
  }
  const ev = evs[0];
  const steps = Math.max(0, (ev.points || []).length - 1);
  const from = tree.has(ev.node) ? tree.advance[ev.node] : NaN;
  const gain = Number.isFinite(from) ? ev.advance - from : NaN;
  const policy = rolloutPolicy(method);
  return `<b>Rollout.</b> From node ${ev.node}, ${steps} ${policy} step${steps === 1 ? '' : 's'} (drawn on the map as ghost bodies) took the body from ${f2(from)} m to ${f2(ev.advance)} m along the way to the goal: ${gain >= 0 ? '+' : ''}${f2(gain)} m.`;
}

export function captionBackup(ev, oldValues, method) {
  const path = ev.path || [];
  const changes = [];
  let unchanged = 0;
  path.forEach((id, k) => {
    const nv = ev.values ? ev.values[k] : NaN;
    const ov = oldValues.get(id);
    if (ov === undefined) changes.push(`node ${id} → ${f3(nv)}`);
    else if (Math.abs(ov - nv) > 1e-12) changes.push(`node ${id} ${f3(ov)} → ${f3(nv)}`);
    else unchanged++;
  });
  const kind = isStandard(method) ? (ev.score >= 0.5 ? 'passed (1)' : 'did not pass (0)') : `scored J = ${f3(ev.score)}`;
  const rule = isStandard(method) ? 'each node on the path counts one more visit and its pass rate X = passes / visits changes' : 'each node on the path counts one more visit and keeps the maximum score';
  const shown = changes.slice(0, 5).join(', ') + (changes.length > 5 ? `, … ${changes.length - 5} more` : '');
  return `<b>Backup.</b> The rollout ${kind}; ${rule}: ${shown || 'no value changed'}${unchanged ? ` (${unchanged} node${unchanged === 1 ? '' : 's'} kept ${unchanged === 1 ? 'its' : 'their'} value)` : ''}.`;
}

export function captionMaster(ev) {
  return `<b>Master branch.</b> The farthest rollout beat the best so far: its states join the tree as a chain, and the master branch now has ${Math.max(0, (ev.path || []).length - 1)} transitions reaching ${f2(ev.reach)} m. The next iteration backtracks from its far end to the nearest node not yet expanded.`;
}

export function captionCommit(ev, state) {
  const sup = state && state.support ? state.support.map((b) => (b ? '1' : '0')).join('') : '';
  return `<b>Commit.</b> Step ${ev.index} is fixed in the plan${sup ? ` (${term('support', 'support state')} ${sup}, step ${f2(state.step)} m, margin ${f2(state.margin)} m)` : ''}.`;
}

export function captionCommitRange(first, last, state) {
  return `<b>Commit.</b> Steps ${first}-${last} are fixed in the plan (the path down the tree; the last one: step ${f2(state.step)} m, margin ${f2(state.margin)} m).`;
}

// Fast-MCTS's decision in one iteration (docs/model.md §8.6), as the teaching panel shows
// it: the search backtracked from the master branch's far end E (reach B, the best so far)
// to node X, the nearest node on it not yet expanded; X gets all its new children, each
// rolled out to the goal or until stuck (its reach: where its rollout ended; a child that
// is already stuck or at the step cap is not rolled out and reaches its own advance). The
// farthest child (the first of equals) becomes the master branch when its reach beats B.
// Built from the expand event and the tree before the iteration's master_branch event.
// `reach`: the last master_branch event's reach (m), null before the first.
export function fastIteration(ev, tree, reach) {
  const mb = tree.masterBranch;
  const end = mb.length ? mb[mb.length - 1] : tree.root;
  const adv = (id) => (tree.has(id) ? tree.advance[id] : NaN);
  return {
    node: ev.node, farEnd: end, best: reach !== null && reach !== undefined ? reach : adv(end),
    levelsUp: tree.has(end) && tree.has(ev.node) ? tree.depth[end] - tree.depth[ev.node] : NaN,
    children: (ev.children || []).map((id) => ({
      id, support: tree.has(id) ? tree.node(id).support : '', advance: adv(id), reach: adv(id), steps: 0, rolled: false,
    })),
    master: null,
    phase: 'expand',  // then 'rollout' (a rollout came), 'done' (the iteration ended)
  };
}
export function fastRollout(f, ev) {
  const c = f.children.find((r) => r.id === ev.node);
  if (!c) return;
  f.phase = 'rollout';
  c.rolled = true;
  c.reach = ev.advance;
  c.steps = Math.max(0, (ev.points || []).length - 1);
}
// The farthest child (the first of equals, as the search takes it) and whether it becomes
// the master branch (its reach beats the best so far).
export function fastChoice(f) {
  let best = null;
  for (const c of f.children) if (best === null || c.reach > best.reach) best = c;
  return { chosen: best, replaces: !!best && best.reach > f.best };
}
