// The map being edited (hexplan.map/1) with undo/redo, and the terrain it resolves to
// (explicit points plus the grid points of regions that lie in no hole, docs/model.md §3).
// Every edit goes through apply(), which records the previous version; a failed save
// never touches the document, so nothing drawn is lost.

import { limitOrUndefined, missingLimitMessage } from './limits.js';

export const MAP_FORMAT = 'hexplan.map/1';
const HISTORY = 200;
// The map format's limits (coordinates, shapes, polygon vertices, footholds) are the
// server's: GET /api/health `limits.map_*`, the constants its map validation uses
// (docs/api.md). None is copied here; a check whose limit the server did not give says so
// (limits.js names it in the console and on the page at start) instead of guessing.
export const MAP_LIMITS = ['map_coordinate_limit_m', 'map_max_shapes', 'map_max_polygon_vertices', 'map_max_points'];

export function emptyMap(name = 'untitled') {
  return {
    format: MAP_FORMAT, name, description: '',
    bounds: { xmin: -2, xmax: 10.5, ymin: -2.5, ymax: 2.5 },
    start: { x: 0, y: 0, yaw: 0 }, goal: { x: 8, y: 0 },
    resolution: 0.1, points: [], regions: [], holes: [],
  };
}

// A normalised deep copy: every field present, numbers as numbers.
export function normaliseMap(m) {
  const out = emptyMap(m.name || 'untitled');
  for (const k of Object.keys(m)) out[k] = structuredClone(m[k]);
  out.format = MAP_FORMAT;
  out.points = out.points || [];
  out.regions = out.regions || [];
  out.holes = out.holes || [];
  return out;
}

// ---- shapes ---------------------------------------------------------------------------
export function shapeContains(s, p, closed) {
  const [x, y] = p;
  const e = 1e-9;
  if (s.shape === 'rect') {
    return closed
      ? x >= s.min[0] - e && x <= s.max[0] + e && y >= s.min[1] - e && y <= s.max[1] + e
      : x > s.min[0] + e && x < s.max[0] - e && y > s.min[1] + e && y < s.max[1] - e;
  }
  if (s.shape === 'circle') {
    const d = Math.hypot(x - s.center[0], y - s.center[1]);
    return closed ? d <= s.radius + e : d < s.radius - e;
  }
  if (s.shape === 'polygon') {
    const v = s.vertices;
    // on-boundary test first (closed includes it, open excludes it)
    for (let i = 0, j = v.length - 1; i < v.length; j = i++) {
      if (distToSegment(p, v[j], v[i]) <= e) return closed;
    }
    let inside = false;
    for (let i = 0, j = v.length - 1; i < v.length; j = i++) {
      const yi = v[i][1], yj = v[j][1];
      if ((yi > y) !== (yj > y) && x < ((v[j][0] - v[i][0]) * (y - yi)) / (yj - yi) + v[i][0]) inside = !inside;
    }
    return inside;
  }
  return false;
}

export function shapeBBox(s) {
  if (s.shape === 'rect') return [s.min[0], s.min[1], s.max[0], s.max[1]];
  if (s.shape === 'circle') return [s.center[0] - s.radius, s.center[1] - s.radius, s.center[0] + s.radius, s.center[1] + s.radius];
  const xs = s.vertices.map((v) => v[0]), ys = s.vertices.map((v) => v[1]);
  return [Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys)];
}

export function distToSegment(p, a, b) {
  const dx = b[0] - a[0], dy = b[1] - a[1];
  const l2 = dx * dx + dy * dy;
  let t = l2 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2 : 0;
  t = Math.max(0, Math.min(1, t));
  return Math.hypot(p[0] - (a[0] + t * dx), p[1] - (a[1] + t * dy));
}

export function describeShape(s) {
  const f = (v) => (+v).toFixed(2);
  if (s.shape === 'rect') return `rect ${f(s.min[0])},${f(s.min[1])} → ${f(s.max[0])},${f(s.max[1])}`;
  if (s.shape === 'circle') return `circle ${f(s.center[0])},${f(s.center[1])} r ${f(s.radius)}`;
  return `polygon, ${s.vertices.length} vertices`;
}

