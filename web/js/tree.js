// The search tree as the client holds it: structure-of-arrays in growable typed arrays
// indexed by the server's node id (ids are arena indices, so they are dense), no object per
// node. Adding a node is O(1): it links the node under its parent; the layout (a tidy
// top-down layout where each subtree gets a width proportional to its shown leaves, wide
// fans folded) is a few O(subtree) passes, run at most once per frame and only when
// something changed.

const NONE = -1;
const ARRAYS = ['present', 'parent', 'first', 'last', 'next', 'depth', 'visits', 'value', 'step', 'advance', 'x', 'y',
  'support'];

export class TreeStore {
  constructor() { this.reset(); }

  // Drops every node: fresh arrays (the old ones may be larger than 1,024 slots and hold
  // stale flags, so nothing of them is kept).
  reset() {
    this.cap = 0;
    for (const k of ARRAYS) this[k] = null;
    this.count = 0;
    this.maxId = -1;
    this.root = NONE;       // the current search root (sliding root, this search's root)
    this.treeRoot = NONE;   // the node without a parent
    this.masterBranch = []; // Fast-MCTS
    this.version = 0;       // bumps on any change
    this.structVersion = 0; // bumps when nodes are added or the root changes
    this.vmin = Infinity; this.vmax = -Infinity;
    this.grow(1024);
  }

  grow(n) {
    let cap = this.cap || 1024;
    while (cap < n) cap *= 2;
    if (cap === this.cap) return;
    const f = (T, old, fill) => {
      const a = new T(cap);
      if (fill !== undefined) a.fill(fill);
      if (old) a.set(old);
      return a;
    };
    this.present = f(Uint8Array, this.present);
    this.parent = f(Int32Array, this.parent, NONE);
    this.first = f(Int32Array, this.first, NONE);
    this.last = f(Int32Array, this.last, NONE);
    this.next = f(Int32Array, this.next, NONE);
    this.depth = f(Uint16Array, this.depth);
    this.visits = f(Uint32Array, this.visits);
    this.value = f(Float64Array, this.value);
    this.step = f(Float32Array, this.step);
    this.advance = f(Float32Array, this.advance);
    this.x = f(Float32Array, this.x);
    this.y = f(Float32Array, this.y);
    this.support = f(Uint8Array, this.support);
    this.cap = cap;
  }

  has(id) { return id >= 0 && id <= this.maxId && this.present[id] === 1; }

  // n: a node_added object {id, parent, depth, support "010101", step, advance, x, y, visits, value}
  add(n) {
    const id = n.id;
    if (!(id >= 0)) return;
    if (id >= this.cap) this.grow(id + 1);
    if (this.present[id]) { this.update(id, n.visits, n.value); return; }
    this.present[id] = 1;
    this.count++;
    if (id > this.maxId) this.maxId = id;
    const p = n.parent === null || n.parent === undefined ? NONE : n.parent;
    this.parent[id] = p;
    this.depth[id] = n.depth || 0;
    this.visits[id] = n.visits || 0;
    this.value[id] = n.value || 0;
    this.step[id] = n.step || 0;
    this.advance[id] = n.advance || 0;
    this.x[id] = n.x || 0;
    this.y[id] = n.y || 0;
    this.support[id] = supportMask(n.support);
    this.first[id] = this.last[id] = this.next[id] = NONE;
    if (p === NONE || !this.present[p]) {
      if (this.treeRoot === NONE || p === NONE) this.treeRoot = id;
      if (this.root === NONE) this.root = id;
    } else {
      if (this.first[p] !== NONE) this.next[this.last[p]] = id; else this.first[p] = id;
      this.last[p] = id;
    }
    this.noteValue(this.value[id], this.visits[id]);
    this.version++; this.structVersion++;
  }

  update(id, visits, value) {
    if (!this.has(id)) return;
    this.visits[id] = visits;
    this.value[id] = value;
    this.noteValue(value, visits);
    this.version++;
  }

  noteValue(v, visits) {
    if (!visits) return;
    if (v < this.vmin) this.vmin = v;
    if (v > this.vmax) this.vmax = v;
  }

