// The search tree on a canvas: one pixel-buffer pass draws every edge and node (no DOM,
// no path object per node), then a few vector overlays mark what a student should look at:
// the search root, the committed path, Fast-MCTS's master branch, the phase of the current
// iteration (selected path with UCB terms, expanded node, backup values) and the clicked
// node. Node size grows with visits; colour maps the value (blue low, red high).
import { NONE } from './tree.js';
import { depthBelowRoot, fixedD } from './caption.js';

const STOPS = [[0x3b, 0x4c, 0xc0], [0x8d, 0xb0, 0xfe], [0xdd, 0xdd, 0xdd], [0xf4, 0x98, 0x7a], [0xb4, 0x04, 0x26]];
const LUT = new Uint32Array(256), LUT_DIM = new Uint32Array(256);
for (let k = 0; k < 256; k++) {
  const t = (k / 255) * (STOPS.length - 1), i = Math.min(STOPS.length - 2, Math.floor(t)), f = t - i;
  const c = [0, 1, 2].map((j) => Math.round(STOPS[i][j] + (STOPS[i + 1][j] - STOPS[i][j]) * f));
  LUT[k] = (255 << 24) | (c[2] << 16) | (c[1] << 8) | c[0];
  const d = c.map((v) => Math.round(v * 0.3 + 255 * 0.7));
  LUT_DIM[k] = (255 << 24) | (d[2] << 16) | (d[1] << 8) | d[0];
}
export const valueColour = (t) => {
  const k = Math.max(0, Math.min(255, Math.round(t * 255)));
  const v = LUT[k];
  return `rgb(${v & 255},${(v >> 8) & 255},${(v >> 16) & 255})`;
};
const EDGE = (255 << 24) | (0xc8 << 16) | (0xc2 << 8) | 0xbc;
const EDGE_DIM = (255 << 24) | (0xec << 16) | (0xea << 8) | 0xe8;
const BG = (255 << 24) | (0xfd << 16) | (0xfc << 8) | 0xfb;
// Above this many nodes the tree is laid out and drawn at a cadence while it streams.
const BIG = 20000;
// Main-thread time a sliced layout takes per frame (ms).
const SLICE_MS = 6;
const FOLD = (255 << 24) | (0x8a << 16) | (0x80 << 8) | 0x78;

