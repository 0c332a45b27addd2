// Break a leg and run sliding-mcts to the end: the gait chart shows that leg red or black,
// never yellow (checked in the test hook's cells and in the chart's pixels). An impossible
// leg set shows the server's 422 message.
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
    assert.ok(row.every((c) => c === 'broken' || c === 'swing'), `L2 cells: ${[...new Set(row)].join(',')}`);
    assert.ok(!row.includes('support'));
    // the other legs do support
    assert.ok(s.gait[0].includes('support'));
    // the chart's pixels: no L2 cell is yellow, every cell is red or black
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
    assert.ok(colours.every((c) => !yellow(c)), 'no yellow L2 cell');
    assert.ok(colours.every((c) => red(c) || black(c)), `L2 cells are red or black: ${JSON.stringify(colours.slice(0, 5))}`);
    // and the metrics say how it went
    const metrics = await page.getByTestId('metrics').textContent();
    assert.match(metrics, /advance [0-9.]+ m in [0-9]+ steps/);
    // the server's plan agrees: L2 never on the ground after the start (the extended model
    // breaks it while the robot stands, docs/model.md §7.3; the first transition lifts it)
    const run = await api('GET', `/api/runs/${s.run.id}`);
    assert.equal(run.status, 200);
    assert.ok(run.body.plan.states.slice(1).every((st) => st.contact[1] === false));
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
