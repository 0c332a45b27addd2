// The URL hash holds what a shared figure needs:
//   #map=hole&method=sliding-mcts&seed=1&broken=5&params=n_samp:60&step=12
// Opening such a link loads the map, sets the method, seed, legs and parameters, plans
// (plans are deterministic) and shows the given step. `run=1` plans without a step.

export function readUrl() {
  const h = new URLSearchParams(location.hash.replace(/^#/, '') || location.search.replace(/^\?/, ''));
  const int = (k) => (h.has(k) && /^\d+$/.test(h.get(k)) ? Number(h.get(k)) : null);
  const params = {};
  for (const kv of (h.get('params') || '').split(',').filter(Boolean)) {
    const [k, v] = kv.split(':');
    if (k && v !== undefined && Number.isFinite(Number(v))) params[k] = Number(v);
  }
  const broken = (h.get('broken') || '').split(',').filter((s) => /^[1-6]$/.test(s)).map(Number);
  return {
    map: h.get('map'), method: h.get('method'), seed: int('seed'), step: int('step'),
    broken: [...new Set(broken)], params, run: h.get('run') === '1',
  };
}

export function writeUrl(s) {
  const h = new URLSearchParams();
  if (s.map) h.set('map', s.map);
  if (s.method) h.set('method', s.method);
  if (s.seed !== null && s.seed !== undefined) h.set('seed', String(s.seed));
  if (s.broken && s.broken.length) h.set('broken', s.broken.join(','));
  const ps = Object.entries(s.params || {}).map(([k, v]) => `${k}:${v}`).join(',');
  if (ps) h.set('params', ps);
  if (s.step !== null && s.step !== undefined) h.set('step', String(s.step));
  const hash = '#' + h.toString().replace(/%2C/g, ',').replace(/%3A/g, ':');
  if (hash !== location.hash) history.replaceState(null, '', hash);
}
