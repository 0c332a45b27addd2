// The tree view at scale, fed the way a user feeds it: a real Sliding-MCTS run streams a
// 100,000-node tree into the page (max_nodes 100000, n_samp 100000: the node cap stops the
// run inside its first decision, so the whole tree hangs under the first search root, node
// 0). The layout accounts for every node (shown, or folded into a wide fan's count), and
// picking still works. Timing is not asserted here, and the page holds no measuring code:
// frame times are measured by tests/e2e/bench/tree-stream.mjs (a benchmark, not a test).
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, closeBrowser, waitState } from '../lib/harness.mjs';

after(closeBrowser);

const CAP = 100000;

test('a streamed 100,000-node tree: every node is laid out or folded, and a click picks one', async () => {
  // (seed 2: with seed 1 the extended model of foothold cells commits one step before the
  // cap, hexplan plan --set n_samp=100000 --set max_nodes=100000 shows it; this test is about
  // the tree view, so it takes a seed whose first decision holds every node)
  const app = await openApp(`map=random-300&method=sliding-mcts&seed=2&params=n_samp:100000,max_nodes:${CAP}`);
  try {
    const { page, errors } = app;
    await page.getByTestId('run-button').click();
    // the run ends at the node cap: status budget with exactly CAP nodes (one new node per
    // sample, and the cap is checked after each)
    const s = await waitState(page, (s, n) => s.status === 'finished' && s.run && s.run.result && s.tree.nodes === n && s.tree.shown + s.tree.folded === n, CAP, 150000);
    assert.equal(s.run.result.status, 'budget', s.run.result.reason);
    assert.equal(s.run.result.nodes, CAP);
    assert.equal(s.tree.root, 0, 'no slide within the first decision of 100,000 samples');
    assert.equal(s.tree.top, 0);
    assert.ok(s.tree.folded > 0, 'wide fans are folded');
    // picking a node still works at that size
    const box = await page.getByTestId('tree-view').boundingBox();
    const [x, y] = await page.evaluate(() => window.hexplan.treeNode(0));
    await page.mouse.click(box.x + x, box.y + y);
    await waitState(page, (st) => st.tree.selected === 0, null, 5000);
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});
