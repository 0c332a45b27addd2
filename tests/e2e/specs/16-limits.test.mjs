// The server's limits come from the server (GET /api/health `limits`), never from copies
// in the page: the page shows what the server it talks to serves; a lowered limit
// (served through a route that rewrites the health answer: `hexplan serve` has no flag to
// lower them) changes what compare does and says; a missing one is said, not guessed.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, closeBrowser, waitReady, api, poll } from '../lib/harness.mjs';

after(closeBrowser);

// Reloads the page with GET /api/health answered by `edit(the real answer)`.
async function withHealth(page, edit) {
  await page.route('**/api/health', async (route) => {
    const res = await route.fetch();
    const body = await res.json();
    await route.fulfill({ response: res, json: edit(body) });
  });
  await page.reload();
  await waitReady(page);
}

async function tickOnly(page, names) {
  for (const box of await page.locator('#compare-methods input').all()) {
    const v = await box.getAttribute('value');
    if ((await box.isChecked()) !== names.includes(v)) await box.click();
  }
}

test('the page reads the limits the server serves', async () => {
  const app = await openApp('map=flat&method=sliding-mcts');
  try {
    const { page } = app;
    const health = await api('GET', '/api/health');
    const served = health.body.limits;
    assert.equal(typeof served, 'object', 'GET /api/health has limits');
    for (const k of ['max_active_runs', 'max_time_s', 'max_nodes', 'max_run_threads', 'max_saved_runs'])
      assert.equal(typeof served[k], 'number', `limits.${k}`);
    const s = await page.evaluate(() => window.hexplan.state);
    assert.deepEqual(s.limits, served);
    // the parameters the server narrows take its caps as their ranges
    assert.equal(await page.getAttribute('#param-time_limit_s', 'max'), String(served.max_time_s));
    assert.equal(await page.getAttribute('#param-max_nodes', 'max'), String(served.max_nodes));
    assert.match(await page.getAttribute('#param-time_limit_s', 'title'), new RegExp(`This server allows at most ${served.max_time_s}; 0 or empty: ${served.max_time_s} s`));
  } finally {
    await app.close();
  }
});

