// The tree view with 100,000 nodes on a synthetic MCTS-shaped tree built through the same
// store the event stream fills: the layout accounts for every node (shown or folded into a
// wide fan's count), and picking still works. Timing is not asserted here: frame times are
// measured by tests/e2e/bench/tree-stream.mjs (a benchmark, not a test).
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, closeBrowser } from '../lib/harness.mjs';

after(closeBrowser);

test('100,000-node tree: every node is laid out or folded, and a click picks one', async () => {
  const app = await openApp();
  try {
    const { page, errors } = app;
    const r = await page.evaluate(() => window.hexplan.bench.tree(100000, 3));
    console.log(`# tree bench (informative only): ${JSON.stringify(r)}`);
    // 100,000 built + 10 batches of 100 grown
    assert.equal(r.nodes, 101000);
    const s = await page.evaluate(() => window.hexplan.state.tree);
    // the whole synthetic tree hangs under node 0, the view's top: shown + folded = all
    assert.equal(s.top, 0);
    assert.equal(s.shown + s.folded, 101000);
    assert.ok(s.folded > 0, 'the root\'s fan of thousands of children is folded');
    // picking a node still works at that size
    const box = await page.getByTestId('tree-view').boundingBox();
    const [x, y] = await page.evaluate(() => window.hexplan.treeNode(0));
    await page.mouse.click(box.x + x, box.y + y);
    assert.equal((await page.evaluate(() => window.hexplan.state.tree.selected)), 0);
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});
