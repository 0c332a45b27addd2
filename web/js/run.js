// One planning run as the UI follows it: creates it (run or step mode), follows its SSE
// stream into the tree store, the committed states and the gait rows, plays the phases of
// a single stepped iteration one at a time (select, expand, rollout, backup) with a caption
// for each, and fetches the plan when the run ends.
import { isFast } from './methodkind.js';
import { api, followRun } from './api.js';
import { TreeStore, NONE } from './tree.js';
import * as cap from './caption.js';

const PHASE_TYPES = new Set(['select', 'expand', 'rollout', 'backup', 'master_branch']);
export const PHASE_DELAY_MS = 900;

export class RunController {
  constructor(hooks) {
    this.hooks = hooks; // {changed, tree, states, gait, phase, caption, rollout, finished, error}
    this.tree = new TreeStore();
    this.run = null;          // {id, mode, method, status, progress, result}
    this.uiStatus = 'idle';
    this.stream = null;
    this.states = [];
    this.gaitRows = [];       // the planner's gait rows (docs/api.md gait_row), transition k at k-1
    this.swingProfile = null; // the planner's swing profile, from the snapshot
    this.iterations = 0;
    this.queue = [];          // step mode: events waiting to be shown phase by phase
    this.animate = false;
    this.timer = null;
    this.oldValues = new Map();
    this.rolloutGroup = [];
    this.highlights = {};
    this.captions = [];
    this.plan = null;
    this.busy = false;        // a request is in flight
    this.error = null;
    this.params = {};
    this.lastEventSeq = 0;
  }

  get active() { return this.run && (this.run.status === 'running' || this.run.status === 'paused'); }
  get id() { return this.run && this.run.id; }

  setStatus(s) {
    if (this.uiStatus !== s) { this.uiStatus = s; }
    this.hooks.changed();
  }

  reset() {
    if (this.stream) this.stream.close();
    this.stream = null;
    this.flushTimer();
    this.queue = [];
    this.tree.reset();
    this.states = [];
    this.gaitRows = [];
    this.swingProfile = null;
    this.iterations = 0;
    this.oldValues.clear();
    this.highlights = {};
    this.captions = [];
    this.teach = null;
    this.commitRun = null;
    this.masterReach = null;  // Fast-MCTS: the master branch's reach (m), from its events
    this.searchResets = 0;  // standard MCTS: fresh searches begun after a commit
    this.plan = null;
    this.error = null;
    this.run = null;
    this.finishedId = null;
    this.uiStatus = 'idle';  // no run on view: the pill says so (never the last run's word)
    this.hooks.gait(null);
    this.hooks.tree();
    this.hooks.caption('');
    this.hooks.teach();
    this.hooks.phase(null);
  }

  // A parameter as this run uses it: the value sent with the run, else the default.
  paramValue(name) {
    return this.params[name] !== undefined ? this.params[name] : this.hooks.paramDefault(name);
  }

  // Shows an existing run (e.g. one of a comparison) through its event stream: the
  // snapshot brings its tree (while the server holds it) and states, and an ended run's
  // plan is fetched after it. Returns true when the run exists.
  // `known`: what the page knows of the run besides the server ({continued, request}).
  async open(id, method, known = {}) {
    this.reset();
    this.hooks.begun();
    this.busy = true;
    this.hooks.changed();
    try {
      const r = await api.run(id);
      this.params = r.params || {};
      this.method = method || r.method;
      this.run = { id, mode: r.mode, method: r.method, status: r.status, progress: r.progress, result: r.result, seed: r.seed, continued: known.continued || null, request: known.request };
      this.brokenAtStart = r.broken_legs || [];
      this.setStatus(this.mapStatus(r.status));
      this.stream = followRun(id, { onEvents: (evs) => this.onEvents(evs), onError: () => this.streamLost() });
      await Promise.race([this.stream.ready, new Promise((res) => setTimeout(res, 3000))]);
      return true;
    } catch (e) {
      this.error = e;
      this.hooks.error(e);
      this.setStatus('error');
      return false;
    } finally {
      this.busy = false;
      this.hooks.tree();
      this.hooks.changed();
    }
  }

