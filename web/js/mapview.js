// The map canvas: a top-down view in metres (x right, y up) with pan, zoom and metre axes.
// It draws the terrain from a MapDoc (cached in an offscreen layer until the map or the
// view changes) and then every overlay layer registered with addLayer(fn(ctx, view)).

const AXIS = 26; // px reserved for the axis labels (left and bottom)

export class MapView {
  constructor(canvas, doc) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.doc = doc;
    this.scale = 60;  // px per m
    this.cx = 4; this.cy = 0; // world point at the centre of the plot area
    this.layers = [];
    this.dpr = 1;
    this.w = 0; this.h = 0;
    this.cache = null; this.cacheKey = '';
    this.pending = false;
    this.fitted = false;
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
  }
  addLayer(fn) { this.layers.push(fn); }

  resize() {
    const r = this.canvas.getBoundingClientRect();
    this.dpr = window.devicePixelRatio || 1;
    this.w = Math.max(1, Math.round(r.width));
    this.h = Math.max(1, Math.round(r.height));
    this.canvas.width = Math.round(this.w * this.dpr);
    this.canvas.height = Math.round(this.h * this.dpr);
    if (!this.fitted && this.w > 10) { this.fit(); this.fitted = true; }
    this.invalidate();
  }
  // Plot area in CSS px.
  get plot() { return { x: AXIS, y: 0, w: this.w - AXIS, h: this.h - AXIS }; }
  w2s(x, y) {
    const p = this.plot;
    return [p.x + p.w / 2 + (x - this.cx) * this.scale, p.y + p.h / 2 - (y - this.cy) * this.scale];
  }
  s2w(sx, sy) {
    const p = this.plot;
    return [(sx - p.x - p.w / 2) / this.scale + this.cx, -(sy - p.y - p.h / 2) / this.scale + this.cy];
  }
  fit() {
    const b = this.doc.map.bounds, p = this.plot;
    const mw = b.xmax - b.xmin, mh = b.ymax - b.ymin;
    this.scale = Math.max(1, Math.min((p.w - 16) / mw, (p.h - 16) / mh));
    this.cx = (b.xmin + b.xmax) / 2;
    this.cy = (b.ymin + b.ymax) / 2;
    this.invalidate();
  }
  zoomAt(sx, sy, factor) {
    const [wx, wy] = this.s2w(sx, sy);
    this.scale = Math.min(2000, Math.max(2, this.scale * factor));
    const [nx, ny] = this.s2w(sx, sy);
    this.cx += wx - nx; this.cy += wy - ny;
    this.invalidate();
  }
  panBy(dx, dy) {
    this.cx -= dx / this.scale; this.cy += dy / this.scale;
    this.invalidate();
  }
  invalidate() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => { this.pending = false; this.draw(); });
  }

  draw() {
    const ctx = this.ctx;
    ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    ctx.fillStyle = '#e9ecf0';
    ctx.fillRect(0, 0, this.w, this.h);
    this.drawTerrain();
    ctx.drawImage(this.cache, 0, 0, this.w, this.h);
    const p = this.plot;
    ctx.save();
    ctx.beginPath(); ctx.rect(p.x, p.y, p.w, p.h); ctx.clip();
    for (const fn of this.layers) {
      ctx.save();
      try { fn(ctx, this); } finally { ctx.restore(); }
    }
    ctx.restore();
    this.drawAxes();
  }

  drawTerrain() {
    const key = [this.doc.version, this.scale, this.cx, this.cy, this.w, this.h, this.dpr].join(',');
    if (this.cache && key === this.cacheKey) return;
    this.cacheKey = key;
    if (!this.cache) this.cache = document.createElement('canvas');
    const c = this.cache;
    c.width = Math.round(this.w * this.dpr); c.height = Math.round(this.h * this.dpr);
    const ctx = c.getContext('2d');
    ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    const m = this.doc.map, b = m.bounds, p = this.plot;
    ctx.save();
    ctx.beginPath(); ctx.rect(p.x, p.y, p.w, p.h); ctx.clip();
    // the bounds
    const [bx0, by0] = this.w2s(b.xmin, b.ymax), [bx1, by1] = this.w2s(b.xmax, b.ymin);
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(bx0, by0, bx1 - bx0, by1 - by0);
    // metre grid
    const step = niceStep(this.scale);
    ctx.strokeStyle = '#eef0f3'; ctx.lineWidth = 1;
    ctx.beginPath();
    const [wx0, wy1] = this.s2w(p.x, p.y), [wx1, wy0] = this.s2w(p.x + p.w, p.y + p.h);
    for (let x = Math.ceil(wx0 / step) * step; x <= wx1; x += step) {
      const [sx] = this.w2s(x, 0); ctx.moveTo(Math.round(sx) + 0.5, p.y); ctx.lineTo(Math.round(sx) + 0.5, p.y + p.h);
    }
    for (let y = Math.ceil(wy0 / step) * step; y <= wy1; y += step) {
      const [, sy] = this.w2s(0, y); ctx.moveTo(p.x, Math.round(sy) + 0.5); ctx.lineTo(p.x + p.w, Math.round(sy) + 0.5);
    }
    ctx.stroke();
    // regions (tint) and holes (hatched)
    ctx.fillStyle = 'rgba(120, 170, 110, 0.16)';
    ctx.strokeStyle = 'rgba(80, 140, 70, 0.55)';
    for (const r of m.regions) { this.shapePath(ctx, r); ctx.fill(); ctx.stroke(); }
    const hatch = hatchPattern(ctx);
    for (const h of m.holes) {
      this.shapePath(ctx, h);
      ctx.fillStyle = '#f6e4e4'; ctx.fill();
      ctx.fillStyle = hatch; ctx.fill();
      ctx.strokeStyle = '#c04848'; ctx.lineWidth = 1.2; ctx.stroke();
    }
    // footholds: grid points of the regions when they are far enough apart to see
    const t = this.doc.terrain();
    const res = m.resolution * this.scale;
    if (res >= 3) {
      ctx.fillStyle = '#6d7f69';
      const g = t.grid, s = res >= 8 ? 2 : 1;
      for (let k = 0; k < g.length; k += 2) {
        const [sx, sy] = this.w2s(g[k], g[k + 1]);
        if (sx < p.x - 2 || sy < -2 || sx > p.x + p.w + 2 || sy > p.h + 2) continue;
        ctx.fillRect(sx - s / 2, sy - s / 2, s, s);
      }
    }
    // explicit points
    const rpt = Math.max(2.2, Math.min(4, 0.03 * this.scale));
    ctx.fillStyle = '#1d3557';
    ctx.beginPath();
    const listed = this.doc.randomPoints ? m.points.concat(this.doc.randomPoints) : m.points;
    for (const q of listed) {
      const [sx, sy] = this.w2s(q[0], q[1]);
      if (sx < p.x - 5 || sy < -5 || sx > p.x + p.w + 5 || sy > p.h + 5) continue;
      ctx.moveTo(sx + rpt, sy); ctx.arc(sx, sy, rpt, 0, Math.PI * 2);
    }
    ctx.fill();
    ctx.strokeStyle = '#9aa3ad'; ctx.lineWidth = 1;
    ctx.strokeRect(bx0 + 0.5, by0 + 0.5, bx1 - bx0 - 1, by1 - by0 - 1);
    ctx.restore();
  }

  // A path for a map shape in screen space.
  shapePath(ctx, s) {
    ctx.beginPath();
    if (s.shape === 'rect') {
      const [x0, y0] = this.w2s(s.min[0], s.max[1]), [x1, y1] = this.w2s(s.max[0], s.min[1]);
      ctx.rect(x0, y0, x1 - x0, y1 - y0);
    } else if (s.shape === 'circle') {
      const [x, y] = this.w2s(s.center[0], s.center[1]);
      ctx.arc(x, y, s.radius * this.scale, 0, Math.PI * 2);
    } else {
      s.vertices.forEach((v, k) => {
        const [x, y] = this.w2s(v[0], v[1]);
        if (k) ctx.lineTo(x, y); else ctx.moveTo(x, y);
      });
      ctx.closePath();
    }
  }

  drawAxes() {
    const ctx = this.ctx, p = this.plot;
    ctx.fillStyle = '#f4f5f7';
    ctx.fillRect(0, 0, AXIS, this.h);
    ctx.fillRect(0, p.h, this.w, AXIS);
    ctx.strokeStyle = '#b8bec8'; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(AXIS - 0.5, 0); ctx.lineTo(AXIS - 0.5, p.h + 0.5); ctx.lineTo(this.w, p.h + 0.5); ctx.stroke();
    ctx.fillStyle = '#5f6b7a'; ctx.font = '10px "DejaVu Sans", sans-serif';
    const step = niceStep(this.scale);
    const [wx0, wy1] = this.s2w(p.x, p.y), [wx1, wy0] = this.s2w(p.x + p.w, p.y + p.h);
    const dec = step < 1 ? (step < 0.1 ? 2 : 1) : 0;
    ctx.textAlign = 'center'; ctx.textBaseline = 'top';
    ctx.beginPath();
    for (let x = Math.ceil(wx0 / step) * step; x <= wx1; x += step) {
      const [sx] = this.w2s(x, 0);
      ctx.moveTo(sx, p.h); ctx.lineTo(sx, p.h + 4);
      ctx.fillText(x.toFixed(dec), sx, p.h + 6);
    }
    ctx.textAlign = 'right'; ctx.textBaseline = 'middle';
    for (let y = Math.ceil(wy0 / step) * step; y <= wy1; y += step) {
      const [, sy] = this.w2s(0, y);
      ctx.moveTo(AXIS - 4, sy); ctx.lineTo(AXIS, sy);
      ctx.fillText(y.toFixed(dec), AXIS - 5, sy);
    }
    ctx.stroke();
    ctx.textAlign = 'left'; ctx.textBaseline = 'alphabetic';
    ctx.fillText('m', 3, p.h + 18);
  }
}

// Tick spacing in metres so that ticks are 60-150 px apart.
export function niceStep(scale) {
  const target = 80 / scale;
  const pow = Math.pow(10, Math.floor(Math.log10(target)));
  for (const f of [1, 2, 5, 10]) if (f * pow >= target) return f * pow;
  return 10 * pow;
}

let hatchCache = null;
function hatchPattern(ctx) {
  if (!hatchCache) {
    const c = document.createElement('canvas');
    c.width = 8; c.height = 8;
    const g = c.getContext('2d');
    g.strokeStyle = 'rgba(192, 72, 72, 0.45)'; g.lineWidth = 1.2;
    g.beginPath(); g.moveTo(0, 8); g.lineTo(8, 0); g.moveTo(-2, 2); g.lineTo(2, -2); g.moveTo(6, 10); g.lineTo(10, 6); g.stroke();
    hatchCache = c;
  }
  return ctx.createPattern(hatchCache, 'repeat');
}
