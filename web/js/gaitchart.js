// The gait chart (paper Fig. 13): one row per leg, one column per committed transition, as
// the planner classifies the legs (the plan's `gait`, the gait_row events; docs/api.md):
// support yellow (a broken leg still carrying load too), swing black, broken and lifted red,
// held up for want of a foothold grey. Columns are appended as steps commit; hovering a
// column shows that step, clicking it moves the playback there.

const COLOURS = { support: '#f2c200', broken_support: '#f2c200', swing: '#1b1b1b', broken: '#d32f2f', held: '#9e9e9e' };
const LEFT = 30, TOP = 6, BOTTOM = 16;

export class GaitChart {
  constructor(canvas, tip) {
    this.canvas = canvas;
    this.tip = tip;
    this.ctx = canvas.getContext('2d');
    this.columns = [];   // columns[k-1] = six phase names (support, broken_support, swing, held, broken) for transition k
    this.cursor = -1;    // highlighted transition (1-based), -1 for none
    this.hoverCol = -1;
    this.onPick = null;  // (k) => void
    this.describe = null; // (k) => text for the tooltip
    this.pending = false;
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
    this.bind();
  }
  resize() {
    const r = this.canvas.getBoundingClientRect();
    this.dpr = window.devicePixelRatio || 1;
    this.w = Math.max(1, Math.round(r.width)); this.h = Math.max(1, Math.round(r.height));
    this.canvas.width = Math.round(this.w * this.dpr); this.canvas.height = Math.round(this.h * this.dpr);
    this.invalidate();
  }
  invalidate() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => { this.pending = false; this.draw(); });
  }
  clear() { this.columns = []; this.cursor = -1; this.invalidate(); }
  set(columns) { this.columns = columns.map((c) => (c ? c.slice() : null)); this.invalidate(); }
  // Sets transition `index` (1-based); rows may arrive in order or fill a gap.
  put(index, legs) {
    while (this.columns.length < index - 1) this.columns.push(null);
    this.columns[index - 1] = legs.slice();
    this.invalidate();
  }
  truncate(n) { if (this.columns.length > n) { this.columns.length = n; this.invalidate(); } }
  setCursor(k) { if (k !== this.cursor) { this.cursor = k; this.invalidate(); } }
  // Per leg, the cell values (test hook and exports).
  rows() {
    return Array.from({ length: 6 }, (_, i) => this.columns.map((c) => (c ? c[i] : null)));
  }
  geometry() {
    const n = Math.max(1, this.columns.length);
    const avail = this.w - LEFT - 8;
    const cw = Math.min(18, avail / n);
    const rh = (this.h - TOP - BOTTOM) / 6;
    return { cw, rh, n };
  }
  colAt(x) {
    const { cw } = this.geometry();
    const k = Math.floor((x - LEFT) / cw);
    return k >= 0 && k < this.columns.length ? k + 1 : -1;
  }

  draw() {
    const ctx = this.ctx;
    ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    this.paint(ctx, this.w, this.h, this.cursor, this.hoverCol);
  }

  // The exported picture of the chart: the same cells and colours as the page (held up
  // grey, broken red), with a title and a legend, as a PNG blob.
  picture(title, { width = 1400, height = 360 } = {}) {
    const cv = document.createElement('canvas');
    const scale = 2, top = 30, bottom = 26;
    cv.width = width * scale; cv.height = height * scale;
    const ctx = cv.getContext('2d');
    ctx.setTransform(scale, 0, 0, scale, 0, 0);
    ctx.fillStyle = '#fff'; ctx.fillRect(0, 0, width, height);
    ctx.fillStyle = '#1b1b1b'; ctx.font = 'bold 13px "DejaVu Sans", sans-serif'; ctx.textBaseline = 'middle'; ctx.textAlign = 'left';
    ctx.fillText(title, 8, top / 2);
    ctx.translate(0, top);
    this.paint(ctx, width, height - top - bottom, -1, -1);
    // legend
    ctx.translate(0, height - top - bottom);
    let x = LEFT;
    ctx.font = '11px "DejaVu Sans", sans-serif'; ctx.textAlign = 'left';
    for (const [name, key] of [['support', 'support'], ['swing', 'swing'], ['broken', 'broken'], ['held up (no foothold)', 'held']]) {
      ctx.fillStyle = COLOURS[key]; ctx.fillRect(x, 8, 12, 10);
      ctx.fillStyle = '#333'; ctx.fillText(name, x + 16, 13);
      x += 28 + ctx.measureText(name).width;
    }
    return new Promise((res, rej) => cv.toBlob((b) => (b ? res(b) : rej(new Error('the gait chart could not be drawn'))), 'image/png'));
  }

  paint(ctx, W, H, cursor, hover) {
    const saved = [this.w, this.h];
    [this.w, this.h] = [W, H];
    try { this.paintCells(ctx, cursor, hover); } finally { [this.w, this.h] = saved; }
  }

  paintCells(ctx, cursor, hover) {
    ctx.fillStyle = '#fff'; ctx.fillRect(0, 0, this.w, this.h);
    const { cw, rh } = this.geometry();
    ctx.font = 'bold 10px "DejaVu Sans", sans-serif'; ctx.textBaseline = 'middle'; ctx.textAlign = 'right';
    for (let i = 0; i < 6; i++) {
      ctx.fillStyle = '#444';
      ctx.fillText('L' + (i + 1), LEFT - 6, TOP + rh * (i + 0.5));
    }
    ctx.fillStyle = '#f3f4f6';
    ctx.fillRect(LEFT, TOP, this.w - LEFT - 8, rh * 6);
    const gap = cw >= 5 ? 1 : 0;
    for (let k = 0; k < this.columns.length; k++) {
      const c = this.columns[k];
      if (!c) continue;
      const x = LEFT + k * cw;
      for (let i = 0; i < 6; i++) {
        ctx.fillStyle = COLOURS[c[i]] || '#999';
        ctx.fillRect(x, TOP + i * rh + 1, Math.max(1, cw - gap), rh - 2);
      }
    }
    // the playback cursor and the hovered column
    const mark = (k, colour, width) => {
      if (k < 1 || k > this.columns.length) return;
      ctx.strokeStyle = colour; ctx.lineWidth = width;
      ctx.strokeRect(LEFT + (k - 1) * cw - 0.5, TOP - 0.5, Math.max(2, cw) + 1, rh * 6 + 1);
    };
    mark(hover, 'rgba(36,99,214,0.7)', 1.5);
    mark(cursor, '#2463d6', 2);
    // step axis
    ctx.fillStyle = '#5f6b7a'; ctx.font = '9px "DejaVu Sans", sans-serif'; ctx.textAlign = 'center'; ctx.textBaseline = 'top';
    const every = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000].find((e) => e * cw >= 24) || 1000;
    for (let k = every; k <= this.columns.length; k += every) {
      ctx.fillText(String(k), LEFT + (k - 0.5) * cw, TOP + rh * 6 + 3);
    }
    if (!this.columns.length) {
      ctx.fillStyle = '#8a94a3'; ctx.font = '11px "DejaVu Sans", sans-serif'; ctx.textBaseline = 'middle';
      ctx.fillText('The gait chart fills in as steps are committed.', LEFT + (this.w - LEFT) / 2, TOP + rh * 3);
    }
  }

  bind() {
    const c = this.canvas;
    c.addEventListener('pointermove', (e) => {
      const k = this.colAt(e.offsetX);
      if (k !== this.hoverCol) { this.hoverCol = k; this.invalidate(); }
      if (k > 0) {
        const col = this.columns[k - 1];
        const lines = [`step ${k}`];
        if (col) lines.push(col.map((v, i) => `L${i + 1} ${v}`).join('  '));
        if (this.describe) { const d = this.describe(k); if (d) lines.push(d); }
        this.tip.textContent = lines.join('\n');
        this.tip.hidden = false;
        const x = Math.min(e.offsetX + 12, this.w - this.tip.offsetWidth - 4);
        this.tip.style.left = Math.max(0, x) + 'px';
        this.tip.style.top = Math.max(0, e.offsetY - this.tip.offsetHeight - 8) + 'px';
      } else this.tip.hidden = true;
    });
    c.addEventListener('pointerleave', () => { this.hoverCol = -1; this.tip.hidden = true; this.invalidate(); });
    c.addEventListener('click', (e) => { const k = this.colAt(e.offsetX); if (k > 0 && this.onPick) this.onPick(k); });
  }
}
