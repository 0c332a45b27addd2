// Plain-words captions for the phases of one search iteration, so a student can follow the
// search without reading code. Each function gets the event and the tree as it was before
// the event was applied.
import { NONE } from './tree.js';

const f3 = (v) => (Number.isFinite(v) ? v.toFixed(3) : '∞');
const f2 = (v) => (Number.isFinite(v) ? v.toFixed(2) : '—');
const legsOf = (mask) => {
  const sw = [];
  for (let i = 0; i < 6; i++) if (mask[i] === '0') sw.push('L' + (i + 1));
  return sw.length ? `swings ${sw.join(' ')}` : 'keeps all six feet down (a pure body shift)';
};

export function ucb(value, visits, parentVisits, c) {
  if (!visits) return Infinity;
  return value + c * Math.sqrt((2 * Math.log(Math.max(1, parentVisits))) / visits);
}

export function captionSelect(ev, tree, method, c) {
  const path = ev.path || [];
  if (path.length <= 1) {
    return `<b>Select.</b> The root (node ${path[0] ?? '?'}) still has untried actions, so the search stops there and expands it.`;
  }
  const parts = [];
  for (let k = 1; k < path.length && k <= 4; k++) {
    const parent = path[k - 1], child = path[k];
    const chosen = ev.ucb ? ev.ucb[k - 1] : NaN;
    let runner = null, runnerU = -Infinity, sibs = 0;
    if (tree.has(parent)) {
      for (let s = tree.first[parent]; s !== NONE; s = tree.next[s]) {
        if (s === child) continue;
        sibs++;
        const vv = tree.value[s];
        const u = ucb(vv, tree.visits[s], tree.visits[parent], c);
        if (u > runnerU) { runnerU = u; runner = s; }
      }
    }
    const margin = runner !== null && Number.isFinite(chosen) && Number.isFinite(runnerU) ? ` by ${f3(chosen - runnerU)} over node ${runner} (${f3(runnerU)})` : runner === null ? ' (its only child)' : '';
    parts.push(`at depth ${k - 1} UCB picked node ${child} with ${f3(chosen)}${margin}${sibs ? `, among ${sibs + 1} children` : ''}`);
  }
  if (path.length > 5) parts.push(`… ${path.length - 5} more levels`);
  return `<b>Select.</b> Starting at the root, ${parts.join('; ')}. It stops at node ${path[path.length - 1]}, which is not fully expanded yet.`;
}

export function captionExpand(ev, tree, method) {
  if (ev.children && ev.children.length) {
    return `<b>Expand.</b> Node ${ev.node} gets all its children at once: ${ev.children.length} new nodes, one per feasible (support state, step) action.`;
  }
  if (ev.children && !ev.children.length && method.startsWith('fast')) {
    return `<b>Expand.</b> Node ${ev.node} has no new child (every action is already in the tree, or none is feasible).`;
  }
  const n = tree.node(ev.node);
  if (!n) return `<b>Expand.</b> New node ${ev.node}.`;
  return `<b>Expand.</b> One untried action of node ${n.parent} becomes node ${n.id} (depth ${n.depth}): support state ${n.support}, it ${legsOf(n.support)} and moves the body ${f2(n.step)} m (advance ${f2(n.advance)} m).`;
}

export function captionRollout(evs, tree, method) {
  if (evs.length > 1) {
    const best = evs.reduce((a, b) => (b.advance > a.advance ? b : a));
    const worst = evs.reduce((a, b) => (b.advance < a.advance ? b : a));
    return `<b>Rollouts.</b> One rollout from each of the ${evs.length} new children; the farthest (from node ${best.node}) reached ${f2(best.advance)} m, the shortest ${f2(worst.advance)} m.`;
  }
  const ev = evs[0];
  const steps = Math.max(0, (ev.points || []).length - 1);
  const from = tree.has(ev.node) ? tree.advance[ev.node] : NaN;
  const gain = Number.isFinite(from) ? ev.advance - from : NaN;
  const policy = method === 'fast-mcts-expert' ? 'expert' : 'random';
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
  const kind = method === 'mcts' ? (ev.score >= 0.5 ? 'passed (1)' : 'did not pass (0)') : `scored J = ${f3(ev.score)}`;
  const rule = method === 'mcts' ? 'each node on the path counts one more visit and its pass rate X = passes / visits changes' : 'each node on the path counts one more visit and keeps the maximum score';
  const shown = changes.slice(0, 5).join(', ') + (changes.length > 5 ? `, … ${changes.length - 5} more` : '');
  return `<b>Backup.</b> The rollout ${kind}; ${rule}: ${shown || 'no value changed'}${unchanged ? ` (${unchanged} node${unchanged === 1 ? '' : 's'} kept ${unchanged === 1 ? 'its' : 'their'} value)` : ''}.`;
}

export function captionMaster(ev) {
  return `<b>Master branch.</b> The farthest rollout beat the best so far: its states join the tree as a chain, and the master branch now has ${Math.max(0, (ev.path || []).length - 1)} transitions reaching ${f2(ev.reach)} m. The next iteration backtracks from its far end to the nearest node not yet expanded.`;
}

export function captionCommit(ev, state) {
  const sup = state && state.support ? state.support.map((b) => (b ? '1' : '0')).join('') : '';
  return `<b>Commit.</b> Step ${ev.index} is fixed in the plan${sup ? ` (support state ${sup}, step ${f2(state.step)} m, margin ${f2(state.margin)} m)` : ''}.`;
}

export function captionCommitRange(first, last, state) {
  return `<b>Commit.</b> Steps ${first}-${last} are fixed in the plan (the path down the tree; the last one: step ${f2(state.step)} m, margin ${f2(state.margin)} m).`;
}
