// Compare: two methods on one map, metrics side by side, the same numbers as the API.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, closeBrowser, waitState, api, poll } from '../lib/harness.mjs';

after(closeBrowser);

test('compare tripod and the free gait on flat', async () => {
  const app = await openApp('map=flat&method=tripod');
  try {
    const { page, errors } = app;
    // the page's requests about each run: its event stream, and its summary
    const seen = {};
    page.on('request', (r) => {
      const m = /^\/api\/runs\/([^/]+)(\/events)?$/.exec(new URL(r.url()).pathname);
      if (!m || r.method() !== 'GET') return;
      const k = seen[m[1]] || (seen[m[1]] = { streams: 0, summaries: 0 });
      if (m[2]) k.streams++; else k.summaries++;
    });
    await page.click('.tabs button[data-tab=compare]');
    for (const box of await page.locator('#compare-methods input').all()) {
      const v = await box.getAttribute('value');
      if ((await box.isChecked()) !== ['tripod', 'free-gait'].includes(v)) await box.click();
    }
    await page.click('#compare-run');
    const s = await waitState(page, (s) => s.compare.length === 2 && s.compare.every((c) => c.advance !== null));
    // each compared run was followed by its event stream and its summary read once, for
    // the plan at its end (never polled)
    for (const c of s.compare) assert.deepEqual(seen[c.id], { streams: 1, summaries: 1 }, `${c.method}: ${JSON.stringify(seen)}`);
    assert.deepEqual(s.compare.map((c) => c.method), ['tripod', 'free-gait']);
    assert.equal(await page.locator('table.compare tr[data-method]').count(), 2);
    for (const c of s.compare) {
      const direct = await api('POST', '/api/runs', { map: 'flat', method: c.method, seed: 1 });
      // bounded: at most 60 s for a gait on flat
      const r = await poll(async () => {
        const q = await api('GET', `/api/runs/${direct.body.id}`);
        return q.body.status === 'running' ? null : q;
      }, `run ${direct.body.id} to end`, { tries: 300, ms: 200 });
      assert.equal(c.steps, r.body.result.steps, `${c.method} steps`);
      assert.equal(c.advance, r.body.result.advance, `${c.method} advance`);
      const cell = await page.textContent(`table.compare tr[data-method="${c.method}"] td[data-col=steps]`);
      assert.equal(cell, String(r.body.result.steps));
    }
    assert.equal(await page.locator('.compare-card canvas').count(), 2);
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});

// Every wait of the comparison is bounded: a run that never ends (here the server's answers
// are replaced: its event stream sends a snapshot that says "running", then nothing) is
// given up after its time limit (the server's cap, limits.max_time_s of GET /api/health, as
// none is set) plus 30 s, with a message on its card, and cancelled. The run is followed by
// its event stream, as the run view follows its run: its summary is never polled while it
// runs. The page's clock is Playwright's fake one, moved on past the bound at once.
test('compare: a run that never ends times out with a message and is cancelled', async () => {
  const cap = (await api('GET', '/api/health')).body.limits.max_time_s;
  const app = await openApp('map=flat&method=tripod');
  try {
    const { page, errors } = app;
    const cancelled = [], summaries = [], streams = [];
    await page.route('**/api/runs**', async (route) => {
      const req = route.request();
      const url = new URL(req.url());
      if (req.method() === 'POST' && url.pathname === '/api/runs') {
        return route.fulfill({ status: 201, contentType: 'application/json', body: JSON.stringify({ id: 'rnever', status: 'running', mode: 'run' }) });
      }
      if (url.pathname === '/api/runs/rnever/events' && req.method() === 'GET') {
        streams.push(url.pathname);
        const snap = { seq: 0, type: 'snapshot', run: { id: 'rnever', status: 'running', progress: { iterations: 1, steps: 0, advance: 0 } }, nodes: [], root: null, master_branch: [], states: [], gait: [] };
        // retry: an hour, so the browser does not reconnect within the test
        return route.fulfill({ status: 200, contentType: 'text/event-stream', body: `retry: 3600000\nid: 0\nevent: batch\ndata: ${JSON.stringify([snap])}\n\n` });
      }
      if (url.pathname === '/api/runs/rnever' && req.method() === 'GET') {
        summaries.push(url.pathname);
        return route.fulfill({ status: 200, contentType: 'application/json', body: JSON.stringify({ id: 'rnever', status: 'running', progress: { iterations: 1, steps: 0, advance: 0 } }) });
      }
      if (url.pathname === '/api/runs/rnever' && req.method() === 'DELETE') {
        cancelled.push(url.pathname);
        return route.fulfill({ status: 200, contentType: 'application/json', body: JSON.stringify({ id: 'rnever', status: 'cancelled' }) });
      }
      return route.continue();
    });
    await page.clock.install();
    await page.click('.tabs button[data-tab=compare]');
    for (const box of await page.locator('#compare-methods input').all()) {
      const v = await box.getAttribute('value');
      if ((await box.isChecked()) !== (v === 'tripod')) await box.click();
    }
    await page.click('#compare-run');
    // the run is followed: its card shows the snapshot's progress
    await poll(() => page.evaluate(() => /running: 1 iteration/.test(document.querySelector('.compare-card[data-method=tripod] .m').textContent)), 'the compared run to be followed', { tries: 50, ms: 100 });
    // a minute of the page's time short of the bound: still followed, not given up
    await page.clock.fastForward((cap + 30 - 60) * 1000);
    await page.clock.runFor(1000);
    assert.doesNotMatch(await page.textContent('.compare-card[data-method=tripod] .m'), /no result/);
    await page.clock.fastForward(70 * 1000);
    const text = await poll(async () => {
      await page.clock.runFor(1000);
      const t = await page.textContent('.compare-card[data-method=tripod] .m');
      return /no result/.test(t) ? t : null;
    }, 'the timeout message', { tries: 50, ms: 100 });
    assert.equal(text, `no result within ${cap + 30} s (its time limit is ${cap} s): cancelled`);
    assert.deepEqual(cancelled, ['/api/runs/rnever']);
    // followed by its stream, once, and never polled
    assert.deepEqual(streams, ['/api/runs/rnever/events']);
    assert.deepEqual(summaries, [], 'the running run\'s summary was polled');
    const s = await page.evaluate(() => window.hexplan.state.compare);
    assert.deepEqual(s.map((c) => [c.method, c.status]), [['tripod', 'error']]);
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});

// A stream the server refuses (503: all its streams in use) is not the end of the run:
// the page reads the run's summary once, opens the stream again 2 s later, and takes the
// run's end from it (then its summary, once, for the plan). Answers replaced by a route.
test('compare: a refused event stream is opened again, and the run followed to its end', async () => {
  const app = await openApp('map=flat&method=tripod', { allowErrors: [/503/] });
  try {
    const { page } = app;
    const streams = [], summaries = [];
    const result = { status: 'goal', stop: 'reached_goal', reached_goal: true, advance: 1.25, steps: 3, avg_step_length: 0.4167, mean_margin: 0.1, planning_time_s: 0.01, time_per_step_ms: 3.3, nodes: 0, rollouts: 0 };
    const plan = { format: 'hexplan.plan/1', states: [{ body: [0, 0, 0] }, { body: [0.6, 0, 0] }, { body: [1.25, 0, 0] }], result };
    await page.route('**/api/runs**', async (route) => {
      const req = route.request();
      const url = new URL(req.url());
      if (req.method() === 'POST' && url.pathname === '/api/runs') {
        return route.fulfill({ status: 201, contentType: 'application/json', body: JSON.stringify({ id: 'rbusy', status: 'running', mode: 'run' }) });
      }
      if (url.pathname === '/api/runs/rbusy/events') {
        streams.push(Date.now());
        if (streams.length === 1) return route.fulfill({ status: 503, contentType: 'application/json', headers: { 'Retry-After': '2' }, body: JSON.stringify({ error: { code: 'too_many_streams', message: '28 event streams are open' } }) });
        const snap = { seq: 9, type: 'snapshot', run: { id: 'rbusy', status: 'finished', progress: { iterations: 3, steps: 3, advance: 1.25 }, result }, nodes: [], root: null, master_branch: [], states: [], gait: [] };
        return route.fulfill({ status: 200, contentType: 'text/event-stream', body: `retry: 3600000\nid: 9\nevent: batch\ndata: ${JSON.stringify([snap])}\n\n` });
      }
      if (url.pathname === '/api/runs/rbusy' && req.method() === 'GET') {
        summaries.push(streams.length);
        const running = streams.length < 2;
        return route.fulfill({ status: 200, contentType: 'application/json', body: JSON.stringify({ id: 'rbusy', status: running ? 'running' : 'finished', progress: { iterations: running ? 1 : 3, steps: running ? 0 : 3, advance: running ? 0 : 1.25 }, result: running ? null : result, plan: running ? null : plan }) });
      }
      if (url.pathname === '/api/runs/rbusy' && req.method() === 'DELETE') {
        return route.fulfill({ status: 200, contentType: 'application/json', body: JSON.stringify({ id: 'rbusy', status: 'cancelled' }) });
      }
      return route.continue();
    });
    await page.click('.tabs button[data-tab=compare]');
    for (const box of await page.locator('#compare-methods input').all()) {
      const v = await box.getAttribute('value');
      if ((await box.isChecked()) !== (v === 'tripod')) await box.click();
    }
    await page.click('#compare-run');
    const s = await waitState(page, (s) => s.compare.length === 1 && s.compare[0].steps !== null, undefined, 20000);
    assert.deepEqual(s.compare.map((c) => [c.method, c.status, c.steps, c.advance]), [['tripod', 'goal', 3, 1.25]]);
    // refused, read once (still running), opened again at least 2 s later; the end read once
    assert.equal(streams.length, 2);
    assert.ok(streams[1] - streams[0] >= 1900, `reopened after ${streams[1] - streams[0]} ms`);
    assert.deepEqual(summaries, [1, 2]);
    assert.match(await page.textContent('.compare-card[data-method=tripod] .m'), /^goal: advance 1\.250 m in 3 steps/);
  } finally {
    await app.close();
  }
});