  setRoot(id) {
    this.root = id;
    this.version++; this.structVersion++;
  }

  children(id) {
    const out = [];
    for (let c = this.first[id]; c !== NONE; c = this.next[c]) out.push(c);
    return out;
  }
  pathFromRoot(id, stopAt = NONE) {
    const p = [];
    for (let a = id; a !== NONE; a = this.parent[a]) { p.push(a); if (a === stopAt) break; }
    return p.reverse();
  }
  node(id) {
    if (!this.has(id)) return null;
    return {
      id, parent: this.parent[id] === NONE ? null : this.parent[id], depth: this.depth[id],
      visits: this.visits[id], value: this.value[id], step: this.step[id], advance: this.advance[id],
      x: this.x[id], y: this.y[id], support: maskString(this.support[id]), children: this.children(id).length,
    };
  }

  // Lays out the subtree of `top` (the search root, or the whole tree) at once; see
  // layoutJob().
  layout(top, pinned = null, shown = null) {
    const job = this.layoutJob(top, pinned, shown);
    job.step(Infinity);
    return job.result;
  }

  // A layout of the subtree of `top` that can run in slices (job.step(budgetMs) returns
  // true once done; job.result is then the layout), so a big tree never blocks a frame for
  // long. It writes into one of two sets of arrays, so the layout on screen stays intact
  // while the next one is computed (`shown`: the layout on screen, whose arrays are not
  // touched); nodes added meanwhile wait for the next layout.
  // A wide fan (more than FAN children) shows its children that have children of their
  // own, the `pinned` ones (highlighted or clicked) and its most visited leaves up to FAN;
  // the other leaves fold into one slot with their count (fold[id], at foldX[id]). Each
  // shown subtree gets a width proportional to its shown leaves. The result: {top, width
  // (leaf slots), maxDepth, minDepth, nodes, collapsed (leaves folded), folds (ids with a
  // fold), order (shown ids, parents first), lx (centre of each node's interval, in leaf
  // units), scope (1 for a shown node), fold, foldX, ms}. Three O(subtree) passes.
  layoutJob(top, pinned = null, shown = null) {
    const cap = this.cap;
    const bufs = (this.bufs ||= [null, null]);
    const i = bufs[0] && shown && bufs[0].lx === shown.lx ? 1 : 0;
    let B = bufs[i];
    if (!B || B.cap < cap) {
      B = bufs[i] = {
        cap, lx: new Float32Array(cap), scope: new Uint8Array(cap), fold: new Int32Array(cap), foldX: new Float32Array(cap),
        wid: new Float64Array(cap), left: new Float64Array(cap), order: new Int32Array(cap),
        kidStart: new Int32Array(cap + 1), flat: new Int32Array(cap),
      };
    }
    const gen = this.layoutSteps(top, pinned, B, cap);
    const job = {
      result: null, ms: 0,
      step: (budget) => {
        if (job.result) return true;
        const t0 = performance.now();
        for (;;) {
          const r = gen.next();
          if (r.done) { job.ms += performance.now() - t0; job.result = { ...r.value, ms: job.ms }; return true; }
          if (performance.now() - t0 >= budget) { job.ms += performance.now() - t0; return false; }
        }
      },
    };
    return job;
  }

