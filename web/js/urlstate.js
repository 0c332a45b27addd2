// The URL hash holds what a shared figure needs:
//   #map=hole&method=sliding-mcts&seed=1&broken=5&params=n_samp:60&step=12
// Opening such a link loads the map, sets the method, seed, legs and parameters, plans
// (plans are deterministic) and shows the given step. `run=1` plans without a step.
// A continued run ("replan from here") adds where it continues and the faults it added:
//   ...&continue=r3f9c0d2a61b87e45@12&faults=3@12&step=12
// Opening that continues state 12 of run r3f9c0d2a61b87e45 (ended runs are kept on the
// server's disk, so the id stays a reference) with L3 broken at step 12, with the link's
// method, seed and parameters: the same continued plan.

const RUN_ID = /^[A-Za-z0-9_-]{1,64}$/;

export function readUrl() {
  const h = new URLSearchParams(location.hash.replace(/^#/, '') || location.search.replace(/^\?/, ''));
  const int = (k) => (h.has(k) && /^\d+$/.test(h.get(k)) ? Number(h.get(k)) : null);
  const params = {};
  for (const kv of (h.get('params') || '').split(',').filter(Boolean)) {
    const [k, v] = kv.split(':');
    if (k && v !== undefined && Number.isFinite(Number(v))) params[k] = Number(v);
  }
  const broken = (h.get('broken') || '').split(',').filter((s) => /^[1-6]$/.test(s)).map(Number);
  const out = {
    map: h.get('map'), method: h.get('method'), seed: int('seed'), step: int('step'),
    broken: [...new Set(broken)], params, run: h.get('run') === '1', continue: null, problem: null,
  };
  // continue=<run id>@<step>, faults=<leg>@<step>,...: a continued run; a malformed part is
  // reported (problem), never guessed
  if (h.has('continue')) {
    const m = /^(.+)@(\d{1,5})$/.exec(h.get('continue'));
    if (!m || !RUN_ID.test(m[1])) {
      out.problem = `the link's continue=${h.get('continue')} is not <run id>@<step> (e.g. r3f9c0d2a61b87e45@12)`;
    } else {
      const faults = [];
      for (const f of (h.get('faults') || '').split(',').filter(Boolean)) {
        const fm = /^([1-6])@(\d{1,5})$/.exec(f);
        if (!fm) { out.problem = `the link's faults=${h.get('faults')} is not <leg 1-6>@<step>,... (e.g. 3@12)`; break; }
        faults.push({ leg: Number(fm[1]), step: Number(fm[2]) });
      }
      if (!out.problem) out.continue = { run: m[1], step: Number(m[2]), faults };
    }
  }
  return out;
}

// Writes the hash and the entry's state (shown.js: what the hash cannot hold, e.g. the
// comparison); `push` makes it a new history entry (a change of view: Back returns to the
// one before), otherwise the current entry is replaced.
export function writeUrl(s, push = false, state = null) {
  const h = new URLSearchParams();
  if (s.map) h.set('map', s.map);
  if (s.method) h.set('method', s.method);
  if (s.seed !== null && s.seed !== undefined) h.set('seed', String(s.seed));
  if (s.broken && s.broken.length) h.set('broken', s.broken.join(','));
  const ps = Object.entries(s.params || {}).map(([k, v]) => `${k}:${v}`).join(',');
  if (ps) h.set('params', ps);
  if (s.continue) {
    h.set('continue', `${s.continue.run}@${s.continue.step}`);
    if (s.continue.faults.length) h.set('faults', s.continue.faults.map((f) => `${f.leg}@${f.step}`).join(','));
  }
  if (s.step !== null && s.step !== undefined) h.set('step', String(s.step));
  const hash = '#' + h.toString().replace(/%2C/g, ',').replace(/%3A/g, ':').replace(/%40/g, '@');
  if (!push && hash === location.hash && JSON.stringify(state) === JSON.stringify(history.state)) return;
  if (push) history.pushState(state, '', hash);
  else history.replaceState(state, '', hash);
}
