// Compare: runs several methods on the same map (same legs, seed and parameters) and shows
// their metrics in one table and their paths side by side, each on a small copy of the map
// (and all together on the main map). Runs go at once up to one less than the server's
// cap on active runs (GET /api/health limits.max_active_runs; one slot stays free for
// the main view), the rest wait for a slot.
import { term } from './glossary.js';
import { api, followRun } from './api.js';
import { fmtCount } from './ui.js';
import { plural } from './shown.js';
import { limit } from './limits.js';

export const COMPARE_COLOURS = {
  tripod: '#8d6e63', wave: '#9e9d24', 'free-gait': '#00897b', mcts: '#5e35b1',
  'fast-mcts-random': '#e53935', 'fast-mcts-expert': '#fb8c00', 'sliding-mcts': '#1e88e5',
};

export class Compare {
  constructor(els, ctx) {
    this.els = els;   // {methods, grid, run, clear}
    this.ctx = ctx;   // {body(method), doc, changed(), message(), open(id, method), began(), committed(push)}
    this.entries = [];
    this.generation = 0;
    els.run.addEventListener('click', () => this.start());
    els.clear.addEventListener('click', () => this.clear());
  }
  renderChoices(methods) {
    const box = this.els.methods;
    box.innerHTML = '';
    for (const m of methods) {
      const l = document.createElement('label');
      const c = document.createElement('input');
      c.type = 'checkbox'; c.value = m.name;
      c.checked = ['tripod', 'free-gait', 'fast-mcts-random', 'sliding-mcts'].includes(m.name);
      l.appendChild(c);
      l.appendChild(document.createTextNode(m.title || m.name));
      l.title = m.help || '';
      box.appendChild(l);
    }
  }
  chosen() { return [...this.els.methods.querySelectorAll('input:checked')].map((c) => c.value); }

  clear() {
    this.generation++;
    for (const e of this.entries) {
      if (e.follow) e.follow.close();
      if (e.id && !e.done) api.cancel(e.id).catch(() => {});
    }
    this.entries = [];
    this.render();
    this.ctx.changed();
  }
  async start() {
    const methods = this.chosen();
    if (!methods.length) { this.ctx.message('Tick at least one method to compare.', 'error'); return; }
    // the server's run slots and time cap bound every wait: without them, no comparison
    let parallel, timeCap;
    try {
      parallel = Math.max(1, limit('max_active_runs') - 1);
      timeCap = limit('max_time_s');
    } catch (err) {
      console.error(`Compare: ${err.message}`);
      this.ctx.message(`Compare cannot start: ${err.message}`, 'error');
      return;
    }
    this.clear();
    const gen = this.generation;
    this.entries = methods.map((m) => ({ method: m, status: 'waiting', id: null, result: null, plan: null, error: null, progress: null, done: false }));
    this.ctx.began();        // the comparison belongs to the map shown now (shown.js)
    this.ctx.committed(true);  // a new view: a history entry of its own
    this.render();
    let next = 0;
    const launch = async () => {
      while (next < this.entries.length && gen === this.generation) {
        const e = this.entries[next++];
        await this.runOne(e, gen, timeCap);
      }
    };
    await Promise.all(Array.from({ length: Math.min(parallel, this.entries.length) }, launch));
  }
  // One compared run, every wait bounded: a free run slot at most SLOT_WAIT_MS, each
  // request REQUEST_MS, the run's end its time limit (the server's cap when none is set)
  // plus END_SLACK_MS; past any of them the entry says so and the run is cancelled.
  async runOne(e, gen, timeCap) {
    try {
      const body = this.ctx.body(e.method);
      let r;
      for (const t0 = Date.now(); ;) {
        try { r = await bounded(api.createRun({ ...body, mode: 'run' }), 'starting the run'); break; } catch (err) {
          if (err.status !== 429) throw err;
          if (Date.now() - t0 > SLOT_WAIT_MS) throw new Error(`no free run slot within ${SLOT_WAIT_MS / 1000} s (${err.message})`);
          await sleep(500);
        }
      }
      e.id = r.id; e.status = 'running';
      if (gen === this.generation) this.ctx.committed(false);  // the entry names its runs
      this.render();
      await this.follow(e, gen, (body.params && body.params.time_limit_s) || timeCap);
    } catch (err) {
      e.status = 'error'; e.error = err.message; e.done = true;
    }
    if (gen === this.generation) { this.render(); this.ctx.changed(); }
    this.ctx.changed();
  }

