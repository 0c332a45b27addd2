// The page tells the truth after every change (issue 23, Bugs 1-5): what is drawn and said
// after the user changes the map, the run or the view belongs to what is shown now. One
// journey per finding, the user's steps in order, on one page each; every journey fails on
// any console or page error (openApp's close()).
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { PNG } from 'pngjs';
import { openApp, closeBrowser, state, waitState, api, BASE } from '../lib/harness.mjs';

after(closeBrowser);

const hashOf = (s) => new URLSearchParams(s.hash.slice(1));

async function goToStep(page, k) {
  const [x, y] = await page.evaluate((kk) => window.hexplan.gaitCell(kk, 1), k);
  await page.getByTestId('gait-chart').click({ position: { x, y } });
  await waitState(page, (s, kk) => s.playback.step === kk && !s.playback.playing, k, 10000);
}
async function runToEnd(page, oldId = null) {
  await page.getByTestId('run-button').click();
  return waitState(page, (s, id) => s.run && s.run.id !== id && s.status === 'finished' && s.run.result && s.playback.steps > 0, oldId, 90000);
}
async function replan(page, leg, oldId) {
  await page.selectOption('#replan-leg', String(leg));
  await page.getByTestId('replan').click();
  return waitState(page, (s, id) => s.run && s.run.id !== id && s.status === 'finished' && s.run.result && s.playback.steps > 0, oldId, 90000);
}
// the first step >= from where leg `leg` stands and the plan goes on after it
function standingStep(plan, leg, from) {
  for (let i = from; i < plan.states.length - 1; i++) if (plan.states[i].contact[leg - 1]) return i;
  return -1;
}
async function tickCompare(page, methods) {
  await page.click('.tabs button[data-tab=compare]');
  for (const box of await page.locator('#compare-methods input').all()) {
    const v = await box.getAttribute('value');
    if ((await box.isChecked()) !== methods.includes(v)) await box.click();
  }
}
const compared = (n) => (s, n) => s.compare.length === n && s.compare.every((c) => c.advance !== null);

// 1. A plan from one map is never shown on another.
test('1: flat, free gait, replan at step 5 with L3, Clear, save as a new map, reload: no plan of flat', async () => {
  const NAME = `cleared-${Date.now().toString(36)}`;
  const app = await openApp('map=flat&method=free-gait&seed=1');
  try {
    const { page } = app;
    const s0 = await runToEnd(page);
    const plan0 = (await api('GET', `/api/runs/${s0.run.id}`)).body.plan;
    const k = standingStep(plan0, 3, 5);
    assert.ok(k >= 5, 'L3 stands at a step >= 5');
    await goToStep(page, k);
    const s1 = await replan(page, 3, s0.run.id);
    assert.equal(hashOf(s1).get('continue'), `${s0.run.id}@${k}`);
    // Clear: the map changed, so the plan of flat goes, and the run box says why
    await page.click('#clear-map');
    let s = await waitState(page, (s) => s.map.dirty && s.map.footholds === 0, null, 5000);
    assert.equal(s.run, null, 'no run on view after the edit');
    assert.equal(s.playback.steps, 0, 'no plan drawn over the cleared map');
    assert.equal(s.committedSteps, 0);
    assert.equal(hashOf(s).get('continue'), null, s.hash);
    assert.equal(hashOf(s).get('step'), null, s.hash);
    assert.match(await page.getByTestId('metrics').textContent(), /map changed/);
    assert.equal(await page.getByTestId('status').textContent(), 'idle');
    // save as a new map: the address names it, and no run
    await page.fill('#map-name', NAME);
    await page.click('#save-map');
    s = await waitState(page, (s, n) => s.map.name === n && !s.map.dirty, NAME, 10000);
    assert.equal(hashOf(s).get('map'), NAME);
    assert.equal(hashOf(s).get('continue'), null, s.hash);
    // reload: the empty map, no plan
    await page.reload();
    s = await waitState(page, (s, n) => s.ready && s.map.name === n, NAME, 20000);
    await page.waitForTimeout(500);
    s = await state(page);
    assert.equal(s.run, null, s.hash);
    assert.equal(s.playback.steps, 0);
    assert.equal(s.map.footholds, 0);
  } finally {
    await app.close();
    await api('DELETE', `/api/maps/${NAME}`);
  }
});

