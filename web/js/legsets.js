// What a set of broken legs allows, as the server computes it (GET /api/legsets, docs/api.md):
// whether the robot can stand with them up from the start (docs/model.md §6.6) and whether
// it can walk (§7.4, the planner's check_stance: the leg whose swing is impossible, the legs
// that would have to hold the body meanwhile, the best margin they reach). The page copies
// none of that geometry: it asks for all 63 sets at a bm_min once and looks them up.
import { api } from './api.js';

const byBmMin = new Map();   // bm_min -> Map("1,3" -> the set's answer)
const pending = new Map();   // bm_min -> the request in flight
const failed = new Map();    // bm_min -> the error of its last request
const listeners = new Set();

const keyOf = (legs) => [...legs].map(Number).sort((a, b) => a - b).join(',');

// Fetches every set at bm_min (once; later calls share the request). Resolves when the
// answer is kept; a failure is kept too (legsetError) and the listeners are told either way.
export function loadLegsets(bmMin) {
  if (byBmMin.has(bmMin)) return Promise.resolve();
  if (pending.has(bmMin)) return pending.get(bmMin);
  const p = api.legsets(bmMin).then((r) => {
    const sets = new Map();
    for (const s of r.sets) sets.set(keyOf(s.broken), { ...s, bm_min: r.bm_min });
    byBmMin.set(bmMin, sets);
    failed.delete(bmMin);
  }, (e) => {
    failed.set(bmMin, e);
  }).finally(() => {
    pending.delete(bmMin);
    for (const fn of listeners) fn();
  });
  pending.set(bmMin, p);
  return p;
}

// The server's answer for the set `broken` (legs 1-6) at bm_min, or undefined while it has
// not come (the request is then made; the listeners are told when it comes).
export function legset(bmMin, broken) {
  const sets = byBmMin.get(bmMin);
  if (sets) return sets.get(keyOf(broken));
  if (!pending.has(bmMin) && !failed.has(bmMin)) loadLegsets(bmMin);
  return undefined;
}
// Why the answer at bm_min did not come, or null.
export function legsetError(bmMin) {
  const e = failed.get(bmMin);
  return e ? e.message || String(e) : null;
}
export function onLegsets(fn) { listeners.add(fn); }
