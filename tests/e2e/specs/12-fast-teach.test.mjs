// Fast-MCTS's teaching table, iteration by iteration (Step 1 on flat with the opposite pair
// L3+L6 broken, where the search needs 18 iterations: `hexplan plan --map flat --method
// fast-mcts-random --broken 3,6 --seed 1`; with L3 alone it reaches the goal in one since
// docs/model.md §7.5): the test recomputes each decision from the
// numbers the table shows and checks them against what the server serves.
// The rule (docs/model.md §8.6): the node expanded gets all its new children, each rolled
// out; the farthest (the first of equals) becomes the master branch when its reach beats
// the master branch's reach B, which starts at the start's advance, 0 m by definition, and
// after each iteration is the farthest reach if it beat B, else B again.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, closeBrowser, waitState, api } from '../lib/harness.mjs';

after(closeBrowser);

// The table as shown: B, the rows (child, reach, marked) and the verdict.
async function readTable(page) {
  return page.evaluate(() => {
    const box = document.querySelector('#teach');
    const best = box.querySelector('[data-best]');
    return {
      best: best ? Number(best.dataset.best) : NaN,
      rows: [...box.querySelectorAll('.fast-table tr[data-node]')].map((tr) => ({
        id: Number(tr.dataset.node), reach: Number(tr.dataset.reach), chosen: tr.classList.contains('chosen'),
        text: [...tr.cells].map((c) => c.textContent),
      })),
      verdict: (box.querySelector('[data-verdict]') || {}).dataset?.verdict,
      text: box.textContent,
    };
  });
}

// The served tree (GET ?tree=1) as parent and advance by id.
async function servedTree(id) {
  const t = (await api('GET', `/api/runs/${id}?tree=1`)).body.tree;
  const parent = new Map(), advance = new Map();
  t.id.forEach((n, k) => { parent.set(n, t.parent[k]); advance.set(n, t.advance[k]); });
  return { parent, advance, last: Math.max(...t.id) };
}
const ancestors = (tree, n) => { const out = []; for (let a = n; a !== null && a !== undefined; a = tree.parent.get(a)) out.push(a); return out; };

test('Fast-MCTS: each iteration\'s farthest child and master-branch decision, recomputed', async () => {
  const app = await openApp('map=flat&method=fast-mcts-random&seed=1&broken=3,6');
  try {
    const { page, errors } = app;
    let B = 0;  // the start's advance
    let masterLen = 0;
    const seen = { replaces: 0, stays: 0 };
    for (let it = 1; it <= 10; it++) {
      await page.click('#step-1');
      // play the phases through (next › skips each wait)
      const s = await waitState(page, (s, n) => {
        if (s.phasesPending) document.querySelector('#phase-next').click();
        return s.run && s.run.progress && s.run.progress.iterations === n && !s.phasesPending && s.teach && s.teach.fast && s.teach.fast.phase === 'done' && s.status !== 'running';
      }, it, 30000);
      if (s.run.result) break;  // the search ended (goal): no decision to check
      const f = s.teach.fast;
      const shown = await readTable(page);
      assert.equal(shown.best, B, `iteration ${it}: B as derived from the earlier iterations`);
      assert.equal(shown.rows.length, Math.min(12, f.children.length));
      if (!f.children.length) {
        // a node with no new child (every action already in the tree, or none feasible):
        // nothing is rolled out, the master branch stays
        assert.match(shown.text, new RegExp(`Node ${f.node} has no new child`));
        seen.empty = (seen.empty || 0) + 1;
        assert.equal(s.tree.masterBranch, masterLen, `iteration ${it}: master branch length`);
        continue;
      }
      // the farthest child, the first of equals in the order the search made them
      let chosen = null;
      for (const c of f.children) if (chosen === null || c.reach > chosen.reach) chosen = c;
      const marked = shown.rows.filter((r) => r.chosen);
      assert.deepEqual(marked.map((r) => r.id), [chosen.id], `iteration ${it}: the marked child is the farthest`);
      // each row's reach is its rollout's end (the rollout event) or, without a rollout, its
      // own advance; the table shows them in metres to 3 decimals
      for (const r of shown.rows) {
        const c = f.children.find((x) => x.id === r.id);
        assert.equal(r.reach, c.reach);
        assert.equal(r.text[3], c.reach.toFixed(3));
      }
      const replaces = chosen.reach > B;
      assert.equal(shown.verdict, replaces ? 'replaces' : 'stays', `iteration ${it}: ${chosen.reach} vs B ${B}`);
      const tree = await servedTree(s.run.id);
      // the expanded node lies on the master branch (it backtracked up it)
      if (f.farEnd !== f.node) assert.ok(ancestors(tree, f.farEnd).includes(f.node), `node ${f.node} is on the master branch`);
      if (replaces) {
        seen.replaces++;
        // the chosen child's rollout became the chain: the newest node is its far end, it
        // descends from the chosen child and stands where the rollout ended
        assert.ok(ancestors(tree, tree.last).includes(chosen.id), `the new far end ${tree.last} descends from ${chosen.id}`);
        assert.equal(tree.advance.get(tree.last), chosen.reach);
        masterLen = ancestors(tree, tree.last).length;
        B = chosen.reach;
      } else {
        seen.stays++;
      }
      assert.equal(s.tree.masterBranch, masterLen, `iteration ${it}: master branch length`);
    }
    assert.ok(seen.replaces >= 1 && seen.stays >= 1, `both decisions seen: ${JSON.stringify(seen)}`);
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});
