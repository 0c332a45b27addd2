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
