// Map editing tools on the map canvas: pan, add footholds (click or brush), erase (brush;
// Shift+click deletes the shape under the cursor), rectangles and polygons as regions or
// holes, and moving the start and the goal. Middle or right drag pans with any tool and the
// wheel zooms. Every change goes through the MapDoc so it can be undone.
import { shapeContains, distToSegment } from './mapmodel.js';

const round = (v) => Math.round(v * 1000) / 1000; // mm: keeps saved maps small and exact

export class Editor {
  constructor(view, doc, ui) {
    this.view = view;
    this.doc = doc;
    this.ui = ui; // {message(text, kind), brush(), shapeKind(), changed(), canEdit(), legAt(world), toggleLeg(n), hover(world)}
    this.tool = 'pan';
    this.draft = null;   // rect being dragged, polygon being drawn
    this.cursor = null;  // world position under the mouse
    this.bind();
    view.addLayer((ctx, v) => this.drawOverlay(ctx, v));
  }
  setTool(t) {
    this.tool = t;
    this.draft = null;
    this.view.canvas.style.cursor = t === 'pan' ? 'grab' : 'crosshair';
    this.ui.changed();
    this.view.invalidate();
  }

  bind() {
    const c = this.view.canvas;
    let drag = null;
    c.addEventListener('contextmenu', (e) => e.preventDefault());
    c.addEventListener('wheel', (e) => {
      e.preventDefault();
      this.view.zoomAt(e.offsetX, e.offsetY, Math.exp(-e.deltaY * 0.0015));
    }, { passive: false });
    c.addEventListener('pointerdown', (e) => {
      c.focus();
      c.setPointerCapture(e.pointerId);
      const w = this.view.s2w(e.offsetX, e.offsetY);
      if (e.button === 1 || e.button === 2 || this.tool === 'pan') {
        drag = { kind: 'pan', x: e.offsetX, y: e.offsetY, moved: false, w };
        return;
      }
      if (!this.ui.canEdit()) { this.ui.message('The map is locked while a run is active: cancel it or wait for it to end.', 'error'); return; }
      switch (this.tool) {
        case 'point':
          this.doc.beginStroke('add footholds');
          drag = { kind: 'brush', last: null };
          this.brushAdd(w, drag);
          break;
        case 'erase':
          if (e.shiftKey) { this.deleteShapeAt(w); break; }
          this.doc.beginStroke('erase footholds');
          drag = { kind: 'erase' };
          this.erase(w);
          break;
        case 'rect':
          drag = { kind: 'rect' };
          this.draft = { kind: 'rect', a: w, b: w };
          break;
        case 'polygon':
          if (!this.draft) this.draft = { kind: 'polygon', vertices: [] };
          // a click near the first vertex closes the polygon
          if (this.draft.vertices.length >= 3) {
            const [fx, fy] = this.view.w2s(...this.draft.vertices[0]);
            if (Math.hypot(fx - e.offsetX, fy - e.offsetY) < 8) { this.closePolygon(); break; }
          }
          this.draft.vertices.push([round(w[0]), round(w[1])]);
          break;
        case 'start':
        case 'goal':
          drag = { kind: this.tool, first: true };
          this.moveMarker(this.tool, w, true);
          break;
        default:
      }
      this.view.invalidate();
    });
    c.addEventListener('pointermove', (e) => {
      const w = this.view.s2w(e.offsetX, e.offsetY);
      this.cursor = w;
      this.ui.hover(w, e);
      if (drag) {
        if (drag.kind === 'pan') {
          const dx = e.offsetX - drag.x, dy = e.offsetY - drag.y;
          if (Math.abs(dx) + Math.abs(dy) > 2) drag.moved = true;
          this.view.panBy(dx, dy);
          drag.x = e.offsetX; drag.y = e.offsetY;
        } else if (drag.kind === 'brush') this.brushAdd(w, drag);
        else if (drag.kind === 'erase') this.erase(w);
        else if (drag.kind === 'rect') this.draft.b = w;
        else if (drag.kind === 'start' || drag.kind === 'goal') this.moveMarker(drag.kind, w, false);
      }
      this.view.invalidate();
    });
    c.addEventListener('pointerup', (e) => {
      if (!drag) return;
      if (drag.kind === 'pan' && !drag.moved && e.button === 0) {
        // a click with the pan tool on a leg toggles it broken
        const leg = this.ui.legAt(drag.w);
        if (leg) this.ui.toggleLeg(leg);
      }
      if (drag.kind === 'brush' || drag.kind === 'erase') { this.doc.endStroke(); this.ui.changed(); }
      if (drag.kind === 'rect') this.finishRect();
      if (drag.kind === 'start' || drag.kind === 'goal') { this.doc.endStroke(); this.ui.changed(); }
      drag = null;
      this.view.invalidate();
    });
    c.addEventListener('pointerleave', () => { this.cursor = null; this.ui.hover(null); this.view.invalidate(); });
    c.addEventListener('dblclick', () => { if (this.tool === 'polygon' && this.draft) this.closePolygon(); });
  }