  // Shows a comparison again (a history entry's: its methods and run ids; ended runs are
  // kept on the server's disk): each run is read back, and followed to its end if it is
  // still going. A method without a run id never started: its card says so.
  restore(methods, ids) {
    this.clear();
    const gen = this.generation;
    this.entries = methods.map((m, i) => ({ method: m, status: ids[i] ? 'running' : 'error', id: ids[i] || null, result: null, plan: null, error: ids[i] ? null : 'not started: the page moved on before its turn', progress: null, done: !ids[i] }));
    this.ctx.began();
    this.render();
    // followed in the background: the entry is shown at once, the results as they are read
    Promise.all(this.entries.filter((e) => e.id).map(async (e) => {
      try { await this.follow(e, gen, limit('max_time_s')); } catch (err) { e.status = 'error'; e.error = err.message; e.done = true; }
      if (gen === this.generation) { this.render(); this.ctx.changed(); }
    }));
  }

  // Follows run e.id to its end by its event stream, as the run view does (`progress`
  // while it runs, `finished` at its end; no tree is kept), then reads its summary once for
  // the plan. At most its time limit plus END_SLACK_MS: past that it is cancelled and an
  // error says so. A stream the server refuses or drops for good (503 with 28 streams open,
  // a run kept only on disk) is followed by one read of the summary (an ended run is
  // taken from it), then opened again RESTREAM_MS later. A new comparison (clear()) closes it.
  follow(e, gen, limit) {
    const budget = limit * 1000 + END_SLACK_MS;
    return new Promise((resolve, reject) => {
      let stream = null, retry = null, deadline = null, settled = false;
      const handle = { close: () => end() };
      const end = (err) => {
        if (settled) return;
        settled = true;
        clearTimeout(deadline); clearTimeout(retry);
        if (stream) stream.close();
        if (e.follow === handle) e.follow = null;
        if (err) reject(err); else resolve();
      };
      e.follow = handle;
      deadline = setTimeout(() => {
        api.cancel(e.id).catch(() => {});
        end(new Error(`no result within ${Math.round(budget / 1000)} s (its time limit is ${limit} s): cancelled`));
      }, budget);
      const take = (s) => { e.status = s.status; e.result = s.result; e.plan = s.plan; e.progress = s.progress; e.done = true; end(); };
      const isLive = (status) => status === 'running' || status === 'paused';
      // one read of the summary: the ended run's plan, or where a refused stream stands
      const read = async (what) => {
        try {
          const s = await bounded(api.run(e.id), what);
          if (settled) return;
          if (!isLive(s.status)) { take(s); return; }
          e.progress = s.progress; this.renderProgress(e);
        } catch (err) {
          if (err.status === 404 || err.status === 500) { end(err); return; }
        }
        if (!settled) retry = setTimeout(open, RESTREAM_MS);
      };
      const open = () => {
        if (settled) return;
        if (gen !== this.generation) { end(); return; }
        stream = followRun(e.id, {
          onEvents: (evs) => {
            if (settled) return;
            let ended = false;
            for (const ev of evs) {
              if (ev.type === 'snapshot' && ev.run) { e.progress = ev.run.progress || e.progress; if (!isLive(ev.run.status)) ended = true; }
              else if (ev.type === 'progress') e.progress = ev.progress || e.progress;
              else if (ev.type === 'finished' || ev.type === 'error') ended = true;  // followRun closes on either
            }
            if (ended) { stream.close(); read(`the result of run ${e.id}`); } else this.renderProgress(e);
          },
          onError: () => { if (!settled) read(`the state of run ${e.id}`); },
        });
      };
      open();
    });
  }