// 1b. Saving names the map in the page and in the address together: with the map list's
// answer held back (as on a slow or fresh machine, where test 1 once saw the state named
// before the address), the moment the state says saved under NAME the address says
// map=NAME, and that address, opened at once in another page, opens the saved map.
test('1b: save as a new map while the map list answers slowly: state and address change together', async () => {
  const NAME = `slowlist-${Date.now().toString(36)}`;
  const app = await openApp('map=flat&method=free-gait&seed=1');
  let other = null;
  try {
    const { page } = app;
    await page.click('#clear-map');
    await waitState(page, (s) => s.map.dirty && s.map.footholds === 0, null, 5000);
    let held = 0;
    await page.route('**/api/maps', async (route) => {
      if (route.request().method() !== 'GET') return route.continue();
      held++;
      await new Promise((r) => setTimeout(r, 2000));
      try { await route.continue(); } catch { /* the page went on */ }
    });
    await page.fill('#map-name', NAME);
    await page.click('#save-map');
    const s = await waitState(page, (s, n) => s.map.name === n && !s.map.dirty, NAME, 10000);
    assert.equal(hashOf(s).get('map'), NAME, s.hash);
    assert.ok(held >= 1 || (await page.evaluate(() => document.querySelector('#map-select').value)) === NAME, 'the map list was asked for after the save');
    // the address copied now opens the saved map
    other = await openApp(s.hash.slice(1));
    const o = await waitState(other.page, (st, n) => st.ready && st.map.name === n, NAME, 20000);
    assert.equal(o.map.footholds, 0);
    await page.unroute('**/api/maps');
  } finally {
    if (other) await other.close();
    await app.close();
    await api('DELETE', `/api/maps/${NAME}`);
  }
});

// 2. Compare's paths belong to the map they were planned on.
test("2: compare on hole, then pick flat: no comparison of hole on flat", async () => {
  const app = await openApp('map=hole&method=tripod&seed=1');
  try {
    const { page } = app;
    await tickCompare(page, ['tripod', 'free-gait']);
    await page.click('#compare-run');
    await waitState(page, compared(2), 2, 60000);
    await page.getByTestId('map-select').selectOption('flat');
    const s = await waitState(page, (s) => s.map.name === 'flat', null, 10000);
    assert.deepEqual(s.compare, [], 'the comparison of hole is gone');
    assert.equal(await page.locator('.compare-card').count(), 0);
    assert.equal(await page.locator('table.compare').count(), 0);
  } finally {
    await app.close();
  }
});

// 3. The status pill says what happened: cancelled after Cancel, idle with no run.
test('3: Run, Cancel: the pill says cancelled; another map and Delete: idle beside "no run"', async () => {
  const NAME = `saved-${Date.now().toString(36)}`;
  const flat = (await api('GET', '/api/maps/flat')).body;
  assert.equal((await api('PUT', `/api/maps/${NAME}`, { ...flat, name: NAME })).status < 300, true);
  // n_samp 3000: a run of a few seconds that stops within an iteration when cancelled
  const app = await openApp('map=hole&method=sliding-mcts&seed=1&params=n_samp:3000');
  try {
    const { page } = app;
    await page.getByTestId('run-button').click();
    await waitState(page, (s) => s.status === 'running' && s.run && s.run.progress && s.run.progress.iterations >= 20, null, 60000);
    // the click at once (the tree streaming in keeps the page busy: waiting for the button
    // to stand still over several frames can outlast the run)
    await page.getByTestId('cancel-button').dispatchEvent('click');
    let s = await waitState(page, (s) => s.run && s.run.result && s.status !== 'running', null, 30000);
    assert.equal(s.status, 'cancelled');
    assert.equal(await page.getByTestId('status').textContent(), 'cancelled');
    assert.match(await page.getByTestId('metrics').textContent(), /cancelled/);
    assert.match(s.caption, /^Cancelled: /, s.caption);
    // another map (a saved one), then Delete it: no run, and the pill says so
    await page.getByTestId('map-select').selectOption(NAME);
    s = await waitState(page, (s, n) => s.map.name === n, NAME, 10000);
    assert.equal(s.status, 'idle');
    page.once('dialog', (d) => d.accept());
    await page.getByTestId('delete-map-button').click();
    await page.waitForFunction((n) => ![...document.querySelectorAll('#map-select option')].some((o) => o.value === n), NAME, { timeout: 10000 });
    assert.equal(await page.getByTestId('status').textContent(), 'idle');
    assert.equal(await page.textContent('#progress-text'), 'no run');
  } finally {
    await app.close();
    await api('DELETE', `/api/maps/${NAME}`);
  }
});

