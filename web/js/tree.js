// The search tree as the client holds it: structure-of-arrays in growable typed arrays
// indexed by the server's node id (ids are arena indices, so they are dense), no object per
// node. Adding a node is O(depth): it links the node under its parent and keeps every
// ancestor's leaf count current; the layout (a tidy top-down layout where each subtree
// gets a width proportional to its leaves) is then one O(subtree) pass, run at most once
// per frame and only when something changed.

const NONE = -1;

export class TreeStore {
  constructor() { this.reset(); }

  reset() {
    this.cap = 0;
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
    this.leaves = f(Int32Array, this.leaves);
    this.lx = f(Float32Array, this.lx); // layout: centre of the node's interval, in leaf units
    this.inScope = f(Uint8Array, this.inScope);
    this.left = new Float64Array(cap);
    this.order = new Int32Array(cap);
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
    this.leaves[id] = 1;
    if (p === NONE || !this.present[p]) {
      if (this.treeRoot === NONE || p === NONE) this.treeRoot = id;
      if (this.root === NONE) this.root = id;
    } else {
      const hadChildren = this.first[p] !== NONE;
      if (hadChildren) this.next[this.last[p]] = id; else this.first[p] = id;
      this.last[p] = id;
      if (hadChildren) for (let a = p; a !== NONE; a = this.parent[a]) this.leaves[a]++;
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

  // Lays out the subtree of `top` (the search root, or the whole tree): fills lx for the
  // nodes in it and inScope. Returns {top, width (leaves), maxDepth, minDepth, nodes, order}
  // where order lists the laid-out ids in DFS order (parents before children).
  layout(top) {
    const t0 = performance.now();
    if (!this.has(top)) return { top, width: 0, nodes: 0, maxDepth: 0, minDepth: 0, order: new Int32Array(0), ms: 0 };
    this.inScope.fill(0, 0, this.maxId + 1);
    const order = this.order, left = this.left;
    let n = 0;
    const stack = [top];
    left[top] = 0;
    let maxDepth = this.depth[top];
    while (stack.length) {
      const id = stack.pop();
      order[n++] = id;
      this.inScope[id] = 1;
      this.lx[id] = left[id] + this.leaves[id] / 2;
      if (this.depth[id] > maxDepth) maxDepth = this.depth[id];
      // children left to right in the order they were added
      let x = left[id];
      for (let c = this.first[id]; c !== NONE; c = this.next[c]) { left[c] = x; x += this.leaves[c]; stack.push(c); }
    }
    return { top, width: this.leaves[top], nodes: n, maxDepth, minDepth: this.depth[top], order: order.subarray(0, n), ms: performance.now() - t0 };
  }
}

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