  renderProgress(e) {
    const el = this.els.grid.querySelector(`[data-method="${e.method}"] .m`);
    if (el && e.progress) el.textContent = `running: ${plural(e.progress.iterations, 'iteration')}, ${plural(e.progress.steps, 'step')}, ${(e.progress.advance || 0).toFixed(2)} m`;
  }
  // The comparison's order: the runs that reached the goal first, fewer steps, then less
  // planning time; then the others by how far they got. The best run is the first, and
  // only when it reached the goal (an overshoot past the goal is no better than reaching it).
  ranked() {
    const r = this.entries.filter((e) => e.result);
    return r.sort((a, b) => {
      const A = a.result, B = b.result;
      if (A.reached_goal !== B.reached_goal) return A.reached_goal ? -1 : 1;
      if (A.reached_goal) return (A.steps - B.steps) || (A.planning_time_s - B.planning_time_s);
      return (B.advance - A.advance) || (A.steps - B.steps);
    });
  }
  best() {
    const r = this.ranked();
    return this.entries.length > 1 && r.length && r[0].result.reached_goal ? r[0] : null;
  }
  render() {
    const grid = this.els.grid;
    grid.innerHTML = '';
    if (!this.entries.length) return;
    const wrap = document.createElement('div');
    wrap.className = 'compare-table-wrap';
    wrap.appendChild(this.table());
    grid.appendChild(wrap);
    for (const e of this.entries) {
      const card = document.createElement('div');
      card.className = 'compare-card'; card.dataset.method = e.method;
      const h = document.createElement('h3');
      const title = document.createElement('span');
      const sw = document.createElement('i'); sw.className = 'swatch'; sw.style.background = COMPARE_COLOURS[e.method] || '#555';
      title.appendChild(sw); title.appendChild(document.createTextNode(e.method));
      const st = document.createElement('span'); st.textContent = e.result ? e.result.status : e.status;
      if (e.plan && e.id) {
        // opens this run in the main view: its plan, and its tree while the server holds it
        const open = document.createElement('button');
        open.className = 'small'; open.textContent = 'open'; open.dataset.open = e.method;
        open.title = `Show ${e.method}'s plan (and tree) in the main view`;
        open.addEventListener('click', () => this.ctx.open(e.id, e.method));
        st.appendChild(open);
      }
      h.appendChild(title); h.appendChild(st);
      const cv = document.createElement('canvas');
      const m = document.createElement('div'); m.className = 'm';
      m.textContent = e.error ? e.error : e.result ? summary(e.result) : e.status;
      card.appendChild(h); card.appendChild(cv); card.appendChild(m);
      grid.appendChild(card);
      requestAnimationFrame(() => this.drawMini(cv, e));
    }
  }
  table() {
    const t = document.createElement('table');
    t.className = 'compare';
    // per column "best" only where more or less is better among runs that all reached the
    // goal: fewer steps, a larger mean margin, less time (advance and m/step are not: past
    // the goal a longer walk is an overshoot)
    const cols = [['method', null], ['adv. m', (r) => r.advance], ['steps', (r) => r.steps, 'min'], ['m/step', (r) => r.avg_step_length],
      ['SM m', (r) => r.mean_margin, 'max'], ['time s', (r) => r.planning_time_s, 'min'], ['nodes', (r) => r.nodes]];
    const bestRun = this.best();
    const head = document.createElement('tr');
    for (const [name] of cols) {
      const th = document.createElement('th');
      if (name === 'SM m') th.innerHTML = `${term('sm', 'SM')} m`; else th.textContent = name;
      head.appendChild(th);
    }
    t.appendChild(head);
    // "best" only among the runs that reached the goal: a run that failed quickly is not
    // the fastest, and one that got stuck has no meaningful step statistics
    const done = this.entries.filter((e) => e.result && e.result.reached_goal);
    for (const e of this.entries) {
      const tr = document.createElement('tr');
      tr.dataset.method = e.method;
      if (e === bestRun) { tr.classList.add('best-run'); tr.title = 'best: reached the goal in the fewest steps (then the least time)'; }
      cols.forEach(([name, get, best]) => {
        const td = document.createElement('td');
        if (!get) {
          td.textContent = e.method + (e.result && e.result.reached_goal ? ' ✓' : '');
          td.style.color = COMPARE_COLOURS[e.method];
        }
        else if (e.result) {
          const v = get(e.result);
          td.textContent = name === 'nodes' ? fmtCount(v) : Number.isInteger(v) ? String(v) : Number(v).toFixed(name === 'time s' ? 3 : 2);
          td.dataset.col = name;
          td.title = String(v);
          if (best && done.length >= 1 && this.entries.length > 1 && e.result.reached_goal) {
            const vals = done.map((d) => get(d.result));
            const b = best === 'max' ? Math.max(...vals) : Math.min(...vals);
            if (v === b) td.className = 'best';
          }
        } else td.textContent = '…';
        tr.appendChild(td);
      });
      t.appendChild(tr);
    }
    return t;
  }
  drawMini(cv, e) {
    const r = cv.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    cv.width = Math.round(r.width * dpr); cv.height = Math.round(r.height * dpr);
    const ctx = cv.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const map = (e.plan && e.plan.map) || this.ctx.doc.map;
    const b = map.bounds;
    const s = Math.min((r.width - 8) / (b.xmax - b.xmin), (r.height - 8) / (b.ymax - b.ymin));
    const ox = (r.width - s * (b.xmax - b.xmin)) / 2, oy = (r.height - s * (b.ymax - b.ymin)) / 2;
    const P = (x, y) => [ox + (x - b.xmin) * s, oy + (b.ymax - y) * s];
    ctx.fillStyle = '#fff'; ctx.fillRect(ox, oy, s * (b.xmax - b.xmin), s * (b.ymax - b.ymin));
    // regions (foothold areas) green, then holes red on top, every shape kind
    const shape = (sh) => {
      ctx.beginPath();
      if (sh.shape === 'rect') {
        const [x0, y0] = P(sh.min[0], sh.max[1]), [x1, y1] = P(sh.max[0], sh.min[1]);
        ctx.rect(x0, y0, x1 - x0, y1 - y0);
      } else if (sh.shape === 'circle') {
        const [cx, cy] = P(sh.center[0], sh.center[1]);
        ctx.arc(cx, cy, sh.radius * s, 0, Math.PI * 2);
      } else if (sh.shape === 'polygon') {
        sh.vertices.forEach((v, k) => { const [x, y] = P(v[0], v[1]); if (k) ctx.lineTo(x, y); else ctx.moveTo(x, y); });
        ctx.closePath();
      }
    };
    for (const g of map.regions || []) { shape(g); ctx.fillStyle = '#dcefdc'; ctx.fill(); }
    for (const h of map.holes || []) { shape(h); ctx.fillStyle = '#f3d6d6'; ctx.fill(); }
    ctx.fillStyle = '#555';
    for (const p of map.points || []) { const [x, y] = P(p[0], p[1]); ctx.fillRect(x - 0.5, y - 0.5, 1.2, 1.2); }
    const [gx, gy] = P(map.goal.x, map.goal.y);
    ctx.strokeStyle = '#2e7d32'; ctx.beginPath(); ctx.arc(gx, gy, 3, 0, Math.PI * 2); ctx.stroke();
    if (!e.plan) return;
    ctx.strokeStyle = COMPARE_COLOURS[e.method] || '#333'; ctx.lineWidth = 2;
    ctx.beginPath();
    e.plan.states.forEach((st, k) => { const [x, y] = P(st.body[0], st.body[1]); if (k) ctx.lineTo(x, y); else ctx.moveTo(x, y); });
    ctx.stroke();
    const last = e.plan.states[e.plan.states.length - 1];
    const [lx, ly] = P(last.body[0], last.body[1]);
    ctx.fillStyle = ctx.strokeStyle; ctx.beginPath(); ctx.arc(lx, ly, 3, 0, Math.PI * 2); ctx.fill();
  }
  // Paths of the finished comparisons, for the main map.
  paths() {
    return this.entries.filter((e) => e.plan).map((e) => ({ method: e.method, colour: COMPARE_COLOURS[e.method] || '#333', points: e.plan.states.map((s) => s.body) }));
  }
  snapshot() {
    const best = this.best();
    return this.entries.map((e) => ({ method: e.method, id: e.id, reached: e.result ? e.result.reached_goal : null, status: e.result ? e.result.status : e.status, advance: e.result ? e.result.advance : null, steps: e.result ? e.result.steps : null, time: e.result ? e.result.planning_time_s : null, best: e === best, error: e.error }));
  }
}