  // body: the POST /api/runs body. Returns true when created.
  async start(body) {
    this.reset();
    this.hooks.begun();
    this.params = body.params || {};
    this.method = body.method;
    this.finishedId = null;
    this.setStatus(body.mode === 'step' ? 'paused' : 'running');
    this.busy = true;
    try {
      const r = await api.createRun(body);
      // continued: where a continued run ("replan from here") starts, for the URL
      const continued = body.continue ? { run: body.continue.run, step: body.continue.step, faults: (body.faults || []).map((f) => ({ ...f })) } : null;
      // request: what the run was asked for (the URL of the run shown: urlsync.saveRun)
      const request = { method: body.method, seed: body.seed, params: { ...(body.params || {}) }, broken: (body.broken_legs || []).slice() };
      this.run = { id: r.id, mode: r.mode || body.mode, method: body.method, status: r.status, progress: null, result: null, seed: body.seed, continued, request };
      this.stream = followRun(r.id, { onEvents: (evs) => this.onEvents(evs), onError: () => this.streamLost() });
      // a step-mode run waits for its snapshot, so the first step's events stream one by one
      if (body.mode === 'step') await Promise.race([this.stream.ready, new Promise((res) => setTimeout(res, 3000))]);
      this.setStatus(r.status === 'paused' ? 'paused' : 'running');
      return true;
    } catch (e) {
      this.error = e;
      this.setStatus('error');
      this.hooks.error(e);
      return false;
    } finally {
      this.busy = false;
      this.hooks.changed();
    }
  }

  async step(n) {
    if (!this.run) return;
    this.flushQueue();
    this.animate = n === 1;
    this.busy = true;
    this.setStatus('running');
    try {
      const r = await api.step(this.run.id, n);
      this.run.status = r.status;
      if (r.progress) this.run.progress = r.progress;
      this.setStatus(this.mapStatus(r.status));
    } catch (e) {
      this.hooks.error(e);
      this.setStatus(this.mapStatus(this.run.status));
    } finally {
      this.busy = false;
      this.hooks.changed();
    }
  }

  async pauseOrResume() {
    if (!this.run) return;
    const resume = this.run.status === 'paused';
    this.busy = true;
    try {
      const r = resume ? await api.resume(this.run.id) : await api.pause(this.run.id);
      this.run.status = r.status || (resume ? 'running' : 'paused');
      if (resume) { this.run.mode = 'run'; this.flushQueue(); this.animate = false; }
      this.setStatus(this.mapStatus(this.run.status));
    } catch (e) {
      this.hooks.error(e);
    } finally {
      this.busy = false;
      this.hooks.changed();
    }
  }

  async cancel() {
    if (!this.run) return;
    try {
      await api.cancel(this.run.id);
      this.run.status = 'cancelled';
      // the stream ends with `finished`; fetch the plan in case it does not come
      setTimeout(() => { if (!this.plan && this.run && this.run.status === 'cancelled') this.fetchPlan(); }, 600);
    } catch (e) {
      this.hooks.error(e);
    }
    this.hooks.changed();
  }

  mapStatus(s) {
    if (s === 'running') return 'running';
    if (s === 'paused') return 'paused';
    if (s === 'error') return 'error';
    if (s === 'finished') return 'finished';
    if (s === 'cancelled') return 'cancelled';
    return 'idle';
  }

  streamLost() {
    // the server refused or dropped the stream for good: fall back to polling the summary
    if (!this.run) return;
    const poll = async () => {
      if (!this.run || this.plan) return;
      try {
        const r = await api.run(this.run.id);
        this.run.status = r.status; this.run.progress = r.progress;
        if (r.status !== 'running' && r.status !== 'paused') { this.finish(r); return; }
        this.hooks.changed();
      } catch { /* keep trying */ }
      setTimeout(poll, 500);
    };
    poll();
  }

  // ---- events -------------------------------------------------------------------------
  onEvents(evs) {
    const stepMode = this.run && this.run.mode === 'step';
    for (const ev of evs) {
      if (ev.type === 'snapshot') { this.flushQueue(); this.applySnapshot(ev); continue; }
      if (stepMode && this.animate) this.queue.push(ev);
      else this.apply(ev);
    }
    if (this.queue.length && !this.timer) this.pump();
    this.hooks.tree();
    this.hooks.changed();
  }

  applySnapshot(ev) {
    const t = this.tree;
    t.reset();
    // Snapshot nodes carry the same values as node events (standard MCTS: X = passes / visits).
    for (const n of ev.nodes || []) t.add(n);
    if (ev.root !== undefined && ev.root !== null) t.setRoot(ev.root);
    if (ev.master_branch) t.masterBranch = ev.master_branch.slice();
    this.states = (ev.states || []).slice();
    this.gaitRows = [];
    this.swingProfile = ev.swing_profile || null;
    (ev.gait || []).forEach((row, k) => {
      const index = row.index || k + 1;
      this.gaitRows[index - 1] = row.legs || row;
    });
    this.hooks.gait(this.gaitRows);
    if (ev.run) {
      this.run.status = ev.run.status;
      this.run.progress = ev.run.progress;
      if (ev.run.mode) this.run.mode = ev.run.mode;
      this.iterations = ev.run.progress ? ev.run.progress.iterations : 0;
    }
    this.hooks.states(this.states);
    // a run that ended before the stream opened: its snapshot has no plan, so fetch it
    if (this.run.status !== 'running' && this.run.status !== 'paused' && ev.run) this.fetchPlan();
  }