  // Adds a point at w, and along a drag one every brush radius.
  brushAdd(w, drag) {
    const r = this.ui.brush();
    if (drag.last && Math.hypot(w[0] - drag.last[0], w[1] - drag.last[1]) < r) return;
    drag.last = w;
    const p = [round(w[0]), round(w[1])];
    const b = this.doc.map.bounds;
    if (p[0] < b.xmin || p[0] > b.xmax || p[1] < b.ymin || p[1] > b.ymax) {
      this.ui.message('A foothold must lie inside the map bounds.', 'error');
      return;
    }
    this.materialiseRandom();
    this.doc.stroke((m) => {
      if (m.points.some((q) => Math.hypot(q[0] - p[0], q[1] - p[1]) < 1e-6)) return false;
      m.points.push(p);
      return true;
    });
  }
  erase(w) {
    const r = this.ui.brush();
    this.materialiseRandom();
    this.doc.stroke((m) => {
      const before = m.points.length;
      m.points = m.points.filter((q) => Math.hypot(q[0] - w[0], q[1] - w[1]) > r);
      return m.points.length !== before;
    });
  }
  // A map that lists its footholds as `random {count, seed}` gets them listed explicitly
  // before a point edit, so the edit applies to what the user sees.
  materialiseRandom() {
    if (!this.doc.map.random || !this.doc.randomPoints) return;
    const pts = this.doc.randomPoints;
    this.doc.stroke((m) => { m.points = m.points.concat(pts.map((p) => [p[0], p[1]])); delete m.random; return true; });
  }
  deleteShapeAt(w) {
    const m = this.doc.map;
    for (const key of ['holes', 'regions']) {
      for (let i = m[key].length - 1; i >= 0; i--) {
        if (shapeContains(m[key][i], w, true)) {
          this.doc.apply(`delete ${key === 'holes' ? 'hole' : 'region'}`, (d) => { d[key].splice(i, 1); });
          this.ui.changed();
          return;
        }
      }
    }
    this.ui.message('No shape under the cursor (Shift+click inside a region or hole to delete it).', 'info');
  }
  finishRect() {
    const { a, b } = this.draft;
    this.draft = null;
    const min = [round(Math.min(a[0], b[0])), round(Math.min(a[1], b[1]))];
    const max = [round(Math.max(a[0], b[0])), round(Math.max(a[1], b[1]))];
    if (max[0] - min[0] < 0.02 || max[1] - min[1] < 0.02) {
      this.ui.message('Drag to draw a rectangle (it must be at least 2 cm on each side).', 'info');
      return;
    }
    this.addShape({ shape: 'rect', min, max });
  }
  closePolygon() {
    const v = this.draft.vertices;
    this.draft = null;
    // drop a duplicate last vertex from the double-click
    while (v.length >= 2 && Math.hypot(v[v.length - 1][0] - v[v.length - 2][0], v[v.length - 1][1] - v[v.length - 2][1]) < 1e-3) v.pop();
    if (v.length < 3) { this.ui.message('A polygon needs at least three vertices.', 'error'); this.view.invalidate(); return; }
    if (selfIntersects(v)) { this.ui.message('The polygon crosses itself: draw its vertices in order around it.', 'error'); this.view.invalidate(); return; }
    this.addShape({ shape: 'polygon', vertices: v });
  }
  cancelDraft() {
    if (!this.draft) return false;
    this.draft = null;
    this.view.invalidate();
    return true;
  }
  addShape(s) {
    const kind = this.ui.shapeKind();
    const key = kind === 'hole' ? 'holes' : 'regions';
    const problem = this.doc.apply(`add ${kind}`, (m) => { m[key].push(s); });
    if (problem) this.ui.message(problem, 'error');
    this.ui.changed();
  }
  moveMarker(which, w, first) {
    const b = this.doc.map.bounds;
    const p = [round(Math.min(b.xmax, Math.max(b.xmin, w[0]))), round(Math.min(b.ymax, Math.max(b.ymin, w[1])))];
    const set = (m) => {
      if (which === 'start') { m.start.x = p[0]; m.start.y = p[1]; } else { m.goal.x = p[0]; m.goal.y = p[1]; }
    };
    if (first) { this.doc.beginStroke(`move ${which}`); }
    this.doc.stroke((m) => { set(m); return true; });
    const g = this.doc.map;
    if (Math.hypot(g.goal.x - g.start.x, g.goal.y - g.start.y) < 0.01) this.ui.message('The goal must be at least 0.01 m from the start.', 'error');
  }

