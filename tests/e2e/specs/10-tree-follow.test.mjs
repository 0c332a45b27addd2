// After a wheel zoom in the tree view, the view keeps following the sliding root: when the
// root slides, the new root takes the old root's place on screen (at the same zoom), so the
// view never stares at an empty region.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, closeBrowser, state, waitState } from '../lib/harness.mjs';

after(closeBrowser);

test('a zoomed tree view follows the sliding root', async () => {
  // n_samp 60: the root slides after every 60 samples
  const app = await openApp('map=flat&method=sliding-mcts&seed=1&params=n_samp:60');
  try {
    const { page } = app;
    await page.click('#step-10');
    let s = await waitState(page, (s) => s.status === 'paused' && s.iterations === 10 && !s.phasesPending);
    const root0 = s.tree.root;
    // zoom in on the root with the wheel
    const box = await page.getByTestId('tree-view').boundingBox();
    const [rx, ry] = await page.evaluate(() => window.hexplan.treeTop());
    await page.mouse.move(box.x + rx, box.y + ry + 20);
    await page.mouse.wheel(0, -400);
    await page.waitForTimeout(100);
    s = await state(page);
    assert.equal(s.tree.autoFit, false);
    const before = await page.evaluate(() => window.hexplan.treeTop());
    // 60 more samples: the decision is made and the root slides
    await page.click('#step-100');
    s = await waitState(page, (s, r) => s.status === 'paused' && !s.phasesPending && s.tree.root !== r, root0, 30000);
    await page.waitForTimeout(150);
    s = await state(page);
    assert.equal(s.tree.top, s.tree.root, 'the view is laid out from the new root');
    assert.equal(s.tree.autoFit, false, 'the zoom stays');
    const after = await page.evaluate(() => window.hexplan.treeTop());
    assert.ok(Math.abs(after[0] - before[0]) < 1 && Math.abs(after[1] - before[1]) < 1, `root at ${after} where the old one was (${before})`);
    // and the root is inside the canvas (not off in a blank region)
    assert.ok(after[0] >= 0 && after[0] <= box.width && after[1] >= 0 && after[1] <= box.height);
    await page.getByTestId('cancel-button').click();
    await waitState(page, (s) => s.status === 'finished');
  } finally {
    await app.close();
  }
});
