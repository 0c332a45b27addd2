// The HTTP API of `hexplan serve` (docs/api.md): JSON requests that throw ApiError on a 4xx/5xx
// answer (keeping the server's code and message), and the run's batched SSE stream.

export class ApiError extends Error {
  constructor(status, code, message) {
    super(message);
    this.status = status;
    this.code = code;
  }
}

async function request(method, path, body) {
  const init = { method, headers: {} };
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  let res;
  try {
    res = await fetch(path, init);
  } catch (e) {
    throw new ApiError(0, 'network', `the server did not answer (${e.message})`);
  }
  const text = await res.text();
  let data = null;
  if (text) {
    try { data = JSON.parse(text); } catch { data = null; }
  }
  if (!res.ok) {
    const err = data && data.error;
    throw new ApiError(res.status, err ? err.code : 'http_' + res.status,
      err ? err.message : `${method} ${path}: HTTP ${res.status}`);
  }
  return data;
}

// GET a binary resource (a PNG); errors as in request().
async function requestBlob(path) {
  let res;
  try {
    res = await fetch(path);
  } catch (e) {
    throw new ApiError(0, 'network', `the server did not answer (${e.message})`);
  }
  if (!res.ok) {
    let err = null;
    try { err = (await res.json()).error; } catch { err = null; }
    throw new ApiError(res.status, err ? err.code : 'http_' + res.status, err ? err.message : `GET ${path}: HTTP ${res.status}`);
  }
  return res.blob();
}

export const api = {
  health: () => request('GET', '/api/health'),
  methods: () => request('GET', '/api/methods'),
  params: () => request('GET', '/api/params'),
  legsets: (bmMin) => request('GET', `/api/legsets?bm_min=${encodeURIComponent(bmMin)}`),
  maps: () => request('GET', '/api/maps'),
  map: (name) => request('GET', `/api/maps/${encodeURIComponent(name)}`),
  saveMap: (name, map) => request('PUT', `/api/maps/${encodeURIComponent(name)}`, map),
  deleteMap: (name) => request('DELETE', `/api/maps/${encodeURIComponent(name)}`),
  randomMap: (count, seed) => request('POST', '/api/maps/random', { count, seed }),
  createRun: (body) => request('POST', '/api/runs', body),
  run: (id, tree = false) => request('GET', `/api/runs/${encodeURIComponent(id)}${tree ? '?tree=1' : ''}`),
  cancel: (id) => request('DELETE', `/api/runs/${encodeURIComponent(id)}`),
  step: (id, iterations) => request('POST', `/api/runs/${encodeURIComponent(id)}/step`, { iterations }),
  pause: (id) => request('POST', `/api/runs/${encodeURIComponent(id)}/pause`, {}),
  resume: (id) => request('POST', `/api/runs/${encodeURIComponent(id)}/resume`, {}),
  node: (id, node) => request('GET', `/api/runs/${encodeURIComponent(id)}/nodes/${node}`),
  image: (id, query) => requestBlob(`/api/runs/${encodeURIComponent(id)}/image.png?${query}`),
};

// Follows a run's event stream. `onEvents(array)` gets every batch in order (the first holds
// the snapshot); the stream is closed after the `finished` event, on close(), or when the
// server refuses it. EventSource reconnects by itself with Last-Event-ID; events already seen
// (seq <= last) are dropped so a resent batch is never applied twice.
export function followRun(id, { onEvents, onError }) {
  const es = new EventSource(`/api/runs/${encodeURIComponent(id)}/events`);
  let last = 0;
  let closed = false;
  let markReady;
  const ready = new Promise((res) => { markReady = res; });
  const close = () => {
    if (!closed) { closed = true; es.close(); }
  };
  es.addEventListener('batch', (msg) => {
    if (closed) return;
    let batch;
    try { batch = JSON.parse(msg.data); } catch { return; }
    if (!Array.isArray(batch)) batch = [batch];
    const fresh = [];
    for (const ev of batch) {
      if (ev.type === 'snapshot') { fresh.push(ev); last = ev.seq || last; continue; }
      if (typeof ev.seq === 'number' && ev.seq <= last) continue;
      if (typeof ev.seq === 'number') last = ev.seq;
      fresh.push(ev);
    }
    if (fresh.length) onEvents(fresh);
    markReady();
    if (fresh.some((e) => e.type === 'finished' || e.type === 'error')) close();
  });
  es.onerror = () => {
    if (closed) return;
    if (es.readyState === EventSource.CLOSED) {
      closed = true;
      markReady();
      if (onError) onError();
    }
  };
  // `ready` resolves once the first batch (the snapshot) has been applied
  return { close, ready, get closed() { return closed; } };
}
