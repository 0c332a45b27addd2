// Compare: two methods on one map, metrics side by side, the same numbers as the API.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, closeBrowser, waitState, api, poll } from '../lib/harness.mjs';

after(closeBrowser);

test('compare tripod and the free gait on flat', async () => {
  const app = await openApp('map=flat&method=tripod');
  try {
    const { page, errors } = app;
    await page.click('.tabs button[data-tab=compare]');
    for (const box of await page.locator('#compare-methods input').all()) {
      const v = await box.getAttribute('value');
      if ((await box.isChecked()) !== ['tripod', 'free-gait'].includes(v)) await box.click();
    }
    await page.click('#compare-run');
    const s = await waitState(page, (s) => s.compare.length === 2 && s.compare.every((c) => c.advance !== null));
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
// are replaced by one that always says "running") is given up after its time limit (the
// server's 300 s cap, as none is set) plus 30 s, with a message on its card, and cancelled.
// The page's clock is Playwright's fake one, moved on by six minutes at once.
test('compare: a run that never ends times out with a message and is cancelled', async () => {
  const app = await openApp('map=flat&method=tripod');
  try {
    const { page, errors } = app;
    const cancelled = [];
    await page.route('**/api/runs**', async (route) => {
      const req = route.request();
      const url = new URL(req.url());
      if (req.method() === 'POST' && url.pathname === '/api/runs') {
        return route.fulfill({ status: 201, contentType: 'application/json', body: JSON.stringify({ id: 'rnever', status: 'running', mode: 'run' }) });
      }
      if (url.pathname === '/api/runs/rnever' && req.method() === 'GET') {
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
    // the run is being polled: its card says running
    await poll(() => page.evaluate(() => /running/.test(document.querySelector('#compare-grid').textContent)), 'the compared run to be polled', { tries: 50, ms: 100 });
    await page.clock.fastForward('06:00');
    const text = await poll(async () => {
      await page.clock.runFor(1000);
      const t = await page.textContent('.compare-card[data-method=tripod] .m');
      return /no result/.test(t) ? t : null;
    }, 'the timeout message', { tries: 50, ms: 100 });
    assert.equal(text, 'no result within 330 s (its time limit is 300 s): cancelled');
    assert.deepEqual(cancelled, ['/api/runs/rnever']);
    const s = await page.evaluate(() => window.hexplan.state.compare);
    assert.deepEqual(s.map((c) => [c.method, c.status]), [['tripod', 'error']]);
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});
