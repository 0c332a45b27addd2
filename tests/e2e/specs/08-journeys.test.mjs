// Session journeys: each one page for its whole length, as a user goes through it, at
// 1280x720 and at 800 px wide (where the page scrolls and every control must stay
// reachable). The fixture (openApp/close) fails a journey on any console or page error at
// any moment. Numbers asserted are the server's own (GET /api/runs/{id}), never copied
// from an earlier output, so a change of the planning model does not break them.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, closeBrowser, state, waitState, api, poll, VIEWPORTS, assertReachable, BASE } from '../lib/harness.mjs';

after(closeBrowser);

const CONTROLS = ['#map-select', '#run', '#step-1', '#step-10', '#pause', '#cancel', '#status', '#method-select', '#seed',
  '[data-testid=leg-toggle-1]', '[data-testid=leg-toggle-6]', '#playback', '#share', '[data-testid=tree-view]', '#export-plan'];

async function reachAll(page) {
  for (const sel of CONTROLS) await assertReachable(page, sel);
}
async function click(page, sel) {
  await page.locator(sel).first().scrollIntoViewIfNeeded();
  await page.locator(sel).first().click();
}
const finished = (s) => s.status === 'finished' && s.run && s.run.result && s.playback.steps > 0;
// the run as the server reports it, once it has ended (bounded)
async function serverRun(id) {
  return poll(async () => {
    const r = await api('GET', `/api/runs/${id}`);
    return r.body.status !== 'running' && r.body.status !== 'paused' ? r.body : null;
  }, `run ${id} to end`, { tries: 300, ms: 200 });
}

