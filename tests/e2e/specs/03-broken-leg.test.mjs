// Break a leg and run sliding-mcts to the end: the gait chart shows that leg red or black,
// and yellow (broken_support) only in a transition that keeps the body still, before it is
// lifted for good (docs/model.md §7.3; checked in the test hook's cells, the chart's pixels
// and the server's plan). An impossible leg set shows the server's 422 message.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, closeBrowser, state, waitState, api } from '../lib/harness.mjs';

after(closeBrowser);

test('a broken leg is never a support leg in the gait chart', async () => {
  const app = await openApp('map=flat&method=sliding-mcts&seed=1&params=n_samp:60');
  try {
    const { page, errors } = app;
    await page.getByTestId('leg-toggle-2').click();
    assert.deepEqual((await state(page)).broken, [2]);
    assert.equal(await page.getByTestId('leg-toggle-2').getAttribute('aria-pressed'), 'true');
    assert.equal(await page.locator('#param-n_samp').inputValue(), '60');
    await page.getByTestId('run-button').click();
    const s = await waitState(page, (s) => s.status === 'finished' && s.run && s.run.result, null, 90000);
    assert.equal(await page.getByTestId('status').textContent(), 'finished');
    assert.ok(s.committedSteps > 5, `committed ${s.committedSteps} steps`);
    assert.equal(s.gaitColumns, s.committedSteps);
    const row = s.gait[1];
    assert.equal(row.length, s.committedSteps);
    assert.ok(row.every((c) => c === 'broken' || c === 'swing' || c === 'broken_support'), `L2 cells: ${[...new Set(row)].join(',')}`);
    assert.ok(!row.includes('support'));
    // once lifted (its first non-support column) it never carries load again
    const lifted = row.findIndex((c) => c !== 'broken_support');
    assert.ok(lifted >= 0, 'L2 is lifted');
    assert.ok(row.slice(lifted).every((c) => c !== 'broken_support'), `L2 cells: ${row.join(',')}`);
    const run = await api('GET', `/api/runs/${s.run.id}`);
    assert.equal(run.status, 200);
    const states = run.body.plan.states;
    // while it stood, the body stayed (a transition k with L2 as support has step 0)
    row.forEach((c, k) => { if (c === 'broken_support') assert.equal(states[k + 1].step, 0, `transition ${k + 1}`); });
    // the other legs do support
    assert.ok(s.gait[0].includes('support'));
    // the chart's pixels: yellow only where it stands (broken_support), red or black elsewhere
    const colours = await page.evaluate((n) => {
      const c = document.querySelector('[data-testid=gait-chart]');
      const g = c.getContext('2d');
      const dpr = c.width / c.getBoundingClientRect().width;
      const out = [];
      for (let k = 1; k <= n; k++) {
        const [x, y] = window.hexplan.gaitCell(k, 2);
        const d = g.getImageData(Math.floor(x * dpr), Math.floor(y * dpr), 1, 1).data;
        out.push([d[0], d[1], d[2]]);
      }
      return out;
    }, s.committedSteps);
    const yellow = ([r, g, b]) => r > 200 && g > 160 && b < 80;
    const red = ([r, g, b]) => r > 180 && g < 90 && b < 90;
    const black = ([r, g, b]) => r < 60 && g < 60 && b < 60;
    colours.forEach((c, k) => {
      if (row[k] === 'broken_support') assert.ok(yellow(c), `L2 cell ${k + 1} (broken_support) is yellow: ${JSON.stringify(c)}`);
      else assert.ok(red(c) || black(c), `L2 cell ${k + 1} is red or black: ${JSON.stringify(c)}`);
    });
    // and the metrics say how it went
    const metrics = await page.getByTestId('metrics').textContent();
    assert.match(metrics, /advance [0-9.]+ m in [0-9]+ steps/);
    // the server's plan agrees: L2 stands only in the states before the transition that
    // lifts it, and never lands again
    assert.ok(states.slice(lifted + 1).every((st) => st.contact[1] === false));
    assert.ok(states.slice(0, lifted + 1).every((st) => st.contact[1] === true));
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});

test('an impossible leg set shows the server message', async () => {
  // the refused run's 422 is logged by the browser as a failed request: that one is expected
  const app = await openApp('map=flat&method=free-gait', { allowErrors: [/422/] });
  try {
    const { page, errors } = app;
    for (const k of [1, 2, 3, 4]) await page.getByTestId(`leg-toggle-${k}`).click();
    assert.match(await page.textContent('#leg-message'), /Impossible/);
    await page.getByTestId('run-button').click();
    await waitState(page, (s) => s.status === 'error');
    assert.equal(await page.getByTestId('status').textContent(), 'error');
    // the message the server sent (422), shown next to the legs and in the metrics
    const direct = await api('POST', '/api/runs', { map: 'flat', method: 'free-gait', broken_legs: [1, 2, 3, 4] });
    assert.equal(direct.status, 422);
    const msg = direct.body.error.message;
    await page.waitForFunction((m) => document.querySelector('#leg-message').textContent.includes(m), msg);
    assert.ok((await page.getByTestId('metrics').textContent()).includes(msg));
    assert.deepEqual(errors.filter((e) => !/422/.test(e)), []);
  } finally {
    await app.close();
  }
});