// Grid points of the regions minus the holes (regions closed, holes open), as a flat
// Float64Array [x0, y0, x1, y1, ...]; capped at the server's limits.map_max_points. With
// regions and no such limit served, none are resolved: {missing} names the limit.
export function regionPoints(map) {
  const res = map.resolution > 0 ? map.resolution : 0.1;
  const out = [];
  let over = false;
  const MAX_POINTS = limitOrUndefined('map_max_points');
  if (map.regions.length && MAX_POINTS === undefined) return { xy: new Float64Array(0), over: false, missing: 'map_max_points' };
  const seen = new Set();
  for (const r of map.regions) {
    const [x0, y0, x1, y1] = shapeBBox(r);
    const i0 = Math.ceil(x0 / res - 1e-9), i1 = Math.floor(x1 / res + 1e-9);
    const j0 = Math.ceil(y0 / res - 1e-9), j1 = Math.floor(y1 / res + 1e-9);
    if ((i1 - i0 + 1) * (j1 - j0 + 1) > 4 * MAX_POINTS) { over = true; continue; }
    for (let i = i0; i <= i1; i++) {
      for (let j = j0; j <= j1; j++) {
        const p = [i * res, j * res];
        if (!shapeContains(r, p, true)) continue;
        const key = i * 1000003 + j;
        if (seen.has(key)) continue;
        if (map.holes.some((h) => shapeContains(h, p, false))) continue;
        seen.add(key);
        out.push(p[0], p[1]);
        if (out.length / 2 > MAX_POINTS) { over = true; break; }
      }
      if (over) break;
    }
  }
  return { xy: Float64Array.from(out), over };
}

// ---- validation -------------------------------------------------------------------------
// The first problem of a map, as the server would name it (field: message), or null.
export function validateMap(m) {
  const fin = (v) => typeof v === 'number' && Number.isFinite(v);
  const b = m.bounds;
  if (!b || ![b.xmin, b.xmax, b.ymin, b.ymax].every(fin)) return 'map.bounds: every bound must be a finite number';
  if (!(b.xmin < b.xmax)) return 'map.bounds.xmax: must be greater than xmin';
  if (!(b.ymin < b.ymax)) return 'map.bounds.ymax: must be greater than ymin';
  const COORD_LIMIT = limitOrUndefined('map_coordinate_limit_m');
  if (COORD_LIMIT === undefined) return missingLimitMessage('map_coordinate_limit_m');
  if ([b.xmin, b.xmax, b.ymin, b.ymax].some((v) => Math.abs(v) > COORD_LIMIT)) return `map.bounds: coordinates must lie within ±${COORD_LIMIT} m`;
  const inB = (x, y) => x >= b.xmin && x <= b.xmax && y >= b.ymin && y <= b.ymax;
  if (!fin(m.start.x) || !fin(m.start.y)) return 'map.start: must be finite';
  if (!fin(m.goal.x) || !fin(m.goal.y)) return 'map.goal: must be finite';
  if (!inB(m.start.x, m.start.y)) return 'map.start: lies outside the bounds';
  if (!inB(m.goal.x, m.goal.y)) return 'map.goal: lies outside the bounds';
  if (Math.hypot(m.goal.x - m.start.x, m.goal.y - m.start.y) < 0.01) return 'map.goal: must be at least 0.01 m from the start';
  if (!(m.resolution > 0)) return 'map.resolution: must be positive';
  const MAX_POINTS = limitOrUndefined('map_max_points');
  if (m.points.length && MAX_POINTS === undefined) return missingLimitMessage('map_max_points');
  if (m.points.length > MAX_POINTS) return `map.points: holds more than ${MAX_POINTS} points`;
  for (let i = 0; i < m.points.length; i++) {
    const p = m.points[i];
    if (!fin(p[0]) || !fin(p[1])) return `map.points[${i}]: must be a finite point`;
    if (!inB(p[0], p[1])) return `map.points[${i}]: lies outside the bounds`;
  }
  const MAX_SHAPES = limitOrUndefined('map_max_shapes');
  const MAX_POLY = limitOrUndefined('map_max_polygon_vertices');
  for (const key of ['regions', 'holes']) {
    if (m[key].length && MAX_SHAPES === undefined) return missingLimitMessage('map_max_shapes');
    if (m[key].length > MAX_SHAPES) return `map.${key}: holds more than ${MAX_SHAPES} shapes`;
    for (let i = 0; i < m[key].length; i++) {
      const s = m[key][i], f = `map.${key}[${i}]`;
      if (s.shape === 'rect' && !(s.min[0] <= s.max[0] && s.min[1] <= s.max[1])) return `${f}.max: must not be below min`;
      if (s.shape === 'polygon' && MAX_POLY === undefined) return missingLimitMessage('map_max_polygon_vertices');
      if (s.shape === 'polygon' && (s.vertices.length < 3 || s.vertices.length > MAX_POLY)) return `${f}.vertices: must be an array of 3 to ${MAX_POLY} points`;
      if (s.shape === 'circle' && !(s.radius > 0)) return `${f}.radius: must be positive`;
    }
  }
  return null;
}

export function validName(name) {
  return /^[A-Za-z0-9_-]{1,64}$/.test(name);
}