  *layoutSteps(top, pinned, B, cap) {
    const empty = { top, width: 0, nodes: 0, maxDepth: 0, minDepth: 0, collapsed: 0, folds: [], order: new Int32Array(0), lx: B.lx, scope: B.scope, fold: B.fold, foldX: B.foldX };
    if (!this.has(top) || top >= cap) return empty;
    const { lx, scope, fold, foldX, wid, left, order, kidStart, flat } = B;
    const first = this.first, next = this.next, visits = this.visits, depth = this.depth;
    const SLICE = 4096;
    scope.fill(0);
    // the shown children of order[k], left to right, are flat[kidStart[k] .. kidStart[k+1])
    let n = 0, collapsed = 0, tick = 0, nflat = 0;
    const folds = [];
    // pass 1: preorder of the shown nodes (ids the arrays hold), marking folded leaves;
    // `mark` flags pinned nodes (1) and a wide fan's shown leaves (2) while it is looked at
    const mark = B.mark || (B.mark = new Uint8Array(cap));
    if (pinned) for (const p of pinned) if (p >= 0 && p < cap) mark[p] = 1;
    const stack = [top];
    let maxDepth = depth[top];
    const best = []; // a wide fan's most visited leaves, most visited first
    while (stack.length) {
      if (++tick % SLICE === 0) yield;
      const id = stack.pop();
      kidStart[n] = nflat;
      order[n++] = id;
      scope[id] = 1;
      fold[id] = 0;
      if (depth[id] > maxDepth) maxDepth = depth[id];
      let k = 0;
      for (let c = first[id]; c !== NONE; c = next[c]) if (c < cap) k++;
      const s0 = nflat;
      if (k <= FAN) {
        for (let c = first[id]; c !== NONE; c = next[c]) if (c < cap) flat[nflat++] = c;
      } else {
        // a wide fan: interior and pinned children always, then the most visited leaves
        let keep = 0;
        for (let c = first[id]; c !== NONE; c = next[c]) if (c < cap && (first[c] !== NONE || mark[c] === 1)) keep++;
        const room = Math.max(0, FAN - 1 - keep);
        best.length = 0;
        let leaves = 0;
        for (let c = first[id]; c !== NONE; c = next[c]) {
          if (c >= cap || first[c] !== NONE || mark[c] === 1) continue;
          leaves++;
          if (!room || (best.length === room && visits[c] <= visits[best[room - 1]])) continue;
          if (best.length === room) best.pop();
          let j = best.length;
          best.push(c);
          while (j > 0 && visits[best[j - 1]] < visits[c]) { best[j] = best[j - 1]; j--; }
          best[j] = c;
        }
        for (const c of best) mark[c] = 2;
        fold[id] = leaves - best.length;
        collapsed += fold[id];
        if (fold[id]) folds.push(id);
        for (let c = first[id]; c !== NONE; c = next[c]) if (c < cap && (first[c] !== NONE || mark[c])) flat[nflat++] = c;
        for (const c of best) mark[c] = 0;
      }
      for (let j = nflat - 1; j >= s0; j--) stack.push(flat[j]);
    }
    kidStart[n] = nflat;
    if (pinned) for (const p of pinned) if (p >= 0 && p < cap) mark[p] = 0;
    // pass 2: widths, children before parents (reverse preorder); only the children pass 1
    // listed count, so children added since are left for the next layout
    for (let k = n - 1; k >= 0; k--) {
      if (++tick % SLICE === 0) yield;
      const id = order[k];
      let w = fold[id] ? 1 : 0;
      for (let j = kidStart[k], e = kidStart[k + 1]; j < e; j++) w += wid[flat[j]];
      wid[id] = w || 1;
    }
    // pass 3: positions, parents before children
    left[top] = 0;
    for (let k = 0; k < n; k++) {
      if (++tick % SLICE === 0) yield;
      const id = order[k];
      lx[id] = left[id] + wid[id] / 2;
      let x = left[id];
      for (let j = kidStart[k], e = kidStart[k + 1]; j < e; j++) { const c = flat[j]; left[c] = x; x += wid[c]; }
      if (fold[id]) foldX[id] = x + 0.5;
    }
    return { top, width: wid[top], nodes: n, maxDepth, minDepth: depth[top], collapsed, folds, order: order.subarray(0, n), lx, scope, fold, foldX };
  }
}

// A node with more children than this shows only some of its leaves (see layout()).
export const FAN = 12;

export function supportMask(s) {
  if (typeof s === 'number') return s & 63;
  if (typeof s !== 'string') return 0;
  let m = 0;
  for (let i = 0; i < 6 && i < s.length; i++) if (s[i] === '1') m |= 1 << i;
  return m;
}
export function maskString(m) {
  let s = '';
  for (let i = 0; i < 6; i++) s += (m >> i) & 1 ? '1' : '0';
  return s;
}
export { NONE };
