// The method panel: the method list from GET /api/methods and a form for the parameters
// from GET /api/params (default, range, unit, help), showing the ones the chosen method
// reads. Only values that differ from the default are sent with a run.
import { usesExpert } from './methodkind.js';
import { hasLimit, limit } from './limits.js';

// Parameters the server narrows (docs/api.md Limits): the parameter and the limit of
// GET /api/health that caps it.
const CAPPED = { time_limit_s: 'max_time_s', max_nodes: 'max_nodes', threads: 'max_run_threads' };

// Which methods a parameter's `methods` text names ("all", "mcts methods", "rollouts",
// "free-gait, rollouts", "mcts, sliding-mcts", ...).
export function paramApplies(p, method, methods) {
  const info = methods.find((m) => m.name === method);
  const search = info ? info.search : false;
  return String(p.methods || 'all').split(',').map((t) => t.trim()).some((t) => {
    if (t === 'all') return true;
    if (t === 'mcts methods' || t === 'search') return search;
    if (t === 'rollouts') return usesExpert(method);
    return t === method;
  });
}

export class MethodPanel {
  constructor(els, onChange) {
    this.els = els; // {select, help, params, showAll}
    this.onChange = onChange;
    this.methods = [];
    this.params = [];
    this.values = {}; // name -> number (only the edited ones)
    els.select.addEventListener('change', () => { this.render(); this.onChange(); });
    els.showAll.addEventListener('change', () => this.render());
  }
  load(methods, params) {
    this.methods = methods;
    // the registry's range, narrowed to the server's cap where it has one; a cap the server
    // did not give leaves the registry's range and says so in the help (limits.js)
    this.params = params.map((p) => {
      const cap = CAPPED[p.name];
      if (!cap) return p;
      if (!hasLimit(cap)) return { ...p, help: `${p.help} (The server did not give its cap, limits.${cap}.)` };
      const max = Math.min(p.max, limit(cap));
      const zero = p.name === 'time_limit_s' ? `; 0 or empty: ${max} s` : '';
      return { ...p, max, help: `${p.help} (This server allows at most ${max}${zero}.)` };
    });
    const sel = this.els.select;
    sel.innerHTML = '';
    for (const m of methods) {
      const o = document.createElement('option');
      o.value = m.name; o.textContent = m.title || m.name;
      o.title = m.help || '';
      sel.appendChild(o);
    }
    if (methods.some((m) => m.name === 'sliding-mcts')) sel.value = 'sliding-mcts';
    this.render();
  }
  get method() { return this.els.select.value; }
  set method(v) { if (this.methods.some((m) => m.name === v)) { this.els.select.value = v; this.render(); } }
  info(name = this.method) { return this.methods.find((m) => m.name === name); }
  isSearch(name = this.method) { const i = this.info(name); return !!(i && i.search); }

  render() {
    const box = this.els.params;
    box.innerHTML = '';
    const info = this.info();
    this.els.help.textContent = info ? info.help : '';
    const all = this.els.showAll.checked;
    for (const p of this.params) {
      const applies = paramApplies(p, this.method, this.methods);
      if (!applies && !all) continue;
      const id = 'param-' + p.name;
      const label = document.createElement('label');
      label.htmlFor = id;
      label.textContent = p.name;
      label.title = `${p.help}\nDefault ${p.default}${p.unit && p.unit !== 'count' ? ' ' + p.unit : ''}, range [${p.min}, ${p.max}]${p.integer ? ', whole number' : ''}. Used by: ${p.methods}.`;
      if (!applies) label.style.opacity = '0.55';
      const wrap = document.createElement('span');
      const input = document.createElement('input');
      input.type = 'number'; input.id = id; input.dataset.param = p.name;
      input.min = p.min; input.max = p.max; input.step = p.integer ? 1 : 'any';
      input.placeholder = String(p.default);
      input.title = label.title;
      if (this.values[p.name] !== undefined) { input.value = this.values[p.name]; label.classList.add('changed'); }
      input.addEventListener('input', () => {
        const problem = this.check(p, input.value);
        input.classList.toggle('bad', !!problem);
        input.setCustomValidity(problem || '');
        if (input.value === '' || Number(input.value) === p.default) delete this.values[p.name];
        else if (!problem) this.values[p.name] = Number(input.value);
        label.classList.toggle('changed', this.values[p.name] !== undefined);
        this.onChange();
      });
      wrap.appendChild(input);
      if (p.unit && p.unit !== 'count') {
        const u = document.createElement('span'); u.className = 'unit'; u.textContent = p.unit; wrap.appendChild(u);
      }
      box.appendChild(label); box.appendChild(wrap);
    }
  }
  check(p, text) {
    if (text === '') return null;
    const v = Number(text);
    if (!Number.isFinite(v)) return `params.${p.name}: must be a number`;
    if (p.integer && !Number.isInteger(v)) return `params.${p.name}: must be a whole number`;
    if (v < p.min || v > p.max) return `params.${p.name}: must be in [${p.min}, ${p.max}], got ${v}`;
    return null;
  }
  // The first invalid entry, as a message, or null.
  problem() {
    for (const input of this.els.params.querySelectorAll('input[data-param]')) {
      const p = this.params.find((q) => q.name === input.dataset.param);
      const m = p && this.check(p, input.value);
      if (m) return m;
    }
    return null;
  }
  // The params to send: edited values that the method reads.
  requestParams(method = this.method) {
    const out = {};
    for (const [k, v] of Object.entries(this.values)) {
      const p = this.params.find((q) => q.name === k);
      if (p && paramApplies(p, method, this.methods)) out[k] = v;
    }
    return out;
  }
  value(name) {
    if (this.values[name] !== undefined) return this.values[name];
    const p = this.params.find((q) => q.name === name);
    return p ? p.default : undefined;
  }
  setValues(obj) {
    this.values = {};
    for (const [k, v] of Object.entries(obj || {})) if (this.params.some((p) => p.name === k)) this.values[k] = Number(v);
    this.render();
  }
}