for (const [label, viewport] of Object.entries(VIEWPORTS)) {
  test(`${label}: run, change the seed, run again`, async () => {
    const app = await openApp('map=flat&method=sliding-mcts&seed=1&params=n_samp:60', { viewport });
    try {
      const { page } = app;
      await reachAll(page);
      await click(page, '#run');
      let s = await waitState(page, finished, null, 60000);
      const first = s.run.id;
      const r1 = await serverRun(first);
      assert.equal(r1.seed, 1);
      assert.equal(s.committedSteps, r1.result.steps);
      // a new seed: the address follows at once, the next run uses it
      await page.locator('#seed').fill('2');
      await page.locator('#seed').dispatchEvent('change');
      assert.match(await page.evaluate(() => location.hash), /seed=2/);
      await click(page, '#run');
      s = await waitState(page, (s, id) => s.run && s.run.id !== id && s.status === 'finished' && s.playback.steps > 0, first, 60000);
      const r2 = await serverRun(s.run.id);
      assert.equal(r2.seed, 2);
      // the page shows the second run, not a mix of both
      assert.equal(s.committedSteps, r2.result.steps);
      assert.equal(s.gaitColumns, r2.result.steps);
      assert.equal(s.playback.steps, r2.plan.states.length - 1);
      assert.ok(s.tree.nodes > 1);
      assert.match(await page.getByTestId('metrics').textContent(), new RegExp(`${r2.result.steps} steps`));
    } finally {
      await app.close();
    }
  });

  test(`${label}: a >10,000-node Sliding-MCTS, then a broken leg, another map, standard MCTS to its second commit`, async () => {
    const app = await openApp('map=hole&method=sliding-mcts&seed=1&params=n_samp:1000', { viewport });
    try {
      const { page } = app;
      await click(page, '#run');
      let s = await waitState(page, finished, null, 120000);
      const big = await serverRun(s.run.id);
      assert.ok(big.progress.nodes > 10000, `${big.progress.nodes} nodes (the journey needs more than 1,024 * 8)`);
      // the tree the page holds has every node the run made
      assert.equal(s.tree.nodes, big.progress.nodes);
      // break L2: the button and the state agree, the old run is cleared
      await click(page, '[data-testid=leg-toggle-2]');
      s = await state(page);
      assert.deepEqual(s.broken, [2]);
      assert.equal(await page.getByTestId('leg-toggle-2').getAttribute('aria-pressed'), 'true');
      assert.equal(s.tree.nodes, 0);
      assert.equal(s.run, null);
      // another map: its shapes and its description replace the old ones
      await page.getByTestId('map-select').scrollIntoViewIfNeeded();
      await page.getByTestId('map-select').selectOption('flat');
      s = await waitState(page, (s) => s.map.name === 'flat');
      const flat = await api('GET', '/api/maps/flat');
      assert.equal(s.map.holes, flat.body.holes.length);
      assert.equal(s.map.regions, flat.body.regions.length);
      assert.equal(await page.textContent('#map-description'), flat.body.description || '');
      assert.deepEqual(s.broken, [2], 'the legs stay broken across a map change');
      // standard MCTS in step mode until its second fresh search (two commits)
      await page.getByTestId('method-select').selectOption('mcts');
      assert.match(await page.evaluate(() => location.hash), /method=mcts/);
      for (let k = 0; k < 60 && (await state(page)).searchResets < 2; k++) {
        await click(page, '#step-100');
        await waitState(page, (s) => s.status !== 'running' && !s.phasesPending, null, 30000);
        if ((await state(page)).status === 'finished') break;
      }
      s = await state(page);
      assert.ok(s.searchResets >= 2, `second commit reached (${s.searchResets} fresh searches)`);
      // its tree is the current search's, node for node with the server
      const srv = await api('GET', `/api/runs/${s.run.id}?tree=1`);
      s = await waitState(page, (s, n) => s.iterations === n, srv.body.progress.iterations, 10000);
      assert.equal(s.tree.nodes, srv.body.tree.id.length);
      assert.ok(s.tree.nodes >= 1);
      assert.ok(s.committedSteps >= 1);
      // and L2 obeyed the broken-leg rule in every committed state (the extended model breaks
      // it while the robot stands on all six, docs/model.md §7.3): while it stood on the
      // ground, a transition with L2 among its support legs kept the body still, and once
      // lifted it stayed up
      const states = await page.evaluate(() =>
        window.__hexplanApp.run.states.filter(Boolean).map((st) => ({ down: st.contact[1], body: st.body, support: st.support })));
      assert.ok(states.length > 1);
      let lifted = false;
      for (let i = 1; i < states.length; i++) {
        if (!lifted && states[i - 1].down && states[i].support && states[i].support[1])
          assert.deepEqual(states[i].body, states[i - 1].body, `transition ${i} moved the body on broken L2`);
        lifted = lifted || !states[i].down;
        if (lifted) assert.equal(states[i].down, false, `L2 landed again in state ${i}`);
      }
      await reachAll(page);
      await click(page, '#cancel');
      await waitState(page, (s) => s.status === 'cancelled');
    } finally {
      await app.close();
    }
  });

  test(`${label}: step Fast-MCTS after its run has ended`, async () => {
    const app = await openApp('map=flat&method=fast-mcts-expert&seed=1', { viewport });
    try {
      const { page } = app;
      await click(page, '#run');
      let s = await waitState(page, finished, null, 60000);
      const ended = s.run.id;
      await click(page, '#step-1');
      // it says what it does: a new step-mode run from the start
      await page.waitForFunction(() => /has ended/.test(document.querySelector('#toast').textContent), null, { timeout: 10000 });
      s = await waitState(page, (s, id) => s.run && s.run.id !== id && s.run.mode === 'step' && s.iterations === 1 && !s.phasesPending, ended, 30000);
      const srv = await api('GET', `/api/runs/${s.run.id}`);
      assert.equal(srv.body.mode, 'step');
      assert.equal(srv.body.progress.iterations, 1);
      // the stepped run's tree is there (not the empty tree of a stale store)
      assert.equal(s.tree.nodes, srv.body.progress.nodes);
      assert.ok(s.tree.nodes > 1);
      assert.ok(s.tree.masterBranch > 1);
      // one iteration may already reach the goal on flat; otherwise cancel the stepped run
      if (s.status === 'paused') {
        await click(page, '#cancel');
        await waitState(page, (s) => s.status === 'cancelled');
      }
    } finally {
      await app.close();
    }
  });

  test(`${label}: Back and Forward through three deep links`, async () => {
    const links = [
      { hash: 'map=flat&method=tripod&seed=1', map: 'flat', method: 'tripod', seed: '1', broken: [] },
      { hash: 'map=hole&method=wave&seed=2&broken=5', map: 'hole', method: 'wave', seed: '2', broken: [5] },
      { hash: 'map=flat&method=free-gait&seed=3&step=4', map: 'flat', method: 'free-gait', seed: '3', broken: [], step: 4 },
    ];
    const app = await openApp(links[0].hash, { viewport });
    try {
      const { page } = app;
      const check = async (L) => {
        const s = await waitState(page, (s, L) => s.map.name === L.map && s.method === L.method && JSON.stringify(s.broken) === JSON.stringify(L.broken)
          && (L.step === undefined ? true : s.status === 'finished' && s.playback.step === L.step), L, 30000);
        assert.equal(await page.getByTestId('seed-input').inputValue(), L.seed);
        assert.equal(await page.getByTestId('leg-toggle-5').getAttribute('aria-pressed'), L.broken.includes(5) ? 'true' : 'false');
        if (L.step !== undefined) assert.match(s.hash, new RegExp(`step=${L.step}`), 'the step stays in the address');
      };
      await check(links[0]);
      // pasted links: same document, new history entries
      await page.goto(`${BASE}/#${links[1].hash}`);
      await check(links[1]);
      await page.goto(`${BASE}/#${links[2].hash}`);
      await check(links[2]);
      await page.goBack();
      await check(links[1]);
      await page.goBack();
      await check(links[0]);
      await page.goForward();
      await check(links[1]);
      await page.goForward();
      await check(links[2]);
      await reachAll(page);
    } finally {
      await app.close();
    }
  });

  test(`${label}: compare, then open one compared plan`, async () => {
    // four quick methods: the most the server runs at once, and enough cards to crowd the table
    const FOUR = ['tripod', 'wave', 'free-gait', 'fast-mcts-expert'];
    const app = await openApp('map=hole&method=tripod&seed=1', { viewport });
    try {
      const { page } = app;
      await click(page, '.tabs button[data-tab=compare]');
      for (const box of await page.locator('#compare-methods input').all()) {
        const v = await box.getAttribute('value');
        if ((await box.isChecked()) !== FOUR.includes(v)) await box.click();
      }
      await click(page, '#compare-run');
      let s = await waitState(page, (s) => s.compare.length === 4 && s.compare.every((c) => c.advance !== null), null, 60000);
      // the mini-maps draw the hole map's region and hole (not blank cards); a card draws on
      // the frame after its result arrives, so the pixels are read until all four show both
      // colours or 10 s have passed (then the last reading is reported)
      const readPainted = () => page.evaluate(() => [...document.querySelectorAll('.compare-card canvas')].map((c) => {
        const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        let green = 0, red = 0;
        for (let k = 0; k < d.length; k += 4) {
          if (d[k] === 0xdc && d[k + 1] === 0xef && d[k + 2] === 0xdc) green++;
          if (d[k] === 0xf3 && d[k + 1] === 0xd6 && d[k + 2] === 0xd6) red++;
        }
        return { green, red };
      }));
      let painted = await readPainted();
      for (const until = Date.now() + 10000; Date.now() < until && !(painted.length === 4 && painted.every((p) => p.green > 0 && p.red > 0));) {
        await page.waitForTimeout(100);
        painted = await readPainted();
      }
      assert.equal(painted.length, 4);
      for (const p of painted) assert.ok(p.green > 0 && p.red > 0, `region and hole drawn: ${JSON.stringify(p)}`);
      // the table is on screen, its last column (nodes) too, not clipped or squeezed away
      for (const m of FOUR) await assertReachable(page, `table.compare tr[data-method="${m}"] td[data-col=nodes]`);
      // "best" marks only runs that reached the goal
      const reached = Object.fromEntries(s.compare.map((c) => [c.method, c.reached]));
      for (const m of FOUR) {
        const best = await page.locator(`table.compare tr[data-method="${m}"] td.best`).count();
        if (!reached[m]) assert.equal(best, 0, `${m} did not reach the goal and is never best`);
      }
      const fg = s.compare.find((c) => c.method === 'free-gait');
      await click(page, '.compare-card[data-method="free-gait"] button[data-open]');
      s = await waitState(page, (s, id) => s.run && s.run.id === id && s.status === 'finished' && s.playback.steps > 0, fg.id, 30000);
      assert.equal(s.method, 'free-gait');
      assert.equal(s.committedSteps, fg.steps);
      assert.equal(await page.locator('.tab-body[data-tab-body=search]').isVisible(), true);
      await reachAll(page);
    } finally {
      await app.close();
    }
  });
}
