// Mid-walk faults in the UI: play a plan to a step, break a leg there and "replan from
// here". The new run continues the old plan (POST /api/runs continue): its states up to k
// are the old run's (compared against the API), the gait chart keeps the old columns up to
// k and shows the leg red once it is lifted after k, never swinging or landing again; the
// playback stands at step k. Then the user changes their mind: back to an earlier step,
// another leg, another method (a search).
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, closeBrowser, state, waitState, api } from '../lib/harness.mjs';

after(closeBrowser);

// Picks step k on the gait chart (a click on its column) and waits for the playback there.
async function goToStep(page, k) {
  const [x, y] = await page.evaluate((kk) => window.hexplan.gaitCell(kk, 1), k);
  await page.getByTestId('gait-chart').click({ position: { x, y } });
  await waitState(page, (s, kk) => s.playback.step === kk && !s.playback.playing, k, 10000);
}

async function breakAndReplan(page, leg, oldId) {
  await page.selectOption('#replan-leg', String(leg));
  await page.getByTestId('replan').click();
  return waitState(page, (s, id) => s.run && s.run.id !== id && s.status === 'finished' && s.run.result, oldId, 90000);
}

function checkContinued(oldPlan, newPlan, k, leg, s) {
  assert.ok(newPlan.states.length > k + 1, `continued for ${newPlan.states.length - 1 - k} steps`);
  assert.deepEqual(newPlan.states.slice(0, k + 1), oldPlan.states.slice(0, k + 1));
  assert.ok(newPlan.faults.some((f) => f.leg === leg && f.step === k), JSON.stringify(newPlan.faults));
  // after k the broken leg is lifted once (docs/model.md §7.3) and never lands again
  const after = newPlan.states.slice(k + 1).map((st) => st.contact[leg - 1]);
  const lifted = after.indexOf(false);
  assert.ok(lifted >= 0, 'the broken leg is lifted');
  assert.ok(after.slice(lifted).every((c) => c === false), 'the broken leg never lands again');
  // the gait chart: columns 1..k as before; from the lift on the leg's cells are red
  const row = s.gait[leg - 1];
  assert.equal(row.length, newPlan.states.length - 1);
  assert.ok(row.slice(k + lifted).every((c) => c === 'broken'), `L${leg} after its lift: ${row.slice(k).join(',')}`);
  assert.ok(row.slice(k, k + lifted).every((c) => c === 'broken_support'), `L${leg} carries load until lifted: ${row.slice(k).join(',')}`);
  assert.equal(s.playback.step, k, 'the playback stands at the step of the fault');
}

test('break a leg at the current step and replan from there, twice', async () => {
  const app = await openApp('map=flat&method=free-gait&seed=1');
  try {
    const { page, errors } = app;
    assert.equal(await page.getByTestId('replan').isDisabled(), true, 'nothing to replan before a run');
    await page.getByTestId('run-button').click();
    const s0 = await waitState(page, (s) => s.status === 'finished' && s.run && s.run.result, null, 60000);
    const first = (await api('GET', `/api/runs/${s0.run.id}`)).body.plan;
    // k: the first step >= 3 where L3 stands (it is a support leg when it breaks)
    let k = -1;
    for (let i = 3; i < first.states.length && k < 0; i++) if (first.states[i].contact[2]) k = i;
    assert.ok(k > 0 && k < first.states.length - 1);
    await goToStep(page, k);
    assert.equal(await page.getByTestId('replan').isDisabled(), false);
    const s1 = await breakAndReplan(page, 3, s0.run.id);
    const second = (await api('GET', `/api/runs/${s1.run.id}`)).body.plan;
    checkContinued(first, second, k, 3, s1);
    assert.deepEqual(s1.gait.map((r) => r.slice(0, k)), s0.gait.map((r) => r.slice(0, k)));
    assert.equal(second.method, 'free-gait');

    // change of mind: back to step 2 of the continued plan, break L1 there with Sliding-MCTS
    // (L3's fault at k > 2 is then dropped: the plan up to 2 had none)
    await page.selectOption('#method-select', 'sliding-mcts');
    await goToStep(page, 2);
    const s2 = await breakAndReplan(page, 1, s1.run.id);
    const third = (await api('GET', `/api/runs/${s2.run.id}`)).body.plan;
    checkContinued(second, third, 2, 1, s2);
    assert.equal(third.method, 'sliding-mcts');
    assert.deepEqual(third.faults, [{ leg: 1, step: 2 }]);
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});