// With the server's cap lowered to 2 active runs and 20 s, compare runs one at a time (a
// slot stays free for the main view) and gives a run up after 20 + 30 s, naming 20 s. The
// runs are answered by a route as never ending; the page's clock is Playwright's fake one.
test('compare follows the served limits: a lowered run cap and time cap', async () => {
  const app = await openApp('map=flat&method=tripod');
  try {
    const { page } = app;
    await withHealth(page, (h) => ({ ...h, limits: { ...h.limits, max_active_runs: 2, max_time_s: 20 } }));
    assert.equal(await page.getAttribute('#param-time_limit_s', 'max'), '20');
    const posts = [], cancelled = [];
    await page.route('**/api/runs**', async (route) => {
      const req = route.request();
      const url = new URL(req.url());
      if (req.method() === 'POST' && url.pathname === '/api/runs') {
        const id = `rnever${posts.length + 1}`;
        posts.push(id);
        return route.fulfill({ status: 201, contentType: 'application/json', body: JSON.stringify({ id, status: 'running', mode: 'run' }) });
      }
      const m = /^\/api\/runs\/(rnever\d)(\/events)?$/.exec(url.pathname);
      if (m && req.method() === 'DELETE') {
        cancelled.push(m[1]);
        return route.fulfill({ status: 200, contentType: 'application/json', body: JSON.stringify({ id: m[1], status: 'cancelled' }) });
      }
      if (m && req.method() === 'GET' && !m[2]) {
        return route.fulfill({ status: 200, contentType: 'application/json', body: JSON.stringify({ id: m[1], status: 'running', progress: { iterations: 1, steps: 0, advance: 0 } }) });
      }
      if (m && m[2]) {
        // the event stream of a run that never ends: its snapshot, then nothing
        const snap = { seq: 0, type: 'snapshot', run: { id: m[1], status: 'running', progress: { iterations: 1, steps: 0, advance: 0 } }, nodes: [], states: [], gait: [] };
        return route.fulfill({ status: 200, contentType: 'text/event-stream', body: `retry: 3600000\nid: 0\nevent: batch\ndata: ${JSON.stringify([snap])}\n\n` });
      }
      return route.continue();
    });
    await page.clock.install();
    await page.click('.tabs button[data-tab=compare]');
    await tickOnly(page, ['tripod', 'wave', 'free-gait']);
    await page.click('#compare-run');
    await poll(() => page.evaluate(() => /running/.test(document.querySelector('.compare-card[data-method=tripod] .m').textContent)), 'the first compared run to be followed', { tries: 50, ms: 100 });
    // one run at a time: max_active_runs 2 less the main view's slot (the page's own 4
    // would have started all three)
    await new Promise((r) => setTimeout(r, 1000));
    assert.deepEqual(posts, ['rnever1']);
    await page.clock.fastForward('00:40');
    await page.clock.runFor(1000);
    assert.doesNotMatch(await page.textContent('.compare-card[data-method=tripod] .m'), /no result/, 'not given up before 20 + 30 s');
    await page.clock.fastForward('00:15');
    const text = await poll(async () => {
      await page.clock.runFor(1000);
      const t = await page.textContent('.compare-card[data-method=tripod] .m');
      return /no result/.test(t) ? t : null;
    }, 'the timeout message', { tries: 50, ms: 100 });
    assert.equal(text, 'no result within 50 s (its time limit is 20 s): cancelled');
    assert.deepEqual(cancelled, ['rnever1']);
    // its slot goes to the next method
    await poll(async () => { await page.clock.runFor(500); return posts.length === 2; }, 'the second run to start', { tries: 50, ms: 100 });
  } finally {
    await app.close();
  }
});

// A server that does not give a limit the page needs: the console and the page say which,
// and compare does not start rather than guess the server's caps.
test('a limit missing from GET /api/health is said, and compare does not guess it', async () => {
  const app = await openApp('map=flat&method=tripod', { allowErrors: [/did not give limits\.max_active_runs, limits\.max_time_s/, /Compare: The server did not give limits\.max_active_runs/] });
  try {
    const { page, errors } = app;
    await withHealth(page, (h) => { const l = { ...h.limits }; delete l.max_active_runs; delete l.max_time_s; return { ...h, limits: l }; });
    assert.ok(errors.some((e) => /console\.error: The server did not give limits\.max_active_runs, limits\.max_time_s \(GET \/api\/health\)/.test(e)), errors.join('\n'));
    // the time cap's parameter keeps the registry's range and says the cap is unknown
    assert.match(await page.getAttribute('#param-time_limit_s', 'title'), /The server did not give its cap, limits\.max_time_s/);
    const posts = [];
    page.on('request', (r) => { if (r.method() === 'POST' && new URL(r.url()).pathname === '/api/runs') posts.push(r.url()); });
    await page.click('.tabs button[data-tab=compare]');
    await tickOnly(page, ['tripod']);
    await page.click('#compare-run');
    await page.waitForFunction(() => /Compare cannot start/.test(document.querySelector('#toast').textContent));
    assert.match(await page.textContent('#toast'), /Compare cannot start: The server did not give limits\.max_active_runs \(GET \/api\/health\)/);
    await new Promise((r) => setTimeout(r, 500));
    assert.deepEqual(posts, []);
  } finally {
    await app.close();
  }
});

// The map format's limits (coordinates, shapes, polygon vertices, footholds, the random
// field's count) are the server's too: GET /api/health `limits.map_*`, the numbers its map
// validation uses. The editor checks a map by the served numbers before it saves (so a
// lowered one refuses what the page's old copies allowed), and with one missing it says
// which, in the console and on the page, and does not save rather than guess.
const MAP_LIMITS = ['map_coordinate_limit_m', 'map_max_shapes', 'map_max_polygon_vertices', 'map_max_points', 'map_max_random_count'];

