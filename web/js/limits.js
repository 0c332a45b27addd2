// The server's limits, as the server that serves this page was started with
// (`GET /api/health` → `limits`, docs/api.md): compare's run slots, the planning-time cap,
// the parameter caps, how many ended runs the server keeps, the map format's limits. Read once at start, never
// copied into the page. A limit the server did not give is said (in the console and on
// the page) where it is needed, never replaced by a number of the page's own.

// The ones the page uses: the runs' and the map format's (the map editor's checks,
// mapmodel.js; the random field's count, mappanel.js).
export const USED_LIMITS = ['max_active_runs', 'max_time_s', 'max_nodes', 'max_run_threads', 'max_saved_runs',
  'map_coordinate_limit_m', 'map_max_shapes', 'map_max_polygon_vertices', 'map_max_points', 'map_max_random_count'];

let served = null;

// Takes GET /api/health's answer; returns the names of the used limits it lacks (or holds
// as something other than a finite number).
export function loadLimits(health) {
  served = health && typeof health.limits === 'object' && health.limits !== null ? health.limits : {};
  return USED_LIMITS.filter((n) => !hasLimit(n));
}
export function hasLimit(name) {
  return served !== null && typeof served[name] === 'number' && Number.isFinite(served[name]);
}
// The message for a limit the server did not give.
export function missingLimitMessage(names) {
  const list = [].concat(names).map((n) => `limits.${n}`).join(', ');
  return `The server did not give ${list} (GET /api/health): the page does not guess it.`;
}
// A limit's value; throws (with missingLimitMessage) when the server did not give it.
export function limit(name) {
  if (!hasLimit(name)) throw new Error(missingLimitMessage(name));
  return served[name];
}
// A limit's value, or undefined (for text that can say "the server's" instead).
export function limitOrUndefined(name) { return hasLimit(name) ? served[name] : undefined; }
// Every limit as served (the test hook shows it).
export function servedLimits() { return served ? { ...served } : null; }