  // Plays queued step-mode events phase by phase.
  pump() {
    this.timer = null;
    while (this.queue.length) {
      const ev = this.queue.shift();
      this.apply(ev);
      // merge consecutive rollouts (Fast-MCTS rolls out from every new child)
      if (ev.type === 'rollout') {
        while (this.queue.length && this.queue[0].type === 'rollout') this.apply(this.queue.shift());
        this.finishRolloutGroup();
      }
      // the backup phase takes everything up to the end of the iteration with it
      if (ev.type === 'backup' || ev.type === 'master_branch') {
        while (this.queue.length && !PHASE_TYPES.has(this.queue[0].type) && this.queue[0].type !== 'iteration') this.apply(this.queue.shift());
      }
      if (PHASE_TYPES.has(ev.type) && this.queue.some((e) => e.type !== 'progress')) {
        this.hooks.tree();
        this.hooks.changed();
        this.timer = setTimeout(() => this.pump(), PHASE_DELAY_MS);
        return;
      }
    }
    this.finishRolloutGroup();
    this.hooks.tree();
    this.hooks.changed();
  }
  nextPhase() {
    if (this.timer) { clearTimeout(this.timer); this.pump(); }
  }
  flushTimer() { if (this.timer) { clearTimeout(this.timer); this.timer = null; } }
  flushQueue() {
    this.flushTimer();
    while (this.queue.length) this.apply(this.queue.shift());
    this.finishRolloutGroup();
  }
  get phasesPending() { return this.queue.length > 0; }

  apply(ev) {
    const t = this.tree;
    const m = this.method || '';
    const c = this.paramValue('c_ucb');
    switch (ev.type) {
      case 'node_added':
        t.add(ev);
        break;
      case 'node_updated':
        if (!this.oldValues.has(ev.id)) this.oldValues.set(ev.id, t.has(ev.id) && t.visits[ev.id] ? t.value[ev.id] : undefined);
        t.update(ev.id, ev.visits, ev.value);
        break;
      case 'select':
        this.finishRolloutGroup();
        this.captions = [cap.captionSelect(ev, t, m, c)];
        // the numbers UCB compared, from the tree as it is before this iteration's backup
        this.teach = { select: { path: ev.path || [], levels: cap.selectLevels(ev, t, c) } };
        // the tree's UCB labels in each level's digits, as the caption and the table
        this.highlights = { select: { path: ev.path || [], ucb: ev.ucb || [], skipped: ev.skipped || [], digits: this.teach.select.levels.map((L) => L.digits), shown: this.teach.select.levels.map((L) => (L.rows.find((r) => r.chosen) || L).ucb) } };
        this.hooks.phase('select');
        break;
      case 'expand':
        this.highlights.expanded = ev.node;
        if (isFast(m)) {
          // Fast-MCTS has no select event: its expand starts the iteration, and the
          // caption with it (never the earlier iterations' words)
          this.highlights = { expanded: ev.node };
          this.teach = { fast: cap.fastIteration(ev, t, this.masterReach) };
          this.captions = [];
        }
        this.captions.push(cap.captionExpand(ev, t, m));
        if (this.teach) this.teach.expanded = ev.node;
        this.hooks.phase('expand');
        break;
      case 'rollout':
        this.rolloutGroup.push(ev);
        this.highlights.rollout = ev.node;
        if (this.teach && this.teach.fast) cap.fastRollout(this.teach.fast, ev);
        else if (this.teach) this.teach.rollout = { node: ev.node, advance: ev.advance, steps: Math.max(0, (ev.points || []).length - 1) };
        this.hooks.rollout(ev, this.rolloutGroup.length === 1);
        this.hooks.phase('rollout');
        break;
      case 'backup': {
        this.finishRolloutGroup();
        const old = (ev.path || []).map((id) => this.oldValues.get(id));
        this.highlights.backup = { path: ev.path || [], values: ev.values || [], old };
        this.captions.push(cap.captionBackup(ev, this.oldValues, m));
        if (this.teach) this.teach.backup = { node: ev.node, score: ev.score, terms: ev.terms || null, path: ev.path || [] };
        this.hooks.phase('backup');
        break;
      }
      case 'master_branch':
        this.finishRolloutGroup();
        if (this.teach && this.teach.fast) this.teach.fast.master = { path: (ev.path || []).slice(), reach: ev.reach };
        this.masterReach = ev.reach;
        t.masterBranch = (ev.path || []).slice();
        t.version++;
        this.captions.push(cap.captionMaster(ev));
        // phases are shown in step mode only (the server streams them only then); a run
        // followed live in run mode still gets master-branch events
        if (this.run && this.run.mode === 'step') this.hooks.phase('backup');
        break;
      case 'root_slid':
        t.setRoot(ev.root);
        this.captions.push(`<b>Slide.</b> The decision's ${this.paramValue('n_samp')} samples are done: the sliding root moves from node ${ev.old_root} to its best child, node ${ev.root}, keeping that subtree.`);
        break;
      case 'search_reset':
        this.searchResets++;
        t.reset();
        t.root = ev.root;
        t.version++; t.structVersion++;
        this.highlights = {};
        this.captions.push(`<b>New search.</b> Standard MCTS starts a fresh tree at the end of the committed path.`);
        break;
      case 'step_committed': {
        this.states[ev.index] = ev.state;
        // consecutive commits (a path committed at once) share one caption
        const prev = this.commitRun;
        if (prev && prev.captionIndex === this.captions.length - 1 && prev.last === ev.index - 1) {
          prev.last = ev.index;
          this.captions[prev.captionIndex] = cap.captionCommitRange(prev.first, ev.index, ev.state);
        } else {
          this.captions.push(cap.captionCommit(ev, ev.state));
          this.commitRun = { first: ev.index, last: ev.index, captionIndex: this.captions.length - 1 };
        }
        this.hooks.states(this.states);
        break;
      }
      case 'gait_row':
        this.gaitRows[ev.index - 1] = ev.legs;
        this.hooks.gaitRow(ev.index, ev.legs);
        break;
      case 'iteration':
        this.iterations = ev.iteration;
        if (this.teach && this.teach.fast && this.teach.fast.phase !== 'done') { this.teach.fast.phase = 'done'; this.hooks.teach(); }
        this.finishRolloutGroup();
        this.oldValues.clear();
        if (!m || !this.hooks.isSearch(m)) {
          const s = this.states[this.states.length - 1];
          if (s && !this.captions.length) this.captions = [cap.captionCommit({ index: this.states.length - 1 }, s)];
        }
        break;
      case 'progress':
        if (this.run) this.run.progress = ev.progress || ev;
        break;
      case 'finished':
        if (this.run) {
          // `status` may be the run's (finished, cancelled, error) or the result's (goal, stuck, ...)
          this.run.status = ['cancelled', 'error'].includes(ev.status) ? ev.status : 'finished';
          this.run.result = ev.result;
        }
        this.fetchPlan();
        break;
      case 'error':
        this.error = { code: ev.code, message: ev.message };
        if (this.run) this.run.status = 'error';
        this.setStatus('error');
        this.hooks.error(this.error);
        break;
      default:
        break;
    }
    if (this.run && this.run.mode !== 'step') this.captions = [];
    else if (PHASE_TYPES.has(ev.type) || ev.type === 'root_slid' || ev.type === 'search_reset' || ev.type === 'step_committed') {
      if (this.captions.length > 8) this.captions = this.captions.slice(-8);
      this.hooks.caption(this.captions.join('<br>'));
      this.hooks.teach();
    }
  }