  drawOverlay(ctx, v) {
    const d = this.draft;
    if (d && d.kind === 'rect') {
      const [x0, y0] = v.w2s(Math.min(d.a[0], d.b[0]), Math.max(d.a[1], d.b[1]));
      const [x1, y1] = v.w2s(Math.max(d.a[0], d.b[0]), Math.min(d.a[1], d.b[1]));
      ctx.setLineDash([5, 4]);
      ctx.strokeStyle = this.ui.shapeKind() === 'hole' ? '#c62828' : '#2e7d32';
      ctx.lineWidth = 1.5;
      ctx.strokeRect(x0, y0, x1 - x0, y1 - y0);
      ctx.setLineDash([]);
      ctx.fillStyle = '#333'; ctx.font = '10px "DejaVu Sans", sans-serif';
      ctx.fillText(`${Math.abs(d.b[0] - d.a[0]).toFixed(2)} × ${Math.abs(d.b[1] - d.a[1]).toFixed(2)} m`, x1 + 4, y1 + 12);
    }
    if (d && d.kind === 'polygon' && d.vertices.length) {
      ctx.strokeStyle = this.ui.shapeKind() === 'hole' ? '#c62828' : '#2e7d32';
      ctx.lineWidth = 1.5; ctx.setLineDash([5, 4]);
      ctx.beginPath();
      d.vertices.forEach((p, k) => { const [x, y] = v.w2s(p[0], p[1]); if (k) ctx.lineTo(x, y); else ctx.moveTo(x, y); });
      if (this.cursor) { const [x, y] = v.w2s(this.cursor[0], this.cursor[1]); ctx.lineTo(x, y); }
      ctx.stroke(); ctx.setLineDash([]);
      for (const p of d.vertices) { const [x, y] = v.w2s(p[0], p[1]); ctx.fillStyle = '#fff'; ctx.fillRect(x - 3, y - 3, 6, 6); ctx.strokeRect(x - 3, y - 3, 6, 6); }
    }
    if (this.cursor && (this.tool === 'point' || this.tool === 'erase')) {
      const [x, y] = v.w2s(this.cursor[0], this.cursor[1]);
      ctx.beginPath(); ctx.arc(x, y, this.ui.brush() * v.scale, 0, Math.PI * 2);
      ctx.strokeStyle = this.tool === 'erase' ? 'rgba(198,40,40,0.8)' : 'rgba(36,99,214,0.8)';
      ctx.lineWidth = 1; ctx.stroke();
    }
  }
}

function selfIntersects(v) {
  const n = v.length;
  const cross = (a, b, c) => (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  const hit = (a, b, c, d) => cross(a, b, c) * cross(a, b, d) < 0 && cross(c, d, a) * cross(c, d, b) < 0;
  for (let i = 0; i < n; i++) {
    for (let j = i + 1; j < n; j++) {
      if (Math.abs(i - j) <= 1 || (i === 0 && j === n - 1)) continue;
      if (hit(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n])) return true;
    }
  }
  return false;
}
export { distToSegment };
