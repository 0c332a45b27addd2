// The page loads with the default map, the method registry and no console errors.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, closeBrowser, state } from '../lib/harness.mjs';
import { expectScreenshot } from '../lib/screenshot.mjs';

after(closeBrowser);

test('page loads with the default map and no console errors', async () => {
  const app = await openApp();
  try {
    const { page, errors } = app;
    const s = await state(page);
    assert.equal(s.status, 'idle');
    assert.equal(await page.getByTestId('status').textContent(), 'idle');
    assert.equal(s.map.name, 'hole');
    assert.equal(s.map.holes, 1);
    assert.equal(s.map.regions, 1);
    const methods = await page.getByTestId('method-select').locator('option').evaluateAll((os) => os.map((o) => o.value));
    assert.deepEqual(methods, ['tripod', 'wave', 'free-gait', 'mcts', 'fast-mcts-random', 'fast-mcts-expert', 'sliding-mcts']);
    const maps = await page.getByTestId('map-select').locator('option').evaluateAll((os) => os.map((o) => o.value));
    for (const m of ['flat', 'hole', 'segmented', 'trenches', 'bricks', 'random-300']) assert.ok(maps.includes(m), `map list has ${m}`);
    // every stable hook is there
    for (const id of ['map-canvas', 'method-select', 'seed-input', 'run-button', 'step-button', 'pause-button', 'cancel-button',
      'tree-view', 'gait-chart', 'playback-slider', 'status', 'metrics', 'save-map-button', 'map-name-input', 'map-select',
      ...[1, 2, 3, 4, 5, 6].map((k) => `leg-toggle-${k}`)]) {
      assert.equal(await page.getByTestId(id).count(), 1, `data-testid=${id}`);
    }
    // parameters come from /api/params with their defaults
    assert.equal(await page.locator('#param-n_samp').getAttribute('placeholder'), '500');
    await page.waitForTimeout(200);
    await expectScreenshot(page, 'initial');
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});