export class TreeView {
  constructor(canvas, store) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.store = store;
    this.scope = 'root';
    this.autoFit = true;
    this.tx = 0; this.ty = 0; this.kx = 1; this.ky = 30;
    this.lay = null; this.layKey = '';
    this.hl = {};          // highlights: select {path, ucb}, expanded, backup {path, values, old}, rollout
    this.selected = NONE;  // clicked node
    this.hover = NONE;
    this.onSelect = null;
    this.stats = { layoutMs: 0, drawMs: 0, frames: 0 };
    this.pending = false;
    this.img = null;
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
    this.bindInput();
  }

  resize() {
    const r = this.canvas.getBoundingClientRect();
    this.dpr = window.devicePixelRatio || 1;
    this.w = Math.max(1, Math.round(r.width)); this.h = Math.max(1, Math.round(r.height));
    this.canvas.width = Math.round(this.w * this.dpr); this.canvas.height = Math.round(this.h * this.dpr);
    this.img = null;
    this.invalidate();
  }
  invalidate() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => { this.pending = false; this.draw(); });
  }
  // How often a big tree (over BIG nodes) is laid out and drawn while it streams: every
  // 120 ms, or every six layout times when a layout takes longer, so that layout and
  // drawing take a small share of the main thread.
  cadence() { return Math.max(120, 6 * (this.stats.layoutMs || 0)); }
  // The tree's data changed (a batch of events). A big tree redraws with its layout's
  // cadence only: between layouts its new nodes would not show anyway, and the values'
  // colours can wait as long. Pan, zoom, hover and clicks call invalidate() and redraw at
  // the next frame.
  invalidateData() {
    if (this.store.count <= BIG) { this.invalidate(); return; }
    const wait = this.cadence() - (performance.now() - (this.drawnAt || 0));
    if (wait <= 0) { this.invalidate(); return; }
    if (!this.dataTimer) this.dataTimer = setTimeout(() => { this.dataTimer = null; this.invalidate(); }, wait);
  }
  setScope(s) { this.scope = s; this.layKey = ''; this.autoFit = true; this.invalidate(); }
  set emptyText(t) { if (t !== this._emptyText) { this._emptyText = t; this.invalidate(); } }
  get emptyText() { return this._emptyText; }
  fit() { this.autoFit = true; this.invalidate(); }

  topNode() {
    const s = this.store;
    if (this.scope === 'root' && s.has(s.root)) return s.root;
    return s.has(s.treeRoot) ? s.treeRoot : s.root;
  }
  ensureLayout() {
    const key = this.store.structVersion + ':' + this.scope + ':' + this.topNode();
    const top = this.topNode();
    const sameTop = this.lay && this.lay.top === top && this.layScope === this.scope;
    // a sliced layout in progress: advance it for a few ms per frame, show it when done
    if (this.job) {
      if (!sameTop) this.job = null; // superseded: lay out at once below
      else if (this.job.step(SLICE_MS)) { this.adopt(this.job.result, this.jobKey); this.job = null; }
      else this.invalidate();
    }
    if (!this.job && (key !== this.layKey || !this.lay)) {
      // While a big tree streams in, lay it out at most every cadence() ms, in slices of a
      // few ms per frame (the nodes added in between appear with the next layout). A new
      // top, a small tree or a first layout is laid out at once. Pan, zoom and value
      // changes redraw at once.
      const now = performance.now();
      const every = this.cadence();
      const big = sameTop && this.store.count > BIG;
      if (big && now - (this.layAt || 0) < every) {
        if (!this.relayTimer) this.relayTimer = setTimeout(() => { this.relayTimer = null; this.invalidate(); }, every + 10 - (now - (this.layAt || 0)));
      } else if (big) {
        this.job = this.store.layoutJob(top, this.pinned(), this.lay);
        this.jobKey = key;
        this.layAt = now;
        if (this.job.step(SLICE_MS)) { this.adopt(this.job.result, key); this.job = null; } else this.invalidate();
      } else {
        this.layAt = now;
        this.adopt(this.store.layout(top, this.pinned(), this.lay), key);
      }
    }
    if (this.autoFit) this.doFit();
    return this.lay;
  }
  // Puts a finished layout on screen. Zoomed or panned by hand and the top moved (the
  // sliding root slid, a new search began): keep the zoom and put the new top where the
  // old one was on screen, so the view follows the search root instead of staring at where
  // it used to be.
  adopt(L, key) {
    const follow = !this.autoFit && this.lay && this.lay.top !== L.top && this.store.has(this.lay.top) && this.lay.scope[this.lay.top];
    const oldX = follow ? this.px(this.lay.top) : 0, oldY = follow ? this.py(this.lay.top) : 0;
    this.lay = L;
    if (follow) { this.tx += oldX - this.px(L.top); this.ty += oldY - this.py(L.top); }
    this.layKey = key;
    this.layScope = this.scope;
    this.stats.layoutMs = L.ms;
  }
  // Nodes a fold must not hide: the phase highlights and the clicked node.
  pinned() {
    const h = this.hl || {}, p = new Set();
    if (h.select && h.select.path) for (const id of h.select.path) p.add(id);
    if (h.expanded !== undefined) p.add(h.expanded);
    if (h.rollout !== undefined) p.add(h.rollout);
    if (this.selected !== NONE) for (let a = this.selected; a !== NONE; a = this.store.parent[a]) p.add(a);
    return p;
  }
  doFit() {
    const L = this.lay, W = this.w * this.dpr, H = this.h * this.dpr, pad = 14 * this.dpr;
    const levels = Math.max(1, L.maxDepth - L.minDepth);
    this.kx = L.width > 0 ? (W - 2 * pad) / L.width : 1;
    // the whole height of the panel between the statistics line on top and the value
    // legend and the scope menu at the bottom (obstacles(): no node is drawn under them);
    // a shallow tree's levels stop at 120 px apart
    const ob = this.obstacles();
    const top = Math.max(pad + 8 * this.dpr, ...ob.filter((b) => b.y < H / 2).map((b) => b.y + b.h + 10 * this.dpr));
    const bottom = Math.max(pad, ...ob.filter((b) => b.y >= H / 2).map((b) => H - b.y + 10 * this.dpr));
    this.ky = Math.min(120 * this.dpr, Math.max(1, H - top - bottom) / levels);
    this.tx = pad; this.ty = top - L.minDepth * this.ky;
  }
  // The panels drawn over the canvas (.tree-stats, .tree-legend, .tree-overlay), as device-px
  // rectangles of the canvas, with a margin of 3 px.
  obstacles() {
    const wrap = this.canvas.parentElement;
    if (!wrap) return [];
    const c = this.canvas.getBoundingClientRect(), d = this.dpr, m = 3;
    const out = [];
    for (const el of wrap.querySelectorAll('.tree-stats, .tree-legend, .tree-overlay')) {
      const r = el.getBoundingClientRect();
      if (!r.width || !r.height) continue;
      out.push({ x: (r.left - c.left - m) * d, y: (r.top - c.top - m) * d, w: (r.width + 2 * m) * d, h: (r.height + 2 * m) * d });
    }
    return out;
  }
  // Device-pixel position of a node.
  px(id) { return this.tx + this.lay.lx[id] * this.kx; }
  py(id) { return this.ty + this.store.depth[id] * this.ky; }
  // Node radius in device px: a base that grows with the spacing of the leaves (so a small
  // tree has visible nodes), plus a term in log(visits).
  base() { return Math.max(0, Math.min(4 * this.dpr, this.kx * 0.22)); }
  radius0() { const b = this.base(); return Math.floor(b + Math.log2(3) * (0.5 * this.dpr + b * 0.25)); } // visits <= 2
  radius(id) {
    const b = this.base();
    return Math.min(10 * this.dpr, Math.floor(b + Math.log2(1 + this.store.visits[id]) * (0.5 * this.dpr + b * 0.25)));
  }

  draw() {
    const t0 = performance.now();
    const W = this.canvas.width, H = this.canvas.height;
    if (!this.img || this.img.width !== W || this.img.height !== H) {
      this.img = this.ctx.createImageData(W, H);
      this.buf = new Uint32Array(this.img.data.buffer);
    }
    const buf = this.buf;
    const T = [performance.now()];
    buf.fill(BG);
    const s = this.store;
    const L = s.count ? this.ensureLayout() : null;
    if (L && L.nodes) {
      const order = L.order, lx = L.lx, depth = s.depth;
      // all values equal (or none yet): the middle of the colour map
      const flat = !(s.vmax > s.vmin);
      const vmin = flat ? s.vmin - 0.5 : s.vmin, span = flat ? 1 : s.vmax - s.vmin;
      const inRoot = this.rootMembership(L);
      // edges as elbows: parent down to mid-level, one bar across its children, a stub down
      // to each child; a fan of k children costs about k * ky/2 + its width in pixels
      const half = this.ky / 2;
      const scope = L.scope, fold = L.fold;
      for (let k = 0; k < L.nodes; k++) {
        const id = order[k];
        if (s.first[id] === NONE) continue;
        // the shown children (a wide fan's folded leaves are not) and the fold slot
        let f = NONE, l = NONE;
        for (let c = s.first[id]; c !== NONE; c = s.next[c]) if (scope[c] === 1) { if (f === NONE) f = c; l = c; }
        const folded = fold[id] > 0;
        const col = inRoot && !inRoot[id] ? EDGE_DIM : EDGE;
        const x0 = this.tx + lx[id] * this.kx, y0 = this.ty + depth[id] * this.ky, ym = y0 + half;
        const xfold = folded ? this.tx + L.foldX[id] * this.kx : NaN;
        if (f === NONE && !folded) continue;
        vline(buf, W, H, x0, y0, ym, col);
        const xf = f !== NONE ? this.tx + lx[f] * this.kx : xfold, xl = folded ? xfold : this.tx + lx[l] * this.kx;
        hline(buf, W, H, Math.min(xf, x0), Math.max(xl, x0), ym, col);
        if (folded) fill(buf, W, H, xfold - 2 * this.dpr, ym + half - 2 * this.dpr, xfold + 2 * this.dpr, ym + half + 2 * this.dpr, FOLD);
        if (f === NONE) continue;
        if (this.kx >= 0.5) {
          for (let c = f; c !== NONE; c = s.next[c]) if (scope[c] === 1) vline(buf, W, H, this.tx + lx[c] * this.kx, ym, ym + half, inRoot && !inRoot[c] ? EDGE_DIM : EDGE);
        } else if (xl - xf < 1) {
          vline(buf, W, H, xf, ym, ym + half, col);
        } else {
          // sub-pixel spacing: the children's stubs merge into one band
          fill(buf, W, H, xf, ym, xl, ym + half, col);
        }
      }
      T.push(performance.now());
      // nodes: small first, then the big ones on top
      const big = [];
      const visits = s.visits, value = s.value, tx = this.tx, ty = this.ty, kx = this.kx, ky = this.ky;
      const lut = LUT, lutDim = LUT_DIM, scale = 255 / span;
      const rsmall = this.radius0();
      for (let k = 0; k < L.nodes; k++) {
        const id = order[k];
        const x = tx + lx[id] * kx, y = ty + depth[id] * ky;
        if (x < -10 || y < -10 || x > W + 10 || y > H + 10) continue;
        const v = visits[id];
        if (v >= 3 || rsmall > 0) { big.push(id); continue; }
        let c = v ? ((value[id] - vmin) * scale) | 0 : 0;
        c = c < 0 ? 0 : c > 255 ? 255 : c;
        const xi = x | 0, yi = y | 0;
        if (xi >= 0 && yi >= 0 && xi < W && yi < H) buf[yi * W + xi] = inRoot !== null && !inRoot[id] ? lutDim[c] : lut[c];
      }
      for (const id of big) {
        const r = this.radius(id);
        if (r >= 2) continue;
        const c = Math.max(0, Math.min(255, Math.round((value[id] - vmin) * scale)));
        dot(buf, W, H, this.px(id), this.py(id), r, (inRoot && !inRoot[id] ? LUT_DIM : LUT)[c]);
      }
      for (let k = big.length - 1; k >= 0; k--) if (this.radius(big[k]) < 2) big[k] = big[big.length - 1], big.pop();
      big.sort((a, b) => s.visits[a] - s.visits[b]);
      for (const id of big) {
        const c = Math.round(((s.value[id] - vmin) / span) * 255);
        disc(buf, W, H, this.px(id), this.py(id), this.radius(id), (inRoot && !inRoot[id] ? LUT_DIM : LUT)[Math.max(0, Math.min(255, c))]);
      }
    }
    T.push(performance.now());
    this.ctx.putImageData(this.img, 0, 0);
    T.push(performance.now());
    if (L && L.nodes) this.drawOverlays(L);
    else this.drawEmpty();
    T.push(performance.now());
    this.sect = T.map((t, k) => (k ? t - T[k - 1] : 0)).slice(1);
    this.stats.drawMs = performance.now() - t0;
    this.drawnAt = performance.now();
    this.stats.frames++;
    if (this.onDrawn) this.onDrawn();
  }

  // Nodes inside the current search root's subtree (for dimming the rest in "whole tree").
  rootMembership(L) {
    const s = this.store;
    if (this.scope !== 'all' || !s.has(s.root) || s.root === L.top) return null;
    if (!this.memb || this.memb.key !== this.layKey) {
      const m = new Uint8Array(s.maxId + 1);
      const stack = [s.root];
      while (stack.length) {
        const id = stack.pop(); m[id] = 1;
        for (let c = s.first[id]; c !== NONE; c = s.next[c]) stack.push(c);
      }
      this.memb = { key: this.layKey, m };
    }
    return this.memb.m;
  }

  drawEmpty() {
    const ctx = this.ctx;
    this.placed = [];
    ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    ctx.fillStyle = '#8a94a3'; ctx.font = '12px "DejaVu Sans", sans-serif'; ctx.textAlign = 'center';
    ctx.fillText(this.emptyText || 'No search tree yet: run or step a search method.', this.w / 2, this.h / 2);
    ctx.textAlign = 'left';
  }

  drawOverlays(L) {
    const ctx = this.ctx, s = this.store, d = this.dpr;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    const P = (id) => [this.px(id), this.py(id)];
    const polyline = (ids, colour, width) => {
      const pts = ids.filter((id) => s.has(id) && L.scope[id] === 1);
      if (pts.length < 1) return;
      ctx.beginPath();
      pts.forEach((id, k) => { const [x, y] = P(id); if (k) ctx.lineTo(x, y); else ctx.moveTo(x, y); });
      ctx.strokeStyle = colour; ctx.lineWidth = width * d; ctx.lineJoin = 'round'; ctx.stroke();
    };
    const ring = (id, colour, extra = 3, width = 2) => {
      if (!s.has(id) || L.scope[id] !== 1) return;
      const [x, y] = P(id);
      ctx.beginPath(); ctx.arc(x, y, this.radius(id) + extra * d, 0, Math.PI * 2);
      ctx.strokeStyle = colour; ctx.lineWidth = width * d; ctx.stroke();
    };
    // Labels are collected, then placed (placeLabels) so that none covers another.
    const labels = [];
    const label = (id, text, colour, dy = -8, priority = 1) => {
      if (!s.has(id) || L.scope[id] !== 1) return;
      labels.push({ id, text, colour, dy, priority });
    };
    // committed path (tree root to the search root)
    if (this.scope === 'all' && s.has(s.root) && s.root !== s.treeRoot) polyline(s.pathFromRoot(s.root), '#263238', 2.5);
    if (s.masterBranch.length) polyline(s.masterBranch, 'rgba(239,108,0,0.85)', 3);
    const h = this.hl;
    if (h.select && h.select.path) {
      polyline(h.select.path, 'rgba(36,99,214,0.9)', 3);
      if (h.select.path.length <= 14) {
        h.select.path.slice(1).forEach((id, k) => {
          const u = h.select.shown && h.select.shown[k] !== undefined ? h.select.shown[k] : h.select.ucb[k];
          label(id, `UCB ${fixedD(u, (h.select.digits && h.select.digits[k]) || 3)}`, '#1b50b3');
        });
      }
    }
    if (h.expanded !== undefined && h.expanded !== NONE) { ring(h.expanded, '#2e7d32', 4, 2.5); label(h.expanded, 'new', '#2e7d32', 14); }
    if (h.rollout !== undefined && h.rollout !== NONE) ring(h.rollout, '#7b1fa2', 6, 1.5);
    if (h.backup && h.backup.path) {
      polyline(h.backup.path, 'rgba(198,40,40,0.75)', 2.5);
      if (h.backup.path.length <= 14) {
        h.backup.path.forEach((id, k) => {
          const old = h.backup.old ? h.backup.old[k] : undefined;
          const nv = h.backup.values[k];
          label(id, old === undefined || old === null ? `→ ${fmt(nv)}` : `${fmt(old)} → ${fmt(nv)}`, '#b71c1c', 16);
        });
      }
    }
    // fold counts where a fold slot is wide enough to read
    if (L && L.folds.length && this.kx >= 18 * d) {
      ctx.font = `${9 * d}px "DejaVu Sans", sans-serif`; ctx.fillStyle = '#6b625a'; ctx.textAlign = 'center';
      for (const id of L.folds.slice(0, 300)) {
        const x = this.tx + L.foldX[id] * this.kx, y = this.ty + (s.depth[id] + 1) * this.ky + 12 * d;
        if (x > -20 && x < this.canvas.width + 20 && y > 0 && y < this.canvas.height + 10) ctx.fillText(`+${L.fold[id]}`, x, y);
      }
      ctx.textAlign = 'left';
    }
    ring(s.root, '#111', 4, 2);
    if (this.selected !== NONE) {
      polyline(s.pathFromRoot(this.selected, this.topNode()), 'rgba(173,20,87,0.8)', 2);
      ring(this.selected, '#ad1457', 5, 2.5);
    }
    if (this.hover !== NONE && s.has(this.hover) && L.scope[this.hover] === 1) {
      const n = s.node(this.hover);
      label(this.hover, `#${n.id}  n=${n.visits}  v=${fmt(n.value)}  depth ${depthBelowRoot(this.store, n.id) ?? '—'}  ${n.support}`, '#111', -12, 0);
    }
    this.placeLabels(labels);
  }

  // Draws the labels without overlap: the hovered node's first, then the phase labels in
  // path order. Each tries its place beside its node, then above and below it; a label
  // with no free place is left out (hovering its node shows that node's numbers).
  // this.placed: the drawn labels' rectangles in CSS px of the canvas (the test hook's).
  placeLabels(labels) {
    const ctx = this.ctx, d = this.dpr, W = this.canvas.width, H = this.canvas.height;
    ctx.font = `${10 * d}px "DejaVu Sans", sans-serif`;
    // the statistics, the value legend and the scope menu are drawn over the canvas: no
    // label goes under them
    const boxes = this.obstacles();
    const free = (b) => boxes.every((o) => b.x + b.w <= o.x || o.x + o.w <= b.x || b.y + b.h <= o.y || o.y + o.h <= b.y);
    const order = labels.map((l, k) => [l, k]).sort((a, b) => a[0].priority - b[0].priority || a[1] - b[1]).map((p) => p[0]);
    this.placed = [];
    for (const l of order) {
      const x = this.px(l.id), y = this.py(l.id);
      const w = ctx.measureText(l.text).width + 6 * d, h = 13 * d;
      const lx = Math.max(2 * d, Math.min(x + 5 * d, W - w - 2 * d));
      let box = null;
      for (const dy of [l.dy, l.dy - 14, l.dy + 14, l.dy - 28, l.dy + 28]) {
        const top = Math.max(0, Math.min(H - h, y + dy * d - 10 * d));
        const b = { x: lx, y: top, w, h };
        if (free(b)) { box = b; break; }
      }
      if (!box) continue;
      boxes.push(box);
      ctx.fillStyle = 'rgba(255,255,255,0.9)';
      ctx.fillRect(box.x, box.y, box.w, box.h);
      ctx.fillStyle = l.colour; ctx.fillText(l.text, box.x + 3 * d, box.y + 10 * d);
      this.placed.push({ id: l.id, text: l.text, x: box.x / d, y: box.y / d, w: box.w / d, h: box.h / d });
    }
  }

  // Nearest node to a CSS-pixel point, within 10 px.
  pick(cx, cy) {
    if (!this.lay) return NONE;
    const x = cx * this.dpr, y = cy * this.dpr, s = this.store;
    let best = NONE, bd = (10 * this.dpr) ** 2;
    const o = this.lay.order;
    for (let k = 0; k < this.lay.nodes; k++) {
      const id = o[k];
      const dx = this.tx + this.lay.lx[id] * this.kx - x, dy = this.ty + s.depth[id] * this.ky - y;
      const dd = dx * dx + dy * dy - this.radius(id) ** 2;
      if (dd < bd) { bd = dd; best = id; }
    }
    return best;
  }

  bindInput() {
    const c = this.canvas;
    let drag = null;
    c.addEventListener('wheel', (e) => {
      e.preventDefault();
      const f = Math.exp(-e.deltaY * 0.0015);
      const x = e.offsetX * this.dpr, y = e.offsetY * this.dpr;
      this.autoFit = false;
      this.tx = x - (x - this.tx) * f; this.kx *= f;
      if (!e.shiftKey) { this.ty = y - (y - this.ty) * f; this.ky *= f; }
      this.invalidate();
    }, { passive: false });
    c.addEventListener('pointerdown', (e) => { drag = { x: e.offsetX, y: e.offsetY, moved: false }; c.setPointerCapture(e.pointerId); });
    c.addEventListener('pointermove', (e) => {
      if (drag) {
        const dx = e.offsetX - drag.x, dy = e.offsetY - drag.y;
        if (Math.abs(dx) + Math.abs(dy) > 3) drag.moved = true;
        if (drag.moved) {
          this.autoFit = false;
          this.tx += dx * this.dpr; this.ty += dy * this.dpr;
          drag.x = e.offsetX; drag.y = e.offsetY;
          this.invalidate();
        }
        return;
      }
      const id = this.pick(e.offsetX, e.offsetY);
      if (id !== this.hover) { this.hover = id; this.invalidate(); }
    });
    c.addEventListener('pointerup', (e) => {
      if (drag && !drag.moved) {
        const id = this.pick(e.offsetX, e.offsetY);
        this.selected = id;
        if (this.onSelect) this.onSelect(id);
        this.invalidate();
      }
      drag = null;
    });
    c.addEventListener('pointerleave', () => { if (this.hover !== NONE) { this.hover = NONE; this.invalidate(); } });
    c.addEventListener('dblclick', () => this.fit());
  }
}

