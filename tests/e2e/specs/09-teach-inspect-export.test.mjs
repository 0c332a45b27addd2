// The UCB teaching panel, the node inspector and the exports, on one page each. The UCB
// numbers are recomputed here from the rule UCB = value + C * sqrt(2 ln N / n) with the
// tree's visits and values the panel shows; the chosen child must be the largest among
// those not skipped, and its UCB must equal the one the server sent with the select event.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, closeBrowser, state, waitState, api } from '../lib/harness.mjs';

after(closeBrowser);

const C = 0.3; // c_ucb's default (GET /api/params), checked below

test('Sliding-MCTS stepped: the UCB table, J terms, and a clicked node drawn from the server', async () => {
  const app = await openApp('map=flat&method=sliding-mcts&seed=1');
  try {
    const { page } = app;
    const params = (await api('GET', '/api/params')).body;
    assert.equal(params.find((p) => p.name === 'c_ucb').default, C);
    const w = Object.fromEntries(['w_sim_step', 'w_step_exp', 'w_margin_exp', 'w_dis_to_par'].map((n) => [n, params.find((p) => p.name === n).default]));
    // 40 iterations fill the root's fan (fully expanded), so selection goes through UCB
    await page.click('#step-100');
    let s = await waitState(page, (s) => s.status === 'paused' && !s.phasesPending && s.iterations >= 100, null, 30000);
    await page.getByTestId('step-button').click();
    s = await waitState(page, (s, n) => s.iterations === n && !s.phasesPending && s.teach && s.teach.backup, s.iterations + 1, 20000);
    const sel = s.teach.select;
    assert.ok(sel.levels.length >= 1, 'at least one UCB choice');
    for (const L of sel.levels) {
      const considered = L.rows.filter((r) => !r.skipped);
      for (const r of considered) {
        const expect = r.visits ? r.mean + C * Math.sqrt((2 * Math.log(Math.max(1, L.parentVisits))) / r.visits) : Infinity;
        assert.ok(Math.abs(r.ucb - expect) < 1e-9 || (r.ucb === null && expect === Infinity), `UCB of node ${r.id}`);
      }
      const chosen = L.rows.find((r) => r.chosen);
      assert.ok(chosen && !chosen.skipped, 'the chosen child was not skipped');
      assert.ok(considered.every((r) => r.ucb <= chosen.ucb + 1e-12), 'the chosen child has the largest UCB');
      assert.ok(Math.abs(chosen.ucb - L.ucb) < 1e-9, 'the server chose the same number');
    }
    // the caption names the same runner-up as the table: the best child UCB compared (never
    // one it skipped as exhausted)
    const L0 = sel.levels[0];
    const others = L0.rows.filter((r) => !r.chosen && !r.skipped).sort((a, b) => b.ucb - a.ucb);
    const caption = await page.textContent('#caption');
    if (others.length) assert.match(caption, new RegExp(`: UCB picked node ${L0.chosen} \\(depth 1\\) with [0-9.]+ (by [0-9.]+ over|, tied with) node ${others[0].id} \\(`));
    // the table is on screen: a marked row per level shown, and the skipped ones say so
    assert.equal(await page.locator('#teach tr.chosen').count(), 1);
    assert.equal(await page.locator('#teach tr.skipped').count(), sel.levels[sel.levels.length - 1].rows.filter((r) => r.skipped).length);
    // J's four terms add up to the score the backup carried
    const b = s.teach.backup;
    assert.equal(b.terms.length, 4);
    const J = w.w_sim_step * b.terms[0] + w.w_step_exp * b.terms[1] + w.w_margin_exp * b.terms[2] + w.w_dis_to_par * b.terms[3];
    assert.ok(Math.abs(J - b.score) < 1e-9, `J ${J} = score ${b.score}`);
    assert.match(await page.textContent('#teach'), /J_SimStepL/);

    // click the expanded node in the tree: the inspector shows the server's state of it
    const id = b.node;
    const box = await page.getByTestId('tree-view').boundingBox();
    const [nx, ny] = await page.evaluate((id) => window.hexplan.treeNode(id), id);
    await page.mouse.click(box.x + nx, box.y + ny);
    s = await waitState(page, (s, id) => s.nodeState && s.nodeState.id === id, id, 10000);
    const direct = await api('GET', `/api/runs/${s.run.id}/nodes/${id}`);
    assert.equal(direct.status, 200);
    assert.deepEqual(s.nodeState.body, direct.body.body);
    assert.deepEqual(s.nodeState.contact, direct.body.contact);
    assert.equal(s.nodeState.parent, sel.path[sel.path.length - 1]);
    assert.match(await page.getByTestId('node-info').textContent(), new RegExp(`node ${id} +parent ${s.nodeState.parent}`));
    assert.match(await page.getByTestId('node-info').textContent(), /stability margin/);
    await page.getByTestId('cancel-button').click();
    await waitState(page, (s) => s.status === 'cancelled');
  } finally {
    await app.close();
  }
});

test('standard MCTS stepped: the pass rule and the rollout verdict', async () => {
  const app = await openApp('map=flat&method=mcts&seed=3');
  try {
    const { page } = app;
    await page.click('#step-10');
    await waitState(page, (s) => s.status === 'paused' && s.iterations === 10 && !s.phasesPending);
    await page.getByTestId('step-button').click();
    const s = await waitState(page, (s) => s.iterations === 11 && !s.phasesPending && s.teach && s.teach.backup, null, 20000);
    const text = await page.textContent('#teach');
    assert.match(text, /Pass rule: a rollout passes when it gets SH = 1\.00 m ahead/);
    // the verdict follows the backup's score (1 pass, 0 no pass)
    assert.match(text, s.teach.backup.score >= 0.5 ? /pass \(1\)/ : /no pass \(0\)/);
    await page.getByTestId('cancel-button').click();
    await waitState(page, (s) => s.status === 'cancelled');
  } finally {
    await app.close();
  }
});

test('a finished run exports its plan JSON and the server-rendered pictures', async () => {
  const app = await openApp('map=flat&method=tripod&seed=1');
  try {
    const { page } = app;
    assert.equal(await page.getByTestId('export-plan').isDisabled(), true, 'nothing to export before a run');
    await page.getByTestId('run-button').click();
    const s = await waitState(page, (s) => s.status === 'finished' && s.playback.steps > 0);
    let [dl] = await Promise.all([page.waitForEvent('download'), page.getByTestId('export-plan').click()]);
    const plan = JSON.parse(await streamText(await dl.createReadStream()));
    const direct = await api('GET', `/api/runs/${s.run.id}`);
    assert.deepEqual(plan.states, direct.body.plan.states);
    assert.equal(plan.method, 'tripod');
    // a gait has no tree to draw
    assert.equal(await page.locator('#export-view option[value=tree]').isDisabled(), true);
    for (const v of ['top', 'gait']) {
      await page.selectOption('#export-view', v);
      [dl] = await Promise.all([page.waitForEvent('download'), page.getByTestId('export-image').click()]);
      const bytes = await streamBytes(await dl.createReadStream());
      // a PNG: its 8-byte signature
      assert.deepEqual([...bytes.subarray(0, 8)], [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a], `${v} is a PNG`);
      assert.match(dl.suggestedFilename(), new RegExp(`tripod.*${v}.*\\.png$`));
    }
  } finally {
    await app.close();
  }
});

async function streamBytes(stream) {
  const chunks = [];
  for await (const c of stream) chunks.push(c);
  return Buffer.concat(chunks);
}
async function streamText(stream) { return (await streamBytes(stream)).toString('utf8'); }