// 4. Back returns to the previous run or view, Forward restores; never out of the app.
test('4a: Compare, open a card, Back: the comparison; Forward: the opened run', async () => {
  const app = await openApp('map=flat&method=tripod&seed=1');
  try {
    const { page } = app;
    await tickCompare(page, ['tripod', 'free-gait']);
    await page.click('#compare-run');
    let s = await waitState(page, compared(2), 2, 60000);
    const fg = s.compare.find((c) => c.method === 'free-gait');
    await page.click('.compare-card[data-method="free-gait"] button[data-open]');
    s = await waitState(page, (s, id) => s.run && s.run.id === id && s.status === 'finished' && s.playback.steps > 0, fg.id, 30000);
    await page.goBack();
    assert.ok(page.url().startsWith(BASE), `Back stays in the app: ${page.url()}`);
    s = await waitState(page, (s) => s.ready && s.run === null && s.compare.length === 2, null, 20000);
    assert.deepEqual(s.compare.map((c) => [c.method, c.steps]), [['tripod', s.compare[0].steps], ['free-gait', fg.steps]]);
    assert.equal(await page.locator('.tab-body[data-tab-body=compare]').isVisible(), true, 'the comparison is on view');
    await page.goForward();
    s = await waitState(page, (s, id) => s.run && s.run.id === id && s.status === 'finished' && s.playback.steps > 0, fg.id, 30000);
    assert.equal(s.compare.length, 2, 'the comparison is still there');
    assert.equal(s.committedSteps, fg.steps);
    // and once more Back: the comparison; Back again: the page as it opened
    await page.goBack();
    await waitState(page, (s) => s.run === null && s.compare.length === 2, null, 20000);
    await page.goBack();
    s = await waitState(page, (s) => s.ready && s.compare.length === 0, null, 20000);
    assert.ok(page.url().startsWith(BASE), page.url());
  } finally {
    await app.close();
  }
});

