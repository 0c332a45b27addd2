// The tree view with 100,000 nodes: layout and frame times, measured in the page on a
// synthetic MCTS-shaped tree built through the same store the event stream fills.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, closeBrowser } from '../lib/harness.mjs';

after(closeBrowser);

test('100,000-node tree: layout and redraw stay interactive', async () => {
  const app = await openApp();
  try {
    const { page, errors } = app;
    const r = await page.evaluate(() => window.hexplan.bench.tree(100000, 20));
    console.log(`# tree bench: ${JSON.stringify(r)}`);
    assert.equal(r.nodes, 101000);
    // generous bounds for a shared 2-core machine with software rendering
    assert.ok(r.layoutMs < 200, `layout ${r.layoutMs} ms`);
    assert.ok(r.frameMedianMs < 120, `frame ${r.frameMedianMs} ms`);
    assert.ok(r.growFrameMedianMs < 200, `grow frame ${r.growFrameMedianMs} ms`);
    // picking a node still works at that size
    const box = await page.getByTestId('tree-view').boundingBox();
    await page.mouse.click(box.x + box.width / 2, box.y + 40);
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});
