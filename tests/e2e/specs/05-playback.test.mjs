// Play back a plan: play advances the time, the slider scrubs it, the gait chart's cursor
// follows, and a URL opens a given map, method, seed and step.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, closeBrowser, state, waitState } from '../lib/harness.mjs';
import { expectScreenshot } from '../lib/screenshot.mjs';

after(closeBrowser);

test('play, pause and scrub a finished plan', async () => {
  const app = await openApp('map=flat&method=tripod&seed=1');
  try {
    const { page, errors } = app;
    await page.getByTestId('run-button').click();
    let s = await waitState(page, (s) => s.status === 'finished' && s.playback.steps > 0);
    const n = s.playback.steps;
    assert.equal(n, s.committedSteps);
    assert.equal(await page.getByTestId('playback-slider').getAttribute('max'), String(n));
    // scrub to the start, then play at 8x for a moment
    await page.getByTestId('playback-slider').fill('0');
    assert.equal((await state(page)).playback.t, 0);
    await page.selectOption('#speed', '8');
    await page.click('#play');
    s = await waitState(page, (s) => s.playback.t >= 2);
    assert.equal(s.playback.playing, true);
    await page.click('#play');
    s = await state(page);
    assert.equal(s.playback.playing, false);
    const t = s.playback.t;
    await page.waitForTimeout(200);
    assert.equal((await state(page)).playback.t, t, 'paused time stays');
    // keyboard: right arrow goes to the next whole step
    await page.locator('body').click({ position: { x: 700, y: 880 } }).catch(() => {});
    await page.getByTestId('map-canvas').focus();
    await page.keyboard.press('ArrowRight');
    s = await state(page);
    assert.equal(s.playback.t, Math.floor(t + 1e-9) + 1);
    assert.match(await page.textContent('#step-label'), new RegExp(`step ${s.playback.step} / ${n}`));
    // clicking a gait column moves there
    const box = await page.getByTestId('gait-chart').boundingBox();
    const [cx, cy] = await page.evaluate(() => window.hexplan.gaitCell(3, 1));
    await page.mouse.click(box.x + cx, box.y + cy);
    assert.equal((await state(page)).playback.step, 3);
    assert.match(await page.evaluate(() => location.hash), /step=3/);
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});

test('a URL opens a map, method, seed and step', async () => {
  const app = await openApp('map=hole&method=fast-mcts-expert&seed=1&broken=5&step=9');
  try {
    const { page, errors } = app;
    const s = await waitState(page, (s) => s.status === 'finished' && s.playback.steps > 0);
    assert.equal(s.map.name, 'hole');
    assert.equal(s.method, 'fast-mcts-expert');
    assert.deepEqual(s.broken, [5]);
    assert.equal(await page.getByTestId('seed-input').inputValue(), '1');
    assert.equal(s.playback.t, 9);
    assert.equal(s.playback.step, 9);
    assert.equal(s.gait[4].includes('support'), false);
    await page.waitForTimeout(300);
    await expectScreenshot(page, 'playback-hole-step9');
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});