test('4b: two runs, a leg, a map and a method, standard MCTS to its end: Back walks them back', async () => {
  const app = await openApp('map=hole&method=free-gait&seed=1');
  try {
    const { page } = app;
    const r1 = await runToEnd(page);
    await page.locator('#seed').fill('2');
    await page.locator('#seed').dispatchEvent('change');
    const r2 = await runToEnd(page, r1.run.id);
    await page.getByTestId('leg-toggle-5').click();
    await waitState(page, (s) => s.run === null && s.broken.includes(5), null, 5000);
    await page.getByTestId('map-select').selectOption('flat');
    await waitState(page, (s) => s.map.name === 'flat', null, 10000);
    await page.getByTestId('method-select').selectOption('mcts');
    const r3 = await runToEnd(page, r2.run.id);
    assert.equal(r3.method, 'mcts');
    // Back: flat with MCTS, before the run (in the app, not out of it)
    await page.goBack();
    assert.ok(page.url().startsWith(BASE), `Back stays in the app: ${page.url()}`);
    let s = await waitState(page, (s) => s.ready && s.map.name === 'flat' && s.run === null && s.method === 'mcts', null, 20000);
    // Back: hole with L5 broken (the map before)
    await page.goBack();
    s = await waitState(page, (s) => s.map.name === 'hole' && s.run === null && s.broken.includes(5), null, 20000);
    // Back: the second run (seed 2, L5 working), planned again
    await page.goBack();
    s = await waitState(page, (s) => s.map.name === 'hole' && s.broken.length === 0 && s.status === 'finished' && s.run && s.run.result && s.playback.steps > 0, null, 60000);
    assert.equal(s.committedSteps, r2.committedSteps);
    assert.equal(hashOf(s).get('seed'), '2');
    // Back: seed 2 chosen after the first run, before the second
    await page.goBack();
    s = await waitState(page, (s) => /[#&]seed=2(&|$)/.test(s.hash) && s.run === null, null, 20000);
    // Back: the first run
    await page.goBack();
    s = await waitState(page, (s) => /[#&]seed=1(&|$)/.test(s.hash) && s.status === 'finished' && s.run && s.run.result && s.playback.steps > 0, null, 60000);
    assert.equal(s.committedSteps, r1.committedSteps);
    assert.ok(page.url().startsWith(BASE), page.url());
    // Forward three times: seed 2, the second run, then hole with L5 broken
    await page.goForward();
    await waitState(page, (s) => /[#&]seed=2(&|$)/.test(s.hash) && s.run === null, null, 20000);
    await page.goForward();
    await waitState(page, (s) => /[#&]seed=2(&|$)/.test(s.hash) && s.status === 'finished' && s.run && s.run.result && s.playback.steps > 0, null, 60000);
    await page.goForward();
    await waitState(page, (s) => s.map.name === 'hole' && s.run === null && s.broken.includes(5), null, 20000);
  } finally {
    await app.close();
  }
});

// 5. The run box's figures.
test("5a: a continued run's ms/step is over the continuation's steps", async () => {
  const app = await openApp('map=flat&method=free-gait&seed=1');
  try {
    const { page } = app;
    const s0 = await runToEnd(page);
    const plan0 = (await api('GET', `/api/runs/${s0.run.id}`)).body.plan;
    const k = standingStep(plan0, 3, 3);
    await goToStep(page, k);
    const s1 = await replan(page, 3, s0.run.id);
    const r = (await api('GET', `/api/runs/${s1.run.id}`)).body.result;
    const fresh = r.steps - k;
    const text = await page.getByTestId('metrics').textContent();
    const want = `${(1000 * r.planning_time_s / fresh).toFixed(2)} ms/step over the ${fresh} new step${fresh === 1 ? '' : 's'} from step ${k}`;
    assert.ok(text.includes(want), `${JSON.stringify(text)} has ${JSON.stringify(want)}`);
  } finally {
    await app.close();
  }
});

test('5b: compare ranks by reaching the goal, then steps, then time', async () => {
  const app = await openApp('map=flat&method=tripod&seed=1');
  try {
    const { page } = app;
    const THREE = ['tripod', 'wave', 'free-gait'];
    await tickCompare(page, THREE);
    await page.click('#compare-run');
    const s = await waitState(page, compared(3), 3, 60000);
    const rows = s.compare.filter((c) => c.reached).sort((a, b) => (a.steps - b.steps) || (a.time - b.time));
    assert.ok(rows.length >= 2, 'at least two reach the goal on flat');
    assert.deepEqual(s.compare.filter((c) => c.best).map((c) => c.method), [rows[0].method]);
    assert.equal(await page.locator('table.compare tr.best-run').getAttribute('data-method'), rows[0].method);
    // the advance past the goal is not a merit: no column marks the longest walk best
    assert.equal(await page.locator('table.compare td.best[data-col="adv. m"]').count(), 0);
    assert.equal(await page.locator(`table.compare tr[data-method="${rows[0].method}"] td.best[data-col=steps]`).count(), 1);
  } finally {
    await app.close();
  }
});

test('5c: the exported gait chart paints held-up legs grey, as the page does', async () => {
  const app = await openApp('map=hole&method=free-gait&seed=1');
  try {
    const { page } = app;
    const s = await runToEnd(page);
    const cells = s.gait.flat();
    assert.ok(cells.includes('held'), 'the free gait on hole holds a leg up');
    assert.ok(!cells.includes('broken'), 'and breaks none');
    await page.selectOption('#export-view', 'gait');
    const [dl] = await Promise.all([page.waitForEvent('download'), page.getByTestId('export-image').click()]);
    const png = PNG.sync.read(readFileSync(await dl.path()));
    let grey = 0, red = 0;
    // the cells, above the legend strip (whose "broken" swatch is red)
    for (let i = 0; i < png.width * (png.height - 60) * 4; i += 4) {
      const [r, g, b] = [png.data[i], png.data[i + 1], png.data[i + 2]];
      if (r === 0x9e && g === 0x9e && b === 0x9e) grey++;
      if (r > 180 && g < 80 && b < 80) red++;
    }
    assert.ok(grey > 100, `held-up cells are grey (${grey} px)`);
    assert.equal(red, 0, 'nothing is red: no leg is broken');
  } finally {
    await app.close();
  }
});

test('5d: plans with L5 broken from the start and from step 10 download under different names', async () => {
  const app = await openApp('map=flat&method=free-gait&seed=1&broken=5');
  try {
    const { page } = app;
    const s0 = await runToEnd(page);
    const [d0] = await Promise.all([page.waitForEvent('download'), page.getByTestId('export-plan').click()]);
    const fromStart = d0.suggestedFilename();
    // L5 working, broken at step 10
    await page.getByTestId('leg-toggle-5').click();
    const s1 = await runToEnd(page, s0.run.id);
    await goToStep(page, 10);
    await replan(page, 5, s1.run.id);
    const [d1] = await Promise.all([page.waitForEvent('download'), page.getByTestId('export-plan').click()]);
    const fromTen = d1.suggestedFilename();
    assert.notEqual(fromStart, fromTen);
    assert.match(fromStart, /broken5/);
    assert.match(fromTen, /L5at10/);
  } finally {
    await app.close();
  }
});

test('5e: a one-step plan says "1 step"', async () => {
  const NAME = `one-step-${Date.now().toString(36)}`;
  const map = {
    format: 'hexplan.map/1', name: NAME, bounds: { xmin: -2, xmax: 3, ymin: -2, ymax: 2 }, start: { x: 0, y: 0, yaw: 0 }, goal: { x: 0.1, y: 0 },
    resolution: 0.1, points: [], regions: [{ shape: 'rect', min: [-2, -2], max: [3, 2] }], holes: [],
  };
  assert.ok((await api('PUT', `/api/maps/${NAME}`, map)).status < 300);
  const app = await openApp(`map=${NAME}&method=tripod&seed=1`);
  try {
    const { page } = app;
    const s = await runToEnd(page);
    assert.equal(s.committedSteps, 1);
    const text = await page.getByTestId('metrics').textContent();
    assert.match(text, /in 1 step \(/);
    assert.doesNotMatch(text, /\b1 steps\b/);
    assert.doesNotMatch(s.caption, /\b1 steps\b/);
  } finally {
    await app.close();
    await api('DELETE', `/api/maps/${NAME}`);
  }
});

// 12 (Layout and editor). The editor does what it says: Generate replaces the listed
// footholds and keeps the drawn regions and holes; saving over another saved map asks
// first; after Delete the address no longer names the deleted map and the toast says what
// happened; Import refuses a map without bounds, start or goal.
test('12: Generate keeps regions and holes; save over asks; Delete clears map=; Import needs bounds, start, goal', async () => {
  const NAME = `mine-${Date.now().toString(36)}`;
  const app = await openApp('map=hole&method=tripod&seed=1');
  try {
    const { page } = app;
    let s = await state(page);
    const { regions, holes } = s.map;
    assert.ok(regions > 0 && holes > 0, 'hole has regions and holes');
    await page.click('#random-box summary');
    await page.fill('#random-count', '300');
    await page.click('#random-go');
    s = await waitState(page, (s) => s.map.points === 300, null, 20000);
    assert.equal(s.map.regions, regions, 'the regions stay');
    assert.equal(s.map.holes, holes, 'the holes stay');
    // save it under a new name: nothing to ask
    let asked = 0;
    page.on('dialog', (d) => { asked++; d.dismiss(); });
    await page.fill('#map-name', NAME);
    await page.click('#save-map');
    s = await waitState(page, (s, n) => s.map.name === n && !s.map.dirty, NAME, 10000);
    assert.equal(asked, 0);
    // another map, edited, saved under that name: the page asks; No keeps the saved one
    await page.getByTestId('map-select').selectOption('flat');
    await waitState(page, (s) => s.map.name === 'flat', null, 10000);
    await page.click('#clear-map');
    await page.fill('#map-name', NAME);
    await page.click('#save-map');
    await page.waitForFunction(() => /Not saved/.test(document.querySelector('#toast').textContent), null, { timeout: 5000 });
    assert.equal(asked, 1, 'saving over an existing map asks');
    assert.equal((await api('GET', `/api/maps/${NAME}`)).body.random.count, 300, 'the saved map is unchanged');
    // open it, delete it: the address does not name it any more
    page.removeAllListeners('dialog');
    page.on('dialog', (d) => d.accept());
    await page.getByTestId('map-select').selectOption(NAME);
    s = await waitState(page, (s, n) => s.map.name === n && /[#&]map=/.test(s.hash), NAME, 10000);
    await page.getByTestId('delete-map-button').click();
    await page.waitForFunction(() => /Deleted/.test(document.querySelector('#toast').textContent), null, { timeout: 10000 });
    s = await state(page);
    assert.equal(new URLSearchParams(s.hash.slice(1)).get('map'), null, s.hash);
    assert.equal(s.map.name, null);
    assert.equal((await api('GET', `/api/maps/${NAME}`)).status, 404);
    // Import: a map without bounds, start or goal is refused
    await page.setInputFiles('#import-map', { name: 'nobounds.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify({ format: 'hexplan.map/1', name: 'x', points: [[0, 0]] })) });
    await page.waitForFunction(() => /Import failed/.test(document.querySelector('#toast').textContent), null, { timeout: 5000 });
    assert.match(await page.textContent('#toast'), /no bounds, start, goal/);
  } finally {
    await app.close({ allowErrors: [/404/] });
    await api('DELETE', `/api/maps/${NAME}`);
  }
});