async function saveAs(page, name) {
  await page.fill('#map-name', name);
  await page.click('#save-map');
  await page.waitForFunction(() => /Not saved|Saved/.test(document.querySelector('#toast').textContent));
  return page.textContent('#toast');
}

test('the map editor checks maps by the map limits the server serves', async () => {
  const NAME = `lim-${Date.now().toString(36)}`;
  const app = await openApp('map=hole&method=tripod');
  try {
    const { page } = app;
    const served = (await api('GET', '/api/health')).body.limits;
    for (const k of MAP_LIMITS) assert.equal(typeof served[k], 'number', `limits.${k}`);
    assert.deepEqual((await page.evaluate(() => window.hexplan.state)).limits, served);
    // the random field's count input takes the served cap as its maximum
    assert.equal(await page.getAttribute('#random-count', 'max'), String(served.map_max_random_count));
    // hole: bounds x -2..10.5, one region and one hole. With the served limits lowered just
    // below what the map holds, each is refused naming the served number; nothing is saved.
    const hole = (await api('GET', '/api/maps/hole')).body;
    const reach = Math.max(...['xmin', 'xmax', 'ymin', 'ymax'].map((k) => Math.abs(hole.bounds[k])));
    const shapes = Math.max(hole.regions.length, hole.holes.length);
    const cases = [
      [{ map_coordinate_limit_m: reach - 0.5 }, `map.bounds: coordinates must lie within ±${reach - 0.5} m`],
      [{ map_max_shapes: shapes - 1 }, `holds more than ${shapes - 1} shapes`],
    ];
    for (const [lowered, message] of cases) {
      await withHealth(page, (h) => ({ ...h, limits: { ...h.limits, ...lowered } }));
      const text = await saveAs(page, NAME);
      assert.ok(text.includes(`Not saved: `) && text.includes(message), `${JSON.stringify(lowered)}: ${text}`);
      assert.equal((await api('GET', `/api/maps/${NAME}`)).status, 404, 'not saved');
    }
    // with the served limits as they are, the same map saves
    await page.unroute('**/api/health');
    await page.reload();
    await waitReady(page);
    assert.match(await saveAs(page, NAME), /Saved/);
    assert.equal((await api('GET', `/api/maps/${NAME}`)).status, 200);
  } finally {
    await app.close();
    await api('DELETE', `/api/maps/${NAME}`);
  }
});

test('a map limit missing from GET /api/health is said, and the editor does not guess it', async () => {
  const NAME = `nolim-${Date.now().toString(36)}`;
  const app = await openApp('map=hole&method=tripod', { allowErrors: [/did not give limits\.map_max_shapes, limits\.map_max_random_count/] });
  try {
    const { page, errors } = app;
    await withHealth(page, (h) => { const l = { ...h.limits }; delete l.map_max_shapes; delete l.map_max_random_count; return { ...h, limits: l }; });
    assert.ok(errors.some((e) => /console\.error: The server did not give limits\.map_max_shapes, limits\.map_max_random_count \(GET \/api\/health\)/.test(e)), errors.join('\n'));
    // hole has shapes: the check that needs the missing limit says so, and nothing is saved
    const text = await saveAs(page, NAME);
    assert.match(text, /Not saved: The server did not give limits\.map_max_shapes \(GET \/api\/health\): the page does not guess it/);
    assert.equal((await api('GET', `/api/maps/${NAME}`)).status, 404);
    // the random field's count has no maximum of the page's own, and Generate says why not
    assert.equal(await page.getAttribute('#random-count', 'max'), null);
    await page.locator('#random-go').dispatchEvent('click');
    await page.waitForFunction(() => /Random field: The server did not give limits\.map_max_random_count/.test(document.querySelector('#toast').textContent));
  } finally {
    await app.close();
    await api('DELETE', `/api/maps/${NAME}`);
  }
});