// A result in words. `from`: a continued run's first step (its plan keeps the old steps
// 0..from; its planning time is the continuation's, so the time per step is over the new
// steps only).
export function summary(r, { from = 0 } = {}) {
  const fresh = Math.max(0, r.steps - from);
  const perStep = from > 0
    ? `${fresh ? (1000 * r.planning_time_s / fresh).toFixed(2) : '—'} ms/step over the ${plural(fresh, 'new step')} from step ${from}`
    : `${r.time_per_step_ms.toFixed(2)} ms/step`;
  return `${r.status}: advance ${r.advance.toFixed(3)} m in ${plural(r.steps, 'step')} (${r.avg_step_length.toFixed(3)} m/step), margin ${r.mean_margin.toFixed(3)} m\n${r.planning_time_s.toFixed(3)} s (${perStep}), ${r.nodes} nodes, ${plural(r.rollouts, 'rollout')}`;
}
const sleep = (ms) => new Promise((res) => setTimeout(res, ms));
const SLOT_WAIT_MS = 60000;      // waiting for one of the server's run slots (429)
const REQUEST_MS = 30000;        // one request
const END_SLACK_MS = 30000;      // beyond the time limit: the iteration in progress, the plan's fetch
const RESTREAM_MS = 2000;        // a refused or lost stream is opened again after this
// A request that has not answered within REQUEST_MS is an error naming what it was for.
function bounded(promise, what) {
  let timer;
  const late = new Promise((_, rej) => { timer = setTimeout(() => rej(new Error(`no answer for ${what} within ${REQUEST_MS / 1000} s`)), REQUEST_MS); });
  return Promise.race([promise, late]).finally(() => clearTimeout(timer));
}
