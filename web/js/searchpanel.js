// The search panel: tree statistics, the phase bar, the caption, the UCB teaching panel (one
// stepped iteration's numbers: the selection table, J's four terms or the pass rule) and
// the node inspector (GET /api/runs/{id}/nodes/{n}, drawn on the map).
import { isFast, isSliding, isStandard, usesExpert } from './methodkind.js';
import { api } from './api.js';
import { $, $$, fmt, fmtCount, setText, setHtml, setDisabled } from './ui.js';
import { NONE } from './tree.js';
import { fastChoice, choiceWords, fixedD, rowFigures, depthBelowRoot, depthText } from './caption.js';
import { plural } from './shown.js';
import { term } from './glossary.js';

const f3 = (v) => (Number.isFinite(v) ? v.toFixed(3) : '∞');
const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c]));
// Rows of one selection table shown at most; the chosen child is always among them.
const MAX_ROWS = 12;
// Fast-MCTS's teaching case: flat with the opposite pair L3+L6 broken needs 18 iterations
// (`hexplan plan --map flat --method fast-mcts-random --broken 3,6 --seed 1`), each with
// its backtrack, fan of rollouts and master-branch decision.
const TEACH_CASE = 'map=flat&method=fast-mcts-random&seed=1&broken=3,6';

export function installSearchPanel(ctx) {
  const { app, view, run, treeView, methods } = ctx;
  let teachLevel = -1; // which level of the selected path the table shows (-1: the last)
  let nodeRequest = 0;

  function update() {
    const r = run.run;
    if (!r || r.mode !== 'step') setHtml($('#caption'), defaultCaption());
    treeView.emptyText = r && !methods.isSearch(r.method) ? `${r.method} is a gait: it does not search, so there is no tree.` : '';
    updateTreeStats();
  }

  function updateTreeStats() {
    const t = run.tree;
    const lay = treeView.lay;
    const r = run.run;
    setText($('#tree-stats'), t.count
      ? `${fmtCount(t.count)} nodes · root ${t.root}${lay ? ` · ${fmtCount(lay.nodes)} shown` : ''}${lay && lay.collapsed ? ` · ${fmtCount(lay.collapsed)} folded` : ''}${r ? ` · iteration ${r.progress ? r.progress.iterations : run.iterations}` : ''}`
      : '');
    setText($('#value-range'), Number.isFinite(t.vmin) ? `value ${t.vmin.toFixed(2)} … ${t.vmax.toFixed(2)}` : 'value');
    setDisabled($('#phase-next'), !run.phasesPending);
  }

  function setPhase(p) {
    const labels = isFast(run.method || methods.method)
      ? { select: 'backtrack', expand: 'expand all', rollout: 'rollouts', backup: 'master branch' }
      : { select: 'select', expand: 'expand', rollout: 'rollout', backup: 'backup' };
    const order = ['select', 'expand', 'rollout', 'backup'];
    const idx = p ? order.indexOf(p) : -1;
    for (const el of $$('#phase-bar .phase')) {
      const k = order.indexOf(el.dataset.phase);
      el.textContent = labels[el.dataset.phase];
      el.classList.toggle('current', k === idx);
      el.classList.toggle('done', idx >= 0 && k < idx);
    }
    if (p === 'select') teachLevel = -1;
    updateTreeStats();
  }

  function defaultCaption() {
    const r = run.run;
    if (r && r.mode === 'run' && run.active) return 'Planning to the end: the tree grows live from the event stream. The phases of each iteration (select, expand, rollout, backup) are streamed only in step mode: use <b>Step</b> to follow them.';
    if (r && !run.active && run.plan) return `${run.uiStatus === 'cancelled' ? 'Cancelled' : 'Finished'}: ${plural(run.plan.states.length - 1, 'step')} committed. Click a node to see its numbers and position on the map; scrub the timeline or press <b>Space</b> to replay the plan.`;
    return methods.isSearch()
      ? 'Press <b>Step 1</b> to run one iteration of the search phase by phase; the caption explains each phase.'
      : 'This method is a gait, not a search: each step is one transition. Pick an MCTS method to see a tree.';
  }

  function setCaption(html) {
    const c = $('#caption');
    setHtml(c, html || defaultCaption());
    c.scrollTop = c.scrollHeight;
  }

  // ---- the teaching panel -----------------------------------------------------------------
  function renderTeach() {
    const box = $('#teach');
    const t = run.teach;
    if (!t || (!t.select && !t.backup && !t.rollout && !t.fast)) { box.hidden = true; box.innerHTML = ''; return; }
    box.hidden = false;
    const parts = [];
    const method = run.method || '';
    if (t.fast) parts.push(fastTable(t.fast, method));
    if (t.select) parts.push(selectTable(t.select, method));
    if (isSliding(method) && t.backup && t.backup.terms) parts.push(jTerms(t));
    if (isStandard(method) && (t.rollout || t.backup)) parts.push(passRule(t));
    box.innerHTML = parts.join('');
    for (const b of box.querySelectorAll('[data-level]')) {
      b.addEventListener('click', () => { teachLevel = Number(b.dataset.level); renderTeach(); });
    }
    for (const tr of box.querySelectorAll('tr[data-node]')) {
      tr.addEventListener('click', () => selectNode(Number(tr.dataset.node)));
    }
  }

  function selectTable(sel, method) {
    const levels = sel.levels;
    if (!levels.length) {
      return `<div class="teach-h">Select: the search root, node ${sel.path[0] ?? '?'}, is not fully expanded, so no UCB choice is made; it is expanded next.</div>`;
    }
    const k = teachLevel >= 0 && teachLevel < levels.length ? teachLevel : levels.length - 1;
    const L = levels[k];
    const d = L.digits ?? 3, fx = (v) => fixedD(v, d);
    const meanName = isStandard(method) ? 'X = passes / n' : 'value (max J)';
    // level i decides at the node of depth i below the search root
    const chips = levels.length > 1
      ? `<div class="teach-levels">depth ${levels.map((l, i) => `<button class="small${i === k ? ' active' : ''}" data-level="${i}" title="the choice made at node ${l.parent} (depth ${i})">${i}: ${l.parent}→${l.chosen}</button>`).join('')}</div>`
      : '';
    const rows = L.rows.slice();
    rows.sort((a, b) => (a.skipped - b.skipped) || (b.ucb - a.ucb));
    let shown = rows.slice(0, MAX_ROWS);
    if (!shown.some((r) => r.chosen)) shown = shown.slice(0, MAX_ROWS - 1).concat(rows.filter((r) => r.chosen));
    const more = rows.length - shown.length;
    const body = shown.map((r) => {
      if (r.skipped) return `<tr class="skipped" data-node="${r.id}"><td>${r.id}</td><td>${r.visits}</td><td>${fx(r.mean)}</td><td colspan="2">exhausted: skipped</td></tr>`;
      const g = rowFigures(r, d);
      return `<tr class="${r.chosen ? 'chosen' : ''}" data-node="${r.id}"><td>${r.chosen ? '▶ ' : ''}${r.id}</td><td>${r.visits}</td><td>${g.mean}</td><td>${g.explore}</td><td>${g.ucb}</td></tr>`;
    }).join('');
    return `<div class="teach-h">Select at node <b>${L.parent}</b> (${term('depth', 'depth')} ${k}; depth counts levels below the search root, node ${sel.path[0]}): N = ${L.parentVisits} visits, C = ${fmt(L.c, 3)}. `
      + `${term('ucb', 'UCB')} = ${meanName === 'value (max J)' ? 'value' : 'X'} + C·√(2 ln N / n); the largest wins${L.skipped ? `, ${L.skipped} exhausted child${L.skipped === 1 ? ' is' : 'ren are'} skipped` : ''}.</div>`
      + chips
      + `<table class="teach-table" data-digits="${d}"><tr><th>child</th><th>n</th><th>${meanName}</th><th>C·√(2 ln N/n)</th><th>UCB</th></tr>${body}</table>`
      + `<div class="teach-h" data-choice>Picked node <b>${L.chosen}</b> (depth ${k + 1}) with ${choiceWords(L)}.${d > 3 ? ` Shown to ${d} decimals, so that the lead shows.` : ''} Each row's exploration term is shown as its UCB − value, so the figures add up.</div>`
      + (more > 0 ? `<div class="teach-more">… ${more} more children</div>` : '');
  }

  // Fast-MCTS (docs/model.md §8.6): the node the search backtracked to, its new children
  // with where their rollouts ended (reach), the farthest, and whether it beats the master
  // branch's reach B (then its rollout becomes the master branch).
  function fastTable(f, method) {
    const policy = usesExpert(method) ? 'expert (free gait)' : 'random';
    const where = f.node === f.farEnd
      ? `node <b>${f.node}</b>, the master branch's far end`
      : `node <b>${f.node}</b>, ${f.levelsUp} level${f.levelsUp === 1 ? '' : 's'} up from the master branch's far end (node ${f.farEnd}), the nearest node on it not yet expanded`;
    const head = `<div class="teach-h">Backtrack to ${where}. Best so far: B = <b data-best="${f.best}">${f3(f.best)}</b> m (the master branch's reach). `
      + `Expand all: ${f.children.length} new child${f.children.length === 1 ? '' : 'ren'}, each rolled out (${policy}) to the goal or until stuck; reach = where the rollout ended.</div>`;
    if (!f.children.length) return head + `<div class="teach-h">Node ${f.node} has no new child: nothing to roll out.</div>`;
    const { chosen, replaces } = fastChoice(f);
    const pending = f.phase === 'expand';  // the rollouts have not come yet
    const rows = f.children.map((c, k) => ({ ...c, k })).sort((a, b) => (b.reach - a.reach) || (a.k - b.k));
    const shown = rows.slice(0, MAX_ROWS);
    const more = rows.length - shown.length;
    const body = shown.map((c) => `<tr class="${c.id === chosen.id && !pending ? 'chosen' : ''}" data-node="${c.id}" data-reach="${c.reach}">`
      + `<td>${c.id === chosen.id && !pending ? '▶ ' : ''}${c.id}</td><td>${c.support}</td>`
      + `<td>${c.rolled ? c.steps : 'none'}</td><td>${f3(c.reach)}</td><td>${f3(c.reach - f.best)}</td></tr>`).join('');
    let verdict;
    if (pending) verdict = 'Rollouts to come.';
    else if (replaces) verdict = `Farthest: node <b>${chosen.id}</b> at ${f3(chosen.reach)} m &gt; B = ${f3(f.best)} m: its rollout's ${chosen.steps} state${chosen.steps === 1 ? '' : 's'} join the tree as a chain, the new <span class="master">${term('master', 'master branch')}</span>${f.master ? ` (${Math.max(0, f.master.path.length - 1)} transitions, reach ${f3(f.master.reach)} m)` : ''}. The next iteration backtracks from its far end.`;
    else verdict = `Farthest: node <b>${chosen.id}</b> at ${f3(chosen.reach)} m, not beyond B = ${f3(f.best)} m: the master branch stays; the next iteration backtracks further up it.`;
    // A search that reaches the goal in its first iteration (its first rollout went all the
    // way) has no backtracking to show: the panel says so and offers a case that has.
    const m = app.doc.map;
    const goal = Math.hypot(m.goal.x - m.start.x, m.goal.y - m.start.y);
    const oneShot = f.phase === 'done' && replaces && run.iterations <= 1 && chosen.reach >= goal - 1e-9;
    const hint = oneShot
      ? `<div class="teach-h teach-hint" data-one-iteration>The search reached the goal in this one iteration, so there is no backtracking to see. `
        + `For a search that needs many (the master branch growing, then the search backtracking up it): <a href="#${TEACH_CASE}" data-teach-case>flat with L3 and L6 broken</a>.</div>`
      : '';
    return head
      + `<div class="teach-h" data-verdict="${pending ? 'pending' : replaces ? 'replaces' : 'stays'}">${verdict}</div>` + hint
      + `<table class="teach-table fast-table"><tr><th>child</th><th>${term('support', 'support')}</th><th>rollout steps</th><th>reach m</th><th>reach − B</th></tr>${body}</table>`
      + (more > 0 ? `<div class="teach-more">… ${more} more children (nearer)</div>` : '');
  }

  function jTerms(t) {
    const b = t.backup;
    const names = [['w_sim_step', 'J_SimStepL', 'rollout advance per step'], ['w_step_exp', 'J_StepExp', 'mean step length on the path'],
      ['w_margin_exp', 'J_marginExp', 'mean stability margin on the path'], ['w_dis_to_par', 'J_disToPar', 'the step from its parent']];
    const rows = names.map(([w, n, what], i) => {
      const wv = run.paramValue(w);
      return `<tr><td title="${what}">${n}</td><td>${f3(b.terms[i])}</td><td>${fmt(wv, 2)}</td><td>${f3(wv * b.terms[i])}</td></tr>`;
    }).join('');
    return `<div class="teach-h">Score of the new node <b>${b.node}</b>: ${term('j', 'J')} = Σ w·term = <b>${f3(b.score)}</b>; the backup keeps the maximum up to the root.</div>`
      + `<table class="teach-table"><tr><th>term</th><th>value</th><th>weight</th><th>w·term</th></tr>${rows}</table>`;
  }

  function passRule(t) {
    const sh = run.paramValue('sh');
    const root = run.tree.root;
    const rootAdv = run.tree.has(root) ? run.tree.advance[root] : NaN;
    const target = rootAdv + sh;
    const lines = [`<b>Pass rule:</b> a rollout passes when it gets SH = ${fmt(sh, 2)} m ahead of the search root (node ${root} at ${fmt(rootAdv, 2)} m), i.e. to ${fmt(target, 2)} m, or reaches the goal.`];
    if (t.rollout) {
      const verdict = t.backup ? (t.backup.score >= 0.5 ? '<span class="pass">pass (1)</span>' : '<span class="fail">no pass (0)</span>') : '…';
      lines.push(`This rollout from node ${t.rollout.node} took ${t.rollout.steps} step${t.rollout.steps === 1 ? '' : 's'} and reached ${fmt(t.rollout.advance, 2)} m: ${verdict}.`);
    } else if (t.backup) {
      lines.push(t.backup.score >= 0.5
        ? `The new node ${t.backup.node} itself lies SH ahead (or at the goal): <span class="pass">pass (1)</span> without a rollout.`
        : `Node ${t.backup.node} is a dead end or stuck: no rollout, <span class="fail">no pass (0)</span>.`);
    }
    return `<div class="teach-h">${lines.join('<br>')}</div>`;
  }

  // ---- the node inspector -----------------------------------------------------------------
  function clearNode() {
    app.nodeState = null;
    treeView.selected = NONE;
    $('#node-info').textContent = '';
  }

  function selectNode(id) {
    app.selectedNode = id;
    treeView.selected = id;
    treeView.layKey = ''; // the clicked node is never folded away
    app.nodeState = null;
    const n = run.tree.node(id);
    if (!n) { $('#node-info').textContent = ''; view.invalidate(); treeView.invalidate(); return; }
    const t = run.tree;
    $('#node-info').textContent =
      `node ${n.id}   parent ${n.parent ?? '—'}   ${depthWords(t, id)}   children ${n.children}\n` +
      `visits ${n.visits}   value ${fmt(n.value, 4)}\n` +
      `step ${fmt(n.step, 3)} m   advance ${fmt(n.advance, 3)} m   body (${fmt(n.x, 3)}, ${fmt(n.y, 3)})\n` +
      `support ${n.support}` +
      (id === t.root ? '\nthis is the current search root' : '') +
      (t.masterBranch.includes(id) ? '\non the master branch' : '');
    showInspector();
    view.invalidate();
    treeView.invalidate();
    // the server's full state of the node: feet, contact, faults and why, margin
    const r = run.run;
    if (!r) return;
    const req = ++nodeRequest;
    api.node(r.id, id).then((s) => {
      if (req !== nodeRequest || app.selectedNode !== id) return;
      app.nodeState = s;
      $('#node-info').textContent = describeNode(s, t);
      showInspector();
      view.invalidate();
    }).catch((e) => {
      if (req !== nodeRequest) return;
      // a released tree or a finished gait: the numbers above stay, with the reason
      $('#node-info').textContent += `\n(full state not available: ${e.message})`;
    });
  }

  // The inspector's depth, in the page's one convention (caption.js depthBelowRoot).
  // The inspector opens in view: the panel under the tree scrolls to it (and, in a window
  // narrow enough for the page itself to scroll, the page), with the least movement, and it
  // flashes once so the eye finds it.
  function showInspector() {
    const el = $('#node-info');
    el.scrollIntoView({ block: 'nearest', inline: 'nearest' });
    el.classList.remove('flash');
    void el.offsetWidth;
    el.classList.add('flash');
  }

  function depthWords(t, id) {
    const d = depthBelowRoot(t, id);
    if (d === null) return depthText(t, id);
    return d === 0 ? 'depth 0 (the search root)' : d > 0 ? `depth ${d} below the search root (node ${t.root})` : `depth ${d} (${-d} above the search root, node ${t.root})`;
  }

  function describeNode(s, t) {
    const legs = s.contact.map((c, i) => {
      const sup = s.support ? (s.support[i] ? 'support' : 'swing') : 'start';
      const where = `(${fmt(s.feet[i][0], 2)}, ${fmt(s.feet[i][1], 2)})`;
      return `  L${i + 1} ${c ? 'down' : 'up  '} ${s.support ? sup.padEnd(7) : '       '} ${where}${s.fault[i] ? `  fault: ${s.fault_reason[i]}` : s.broken && s.broken[i] ? '  broken, still carrying load' : ''}`;
    }).join('\n');
    return `node ${s.id}   parent ${s.parent ?? '—'}   ${depthWords(t, s.id)}   children ${s.children.length}${s.children.length ? ` (${s.children.slice(0, 8).join(', ')}${s.children.length > 8 ? ', …' : ''})` : ''}\n` +
      `visits ${s.visits}   value ${fmt(s.value, 4)}\n` +
      `body (${fmt(s.body[0], 3)}, ${fmt(s.body[1], 3)}) m   step ${fmt(s.step, 3)} m   advance ${fmt(s.advance, 3)} m\n` +
      `support state ${s.support_state ?? '— (start)'}   stability margin ${fmt(s.margin, 3)} m\n` +
      `legs (contact, role in the transition, foot):\n${legs}` +
      (s.search_root ? '\nthis is the current search root' : '') +
      (s.on_plan ? '\non the committed path' : '') +
      (t.masterBranch.includes(s.id) ? '\non the master branch' : '');
  }

  function bind() {
    $('#phase-next').addEventListener('click', () => run.nextPhase());
    $('#tree-scope').addEventListener('change', (e) => treeView.setScope(e.target.value));
    $('#tree-fit').addEventListener('click', () => treeView.fit());
    treeView.onSelect = (id) => selectNode(id);
    treeView.onDrawn = () => updateTreeStats();
  }

  return { update, updateTreeStats, setPhase, setCaption, defaultCaption, renderTeach, selectNode, clearNode, bind, esc };
}
