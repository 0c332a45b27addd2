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
    await waitState(page, (s) => s.status === 'cancelled');
  } finally {
    await app.close();
  }
});

// The labels on the tree (each selected node's UCB term above it, its backup value below
// it, the hovered node's numbers) are placed so that none covers another: before, a hovered
// node on the selected path drew its numbers over its own UCB label.
test('tree labels never overlap, the hovered node\'s included', async () => {
  const app = await openApp('map=flat&method=sliding-mcts&seed=1');
  try {
    const { page, errors } = app;
    await page.click('#step-1');
    await waitState(page, (s) => s.run && s.run.mode === 'step' && s.status === 'paused', null, 20000);
    // Step 100 until the selection goes at least two levels down (the root's untried
    // actions are expanded first), at most 10 times
    let s = null;
    for (let k = 1; k <= 10 && !(s && s.teach && s.teach.select && s.teach.select.path.length >= 3); k++) {
      await page.click('#step-100');
      s = await waitState(page, (st, n) => st.status === 'paused' && st.run.progress && st.run.progress.iterations === n && !st.phasesPending, 1 + 100 * k, 60000);
    }
    assert.ok(s.teach.select.path.length >= 3, `the selection goes ${s.teach.select.path.length - 1} levels down`);
    const path = s.teach.select.path;
    const box = await page.getByTestId('tree-view').boundingBox();
    const overlaps = (ls) => {
      const out = [];
      for (let i = 0; i < ls.length; i++) for (let j = i + 1; j < ls.length; j++) {
        const a = ls[i], b = ls[j];
        if (a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h) out.push(`${a.text} / ${b.text}`);
      }
      return out;
    };
    for (const id of path.slice(1, 4)) {
      const [x, y] = await page.evaluate((n) => window.hexplan.treeNode(n), id);
      await page.mouse.move(box.x + x, box.y + y);
      const labels = await page.waitForFunction((n) => {
        const ls = window.hexplan.treeLabels();
        return ls.some((l) => l.text.startsWith(`#${n} `)) && ls.length > 1 ? ls : null;
      }, id, { timeout: 5000, polling: 50 }).then((h) => h.jsonValue());
      assert.deepEqual(overlaps(labels), [], `hovering node ${id}`);
      for (const l of labels) assert.ok(l.x >= 0 && l.y >= 0 && l.x + l.w <= box.width + 0.5 && l.y + l.h <= box.height + 0.5, `${l.text} inside the view`);
    }
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});