// ---- the document ------------------------------------------------------------------------
export class MapDoc {
  constructor(map) {
    this.map = normaliseMap(map || emptyMap());
    this.undoStack = [];
    this.redoStack = [];
    this.version = 0;     // bumps on every change (caches key on it)
    this.savedVersion = 0;
    this.source = null;   // name of the server map it came from (unchanged since), if any
    this.listeners = new Set();
    this._terrain = null;
  }
  onChange(fn) { this.listeners.add(fn); }
  emit(reason) { for (const fn of this.listeners) fn(reason); }

  // Replaces the whole map (load/import): a new history.
  load(map, source = null) {
    this.map = normaliseMap(map);
    this.undoStack = [];
    this.redoStack = [];
    this.version++;
    this.savedVersion = this.version;
    this.source = source;
    this._terrain = null;
    this.emit('load');
  }
  // Replaces the map but keeps the previous one on the undo stack (load over unsaved edits:
  // Undo brings them back).
  replace(map, source, label) {
    const keep = this.dirty || this.undoStack.length;
    if (keep) {
      this.undoStack.push({ label, map: this.map, source: this.source });
      if (this.undoStack.length > HISTORY) this.undoStack.shift();
      this.redoStack = [];
    }
    this.map = normaliseMap(map);
    this.version++;
    this.savedVersion = this.version;
    this.source = source;
    this._terrain = null;
    this.emit('load');
  }
  // Applies fn(draft) to a copy; the previous map goes on the undo stack. Returns the
  // validation problem of the result, or null. An edit that fn reports as a no-op (returns
  // false) is not recorded.
  apply(label, fn) {
    const draft = structuredClone(this.map);
    if (fn(draft) === false) return null;
    this.undoStack.push({ label, map: this.map });
    if (this.undoStack.length > HISTORY) this.undoStack.shift();
    this.redoStack = [];
    this.map = draft;
    this.version++;
    this.source = null;
    this._terrain = null;
    this.emit('edit');
    return validateMap(draft);
  }
  // A continuous edit (brush stroke): the first call records, the rest amend it in place.
  beginStroke(label) {
    this.undoStack.push({ label, map: structuredClone(this.map) });
    if (this.undoStack.length > HISTORY) this.undoStack.shift();
    this.redoStack = [];
    this.strokeChanged = false;
  }
  stroke(fn) {
    if (fn(this.map) === false) return;
    this.strokeChanged = true;
    this.version++;
    this.source = null;
    this._terrain = null;
    this.emit('edit');
  }
  endStroke() {
    if (!this.strokeChanged) this.undoStack.pop();
    this.strokeChanged = false;
  }
  undo() {
    const e = this.undoStack.pop();
    if (!e) return null;
    this.redoStack.push({ label: e.label, map: this.map });
    this.map = e.map;
    this.version++;
    this._terrain = null;
    this.emit('undo');
    return e.label;
  }
  redo() {
    const e = this.redoStack.pop();
    if (!e) return null;
    this.undoStack.push({ label: e.label, map: this.map });
    this.map = e.map;
    this.version++;
    this._terrain = null;
    this.emit('redo');
    return e.label;
  }
  // The expansion of `random {count, seed}` (fetched from the server), when it is known.
  get randomPoints() {
    const r = this.map.random;
    return r && this.randomCache && this.randomCache.key === `${r.count}:${r.seed}` ? this.randomCache.points : null;
  }
  setRandomPoints(count, seed, points) {
    this.randomCache = { key: `${count}:${seed}`, points };
    const clean = !this.dirty;
    this.version++;
    if (clean) this.savedVersion = this.version;
    this._terrain = null;
    this.emit('random');
  }
  get dirty() { return this.version !== this.savedVersion; }
  markSaved(name) {
    this.savedVersion = this.version;
    this.source = name;
    this.emit('saved');
  }
  // The resolved terrain for drawing: region grid points (cached per version).
  terrain() {
    if (!this._terrain || this._terrain.version !== this.version) {
      const r = regionPoints(this.map);
      // not kept while a limit it needs is missing (the server's answer may still come)
      if (r.missing) return { version: this.version, grid: r.xy, over: r.over, missing: r.missing };
      this._terrain = { version: this.version, grid: r.xy, over: r.over };
    }
    return this._terrain;
  }
  counts() {
    const t = this.terrain();
    return {
      points: this.map.points.length + (this.randomPoints ? this.randomPoints.length : 0),
      regions: this.map.regions.length,
      holes: this.map.holes.length,
      gridPoints: t.grid.length / 2,
      footholds: this.map.points.length + (this.randomPoints ? this.randomPoints.length : 0) + t.grid.length / 2,
    };
  }
}
