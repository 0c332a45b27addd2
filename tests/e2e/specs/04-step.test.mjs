// Step a standard MCTS run: 10 iterations add exactly 10 nodes below the root (11 in all),
// the same count the API reports; one more step plays its phases one by one with captions.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, closeBrowser, state, waitState, api } from '../lib/harness.mjs';
import { expectScreenshot } from '../lib/screenshot.mjs';

after(closeBrowser);

test('step mcts 10 iterations, then one phase by phase', async () => {
  const app = await openApp('map=flat&method=mcts&seed=3');
  try {
    const { page, errors } = app;
    await page.click('#step-10');
    let s = await waitState(page, (s) => s.status === 'paused' && s.tree.nodes === 11 && s.iterations === 10);
    assert.equal(await page.getByTestId('status').textContent(), 'paused');
    assert.equal(s.run.mode, 'step');
    assert.equal(s.tree.nodes, 11, 'root + one node per iteration');
    const run = await api('GET', `/api/runs/${s.run.id}`);
    assert.equal(run.body.status, 'paused');
    assert.equal(run.body.progress.iterations, 10);
    assert.equal(run.body.progress.nodes, 11);
    // the tree the server holds agrees node for node
    const withTree = await api('GET', `/api/runs/${s.run.id}?tree=1`);
    assert.equal(withTree.body.tree.id.length, 11);
    assert.equal(s.committedSteps, 0);
    await page.waitForTimeout(300);
    await expectScreenshot(page, 'tree-mcts-10', { locator: page.getByTestId('tree-view') });
    // click a node: its numbers show, and it is marked on the map
    const box = await page.getByTestId('tree-view').boundingBox();
    const [nx, ny] = await page.evaluate(() => window.hexplan.treeNode(5));
    await page.mouse.click(box.x + nx, box.y + ny);
    assert.equal((await state(page)).tree.selected, 5);
    assert.match(await page.textContent('#node-info'), /node 5 +parent 0 +depth 1/);
    // Derived, not copied: the flat start has more than 10 actions (each of the 6 sets of
    // five legs leaves no gap over 120 deg between feet, so is feasible, with 3 step lengths:
    // 18 already), so each of the 10 iterations expanded a new child of the root and rolled
    // out from it once: nodes 1..10 hang from the root, node 5 has visits 1, and its value
    // X = N_pass / N_visit is that one rollout's outcome, 0 or 1. The panel shows the
    // server's numbers for node 5 (the ?tree=1 columns).
    for (let k = 1; k <= 10; k++) assert.equal(withTree.body.tree.parent[withTree.body.tree.id.indexOf(k)], 0, `node ${k}`);
    const k5 = withTree.body.tree.id.indexOf(5);
    assert.ok(k5 >= 0, 'node 5 is in the tree');
    assert.equal(withTree.body.tree.parent[k5], 0);
    assert.equal(withTree.body.tree.visits[k5], 1);
    const v5 = withTree.body.tree.value[k5];
    assert.ok(v5 === 0 || v5 === 1, `one rollout passes or fails, value ${v5}`);
    assert.match(await page.textContent('#node-info'), new RegExp(`visits 1 +value ${v5.toFixed(4).replace('.', '\\.')}`));

    // Step 1: the phases come one at a time
    await page.getByTestId('step-button').click();
    await page.waitForFunction(() => document.querySelector('.phase.current')?.dataset.phase === 'select');
    assert.match(await page.textContent('#caption'), /Select\./);
    await page.waitForFunction(() => document.querySelector('.phase.current')?.dataset.phase === 'expand', null, { timeout: 5000 });
    assert.match(await page.textContent('#caption'), /Expand\./);
    // the next-phase button skips the wait
    await page.click('#phase-next');
    await page.waitForFunction(() => ['rollout', 'backup'].includes(document.querySelector('.phase.current')?.dataset.phase));
    s = await waitState(page, (s) => !s.phasesPending && s.tree.nodes === 12 && s.iterations === 11, null, 10000);
    assert.match(await page.textContent('#caption'), /Backup\./);
    const run2 = await api('GET', `/api/runs/${s.run.id}`);
    assert.equal(run2.body.progress.iterations, 11);
    assert.equal(run2.body.progress.nodes, 12);
    // cancel ends it
    await page.getByTestId('cancel-button').click();
    await waitState(page, (s) => s.status === 'cancelled');
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});

test('fast-mcts in step mode shows its master branch', async () => {
  const app = await openApp('map=flat&method=fast-mcts-expert&seed=1');
  try {
    const { page, errors } = app;
    await page.getByTestId('step-button').click();
    // one iteration: expand all children, a rollout from each, the farthest becomes the master branch
    const s = await waitState(page, (s) => !s.phasesPending && s.iterations === 1 && s.tree.masterBranch > 1);
    assert.ok(s.tree.nodes > 10);
    assert.match(await page.textContent('#caption'), /Master branch\./);
    assert.match(await page.textContent('#caption'), /Rollouts\./);
    const run = await api('GET', `/api/runs/${s.run.id}`);
    assert.equal(run.body.progress.nodes, s.tree.nodes);
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});

test('pause, resume and cancel a running search', async () => {
  const app = await openApp('map=random-300&method=sliding-mcts&seed=1&params=n_samp:5000');
  try {
    const { page, errors } = app;
    await page.getByTestId('run-button').click();
    await waitState(page, (s) => s.status === 'running' && s.run && s.run.id);
    await page.getByTestId('pause-button').click();
    let s = await waitState(page, (s) => s.status === 'paused');
    assert.equal(await page.getByTestId('pause-button').textContent(), 'Resume');
    assert.equal((await api('GET', `/api/runs/${s.run.id}`)).body.status, 'paused');
    await page.getByTestId('pause-button').click();
    s = await waitState(page, (s) => s.status === 'running');
    assert.equal((await api('GET', `/api/runs/${s.run.id}`)).body.status, 'running');
    await page.getByTestId('cancel-button').click();
    s = await waitState(page, (s) => s.status === 'cancelled' && s.run.result);
    assert.equal(s.run.result.status, 'cancelled');
    assert.match(await page.getByTestId('metrics').textContent(), /cancelled/);
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});

test('a gait steps one transition per iteration', async () => {
  const app = await openApp('map=flat&method=tripod&seed=1');
  try {
    const { page, errors } = app;
    await page.click('#step-10');
    const s = await waitState(page, (s) => s.status !== 'running' && s.iterations === 10 && s.gaitColumns === 10);
    assert.equal(s.committedSteps, 10);
    // the tripod alternates its two tripods
    assert.deepEqual(s.gait[0].slice(0, 4), s.gait[0][0] === 'swing' ? ['swing', 'support', 'swing', 'support'] : ['support', 'swing', 'support', 'swing']);
    assert.deepEqual(errors, []);
    await page.getByTestId('cancel-button').click();
  } finally {
    await app.close();
  }
});