  finishRolloutGroup() {
    if (!this.rolloutGroup.length) return;
    if (this.run && this.run.mode !== 'step') { this.rolloutGroup = []; return; }
    this.captions.push(cap.captionRollout(this.rolloutGroup, this.tree, this.method || ''));
    this.hooks.caption(this.captions.join('<br>'));
    this.rolloutGroup = [];
  }

  // The server stores the final plan before it logs `finished`, so after that event the
  // summary has it. After a cancel without that event (cancel()'s fallback) the summary may
  // still say running while the iteration in progress ends: ask again, at most 40 times
  // 100 ms apart, before taking the summary as it is.
  async fetchPlan(tries = 40) {
    if (!this.run) return;
    const id = this.run.id;
    try {
      const r = await api.run(id);
      if (!this.run || this.run.id !== id) return;
      if ((r.status === 'running' || r.status === 'paused') && !r.plan && tries > 0 && ['finished', 'cancelled', 'error'].includes(this.run.status)) {
        setTimeout(() => this.fetchPlan(tries - 1), 100);
        return;
      }
      this.finish(r);
    } catch (e) {
      this.hooks.error(e);
    }
  }

  finish(r) {
    if (!this.run || this.finishedId === this.run.id) return; // the stream's end and a poll may both get here
    if (r.plan) this.finishedId = this.run.id;
    this.flushQueue();
    this.run.status = r.status;
    this.run.progress = r.progress || this.run.progress;
    this.run.result = r.result || this.run.result;
    this.plan = r.plan || null;
    if (this.stream) { this.stream.close(); this.stream = null; }
    const cancelled = r.status === 'cancelled' || (r.result && r.result.status === 'cancelled');
    this.setStatus(r.status === 'error' ? 'error' : cancelled ? 'cancelled' : 'finished');
    this.hooks.finished(r);
  }
}

export { NONE };