function fmt(v) { return v === undefined || v === null ? '—' : Number(v).toFixed(3); }

// Pixel-buffer primitives (device pixels, opaque colours as 0xAABBGGRR).
function dot(buf, W, H, x, y, r, col) {
  const xi = x | 0, yi = y | 0;
  if (r <= 0) { if (xi >= 0 && yi >= 0 && xi < W && yi < H) buf[yi * W + xi] = col; return; }
  for (let yy = Math.max(0, yi - r); yy <= Math.min(H - 1, yi + r); yy++)
    for (let xx = Math.max(0, xi - r); xx <= Math.min(W - 1, xi + r); xx++) buf[yy * W + xx] = col;
}
function disc(buf, W, H, x, y, r, col) {
  const xi = Math.round(x), yi = Math.round(y), rr = r * r + r;
  const dark = ((col & 0xfefefe) >> 1) | (255 << 24);
  for (let dy = -r - 1; dy <= r + 1; dy++) {
    const yy = yi + dy; if (yy < 0 || yy >= H) continue;
    for (let dx = -r - 1; dx <= r + 1; dx++) {
      const xx = xi + dx; if (xx < 0 || xx >= W) continue;
      const d2 = dx * dx + dy * dy;
      if (d2 <= rr) buf[yy * W + xx] = col;
      else if (d2 <= (r + 1) * (r + 1) + r + 1) buf[yy * W + xx] = dark;
    }
  }
}
function vline(buf, W, H, x, y0, y1, col) {
  const xi = x | 0;
  if (xi < 0 || xi >= W) return;
  const a = Math.max(0, y0 | 0), b = Math.min(H - 1, y1 | 0);
  for (let y = a; y <= b; y++) buf[y * W + xi] = col;
}
function hline(buf, W, H, x0, x1, y, col) {
  const yi = y | 0;
  if (yi < 0 || yi >= H) return;
  const a = Math.max(0, x0 | 0), b = Math.min(W - 1, x1 | 0);
  if (a <= b) buf.fill(col, yi * W + a, yi * W + b + 1);
}
function fill(buf, W, H, x0, y0, x1, y1, col) {
  const a = Math.max(0, y0 | 0), b = Math.min(H - 1, y1 | 0);
  for (let y = a; y <= b; y++) hline(buf, W, H, x0, x1, y, col);
}
function line(buf, W, H, x0, y0, x1, y1, col) {
  if ((x0 < 0 && x1 < 0) || (y0 < 0 && y1 < 0) || (x0 >= W && x1 >= W) || (y0 >= H && y1 >= H)) return;
  // Liang-Barsky clip to the buffer, so a zoomed-in edge costs only its visible pixels
  let t0 = 0, t1 = 1;
  const ddx = x1 - x0, ddy = y1 - y0;
  const clip = (p, q) => {
    if (p === 0) return q >= 0;
    const r = q / p;
    if (p < 0) { if (r > t1) return false; if (r > t0) t0 = r; } else { if (r < t0) return false; if (r < t1) t1 = r; }
    return true;
  };
  if (!clip(-ddx, x0) || !clip(ddx, W - 1 - x0) || !clip(-ddy, y0) || !clip(ddy, H - 1 - y0)) return;
  let xa = (x0 + t0 * ddx) | 0, ya = (y0 + t0 * ddy) | 0;
  const xb = (x0 + t1 * ddx) | 0, yb = (y0 + t1 * ddy) | 0;
  const dx = Math.abs(xb - xa), dy = -Math.abs(yb - ya);
  const sx = xa < xb ? 1 : -1, sy = ya < yb ? 1 : -1;
  let err = dx + dy;
  for (;;) {
    if (xa >= 0 && ya >= 0 && xa < W && ya < H) buf[ya * W + xa] = col;
    if (xa === xb && ya === yb) break;
    const e2 = 2 * err;
    if (e2 >= dy) { err += dy; xa += sx; }
    if (e2 <= dx) { err += dx; ya += sy; }
  }
}
