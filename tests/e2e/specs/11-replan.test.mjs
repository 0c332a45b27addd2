// Mid-walk faults in the UI: play a plan to a step, break a leg there and "replan from
// here". The new run continues the old plan (POST /api/runs continue): its states up to k
// are the old run's (compared against the API), the gait chart keeps the old columns up to
// k and shows the leg red once it is lifted after k, never swinging or landing again; the
// playback stands at step k. Then the user changes their mind: back to an earlier step,
// another leg, another method (a search). Every search method and the free gait replan
// with the parameters the page shows at the time; the URL describes the continued run, so
// Back, Forward and a reload show the same plans.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, closeBrowser, state, waitState, api, VIEWPORTS } from '../lib/harness.mjs';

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
  return waitState(page, (s, id) => s.run && s.run.id !== id && s.status === 'finished' && s.run.result && s.playback.steps > 0, oldId, 90000);
}

// After a history move or a reload: a new run (planned again) has ended and is shown.
async function settled(page, oldId) {
  return waitState(page, (s, id) => s.ready && s.run && s.run.id !== id && s.status === 'finished' && s.run.result && s.playback.steps > 0 && !s.phasesPending, oldId, 90000);
}
const planOf = async (s) => (await api('GET', `/api/runs/${s.run.id}`)).body.plan;
const hashOf = (s) => new URLSearchParams(s.hash.slice(1));

// Sets a parameter in the method panel as a user types it.
async function setParam(page, name, value) {
  await page.fill(`#param-${name}`, String(value));
}

// k: the first step >= 3 where leg `leg` stands and the plan goes on after it.
function standingStep(plan, leg, from = 3) {
  for (let i = from; i < plan.states.length - 1; i++) if (plan.states[i].contact[leg - 1]) return i;
  return -1;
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
    // the map draws L3 broken once it is up after step k, not while it still stands
    const up = second.states.findIndex((st, i) => i > k && !st.contact[2]);
    assert.deepEqual(s1.brokenShown, second.states[k].contact[2] ? [] : [3], `at step ${k}`);
    await goToStep(page, up);
    assert.deepEqual((await state(page)).brokenShown, [3], `at step ${up}, L3 up`);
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

test('every search method and the free gait replan from a mid-walk step with the page\'s parameters', async () => {
  const app = await openApp('map=flat&method=free-gait&seed=1');
  try {
    const { page, errors } = app;
    await page.getByTestId('run-button').click();
    let s0 = await waitState(page, (s) => s.status === 'finished' && s.run && s.run.result && s.playback.steps > 0, null, 60000);
    const first = await planOf(s0);
    const k = standingStep(first, 3);
    assert.ok(k > 0, 'L3 stands at a step >= 3 before the end');
    // each method with small parameters of its own, typed into the panel before the replan:
    // the continued run must plan with these, not with the free gait run's defaults
    const cases = [
      ['free-gait', {}],
      ['sliding-mcts', { n_samp: 200, c_ucb: 0.4 }],
      ['fast-mcts-random', { max_nodes: 50000 }],
      ['fast-mcts-expert', { max_nodes: 50000 }],
      ['mcts', { n_iter: 60, sh: 0.5 }],
    ];
    for (const [method, params] of cases) {
      await page.selectOption('#method-select', method);
      for (const [name, v] of Object.entries(params)) await setParam(page, name, v);
      await goToStep(page, k);
      const s1 = await breakAndReplan(page, 3, s0.run.id);
      const plan = await planOf(s1);
      checkContinued(first, plan, k, 3, s1);
      assert.equal(plan.method, method);
      for (const [name, v] of Object.entries(params)) assert.equal(plan.params[name], v, `${method}: params.${name} as typed`);
      assert.equal(plan.params.preset, 'extended');
      // the URL names the continued run, the step and the fault
      const h = hashOf(s1);
      assert.equal(h.get('continue'), `${s0.run.id}@${k}`, s1.hash);
      assert.equal(h.get('faults'), `3@${k}`);
      assert.equal(h.get('method'), method);
      // Back: the run it continued (planned again from the start: the same plan), at step k
      await page.evaluate(() => history.back());
      s0 = await settled(page, s1.run.id);
      assert.equal(hashOf(s0).get('continue'), null, s0.hash);
      assert.deepEqual((await planOf(s0)).states, first.states);
      assert.equal(s0.playback.step, k);
      assert.equal(s0.method, 'free-gait');
      // the panel shows the original run's settings again: no parameters typed
      assert.deepEqual(await page.evaluate(() => [...document.querySelectorAll('#params input')].filter((i) => i.value !== '').map((i) => i.id)), []);
    }
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});

test('a session at 800 px: replan twice, Back, reload, change of mind; Forward', async () => {
  const app = await openApp('map=flat&method=free-gait&seed=1', { viewport: VIEWPORTS.narrow });
  try {
    const { page, errors } = app;
    await page.getByTestId('run-button').click();
    const s0 = await waitState(page, (s) => s.status === 'finished' && s.run && s.run.result && s.playback.steps > 0, null, 60000);
    const first = await planOf(s0);
    const k1 = standingStep(first, 3);
    await page.selectOption('#method-select', 'sliding-mcts');
    await setParam(page, 'n_samp', 150);
    await goToStep(page, k1);
    const sA = await breakAndReplan(page, 3, s0.run.id);
    const planA = await planOf(sA);
    checkContinued(first, planA, k1, 3, sA);
    // the second fault: L6 (L3's opposite), at a later step of the continued plan where it stands
    const k2 = standingStep(planA, 6, k1 + 1);
    assert.ok(k2 > k1, `L6 stands after step ${k1} of the continued plan`);
    await goToStep(page, k2);
    const sB = await breakAndReplan(page, 6, sA.run.id);
    const planB = await planOf(sB);
    checkContinued(planA, planB, k2, 6, sB);
    assert.deepEqual(planB.faults, [{ leg: 3, step: k1 }, { leg: 6, step: k2 }]);
    assert.equal(hashOf(sB).get('continue'), `${sA.run.id}@${k2}`);

    // Back: the first continuation again (continued from the first run once more), with
    // the settings it was planned with
    await page.evaluate(() => history.back());
    const sA2 = await settled(page, sB.run.id);
    assert.equal(hashOf(sA2).get('continue'), `${s0.run.id}@${k1}`, sA2.hash);
    const planA2 = await planOf(sA2);
    assert.deepEqual(planA2.states, planA.states, 'Back shows the same continued plan');
    assert.deepEqual(sA2.gait, sA.gait);
    assert.equal(sA2.playback.step, k2, 'at the step it was left at (where the second replan began)');

    // reload: the link alone gives that plan again
    const hash = sA2.hash;
    await page.reload();
    const sR = await settled(page, sA2.run.id);
    assert.equal(sR.hash, hash);
    assert.deepEqual((await planOf(sR)).states, planA.states, 'a reload shows the same continued plan');
    assert.deepEqual(sR.gait, sA.gait);
    assert.equal(sR.method, 'sliding-mcts');
    assert.equal(await page.inputValue('#param-n_samp'), '150');
    // the link in a new tab (a fresh context): the same continued plan
    const other = await openApp(hash.slice(1));
    try {
      const sO = await settled(other.page, sR.run.id);
      assert.deepEqual((await planOf(sO)).states, planA.states, 'a new tab shows the same continued plan');
      assert.deepEqual(sO.gait, sA.gait);
      assert.equal(sO.playback.step, k2);
    } finally {
      await other.close();
    }

    // change of mind: from step 2 of this plan, L1 instead, with the free gait (L3's later
    // fault is dropped), as a new history entry
    await page.selectOption('#method-select', 'free-gait');
    await goToStep(page, 2);
    const sC = await breakAndReplan(page, 1, sR.run.id);
    const planC = await planOf(sC);
    checkContinued(planA, planC, 2, 1, sC);
    assert.deepEqual(planC.faults, [{ leg: 1, step: 2 }]);
    assert.equal(planC.method, 'free-gait');
    // Back twice: the reloaded continuation, then the run from the start (no fault at all)
    await page.evaluate(() => history.back());
    const sBack = await settled(page, sC.run.id);
    assert.deepEqual((await planOf(sBack)).states, planA.states);
    assert.equal(sBack.playback.step, 2);
    assert.equal(sBack.method, 'sliding-mcts');
    await page.evaluate(() => history.back());
    const sStart = await settled(page, sBack.run.id);
    const planStart = await planOf(sStart);
    assert.deepEqual(planStart.states, first.states);
    assert.deepEqual(planStart.faults, []);
    assert.equal(sStart.playback.step, k1);
    // Forward: the continuation again
    await page.evaluate(() => history.forward());
    const sF = await settled(page, sStart.run.id);
    assert.deepEqual((await planOf(sF)).states.slice(0, k1 + 1), first.states.slice(0, k1 + 1));
    assert.equal(hashOf(sF).get('faults'), `3@${k1}`);
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});

test('a link to a continued run the server no longer has says so', async () => {
  const app = await openApp('map=flat&method=free-gait&seed=1&continue=r00000000000000ff@3&faults=3@3&step=3', { allowErrors: [/404/] });
  try {
    const { page } = app;
    const s = await waitState(page, (s) => s.ready && s.status === 'error', null, 20000);
    assert.equal(s.playback.steps, 0, 'no plan is shown');
    const text = await page.textContent('#metrics');
    assert.match(text, /Run r00000000000000ff is not on the server any more/);
    assert.match(text, /from step 3/);
    // the link stays as it was (so the user sees what was asked for)
    assert.equal(hashOf(s).get('continue'), 'r00000000000000ff@3');
    // a malformed one is named, never guessed
    await page.evaluate(() => { location.hash = '#map=flat&method=free-gait&continue=nonsense'; });
    await waitState(page, () => /continue=nonsense is not <run id>@<step>/.test(document.querySelector('#toast').textContent), null, 10000);
  } finally {
    await app.close();
  }
});

// The legs the replan menu offers (their values), and what it shows.
const offered = (page) => page.evaluate(() => [...document.querySelectorAll('#replan-leg option')].map((o) => o.value).filter(Boolean).map(Number));
const menuText = (page) => page.evaluate(() => document.querySelector('#replan-leg').textContent);

test('the replan menu offers only the legs still working at the step, and says when none is left to break', async () => {
  const app = await openApp('map=flat&method=free-gait&seed=1&broken=1');
  try {
    const { page, errors } = app;
    await page.getByTestId('run-button').click();
    const s0 = await waitState(page, (s) => s.status === 'finished' && s.run && s.run.result && s.playback.steps > 0, null, 60000);
    const first = await planOf(s0);
    assert.deepEqual(first.broken_legs, [1]);
    // L1 is broken from the start: every step offers the other five
    const k = standingStep(first, 4);
    assert.ok(k > 0, 'L4 stands at a step >= 3 before the end');
    await goToStep(page, k);
    assert.deepEqual(await offered(page), [2, 3, 4, 5, 6]);
    const sA = await breakAndReplan(page, 4, s0.run.id);
    const planA = await planOf(sA);
    checkContinued(first, planA, k, 4, sA);
    // at step k L4 is broken (it breaks in state k, docs/model.md §7.3) even while it still
    // carries load: L1 and L4 are out, L2, L3, L5, L6 are offered; one step earlier L4 worked
    assert.deepEqual(await offered(page), [2, 3, 5, 6]);
    assert.equal(await page.getByTestId('replan').isDisabled(), false);
    await goToStep(page, k - 1);
    assert.deepEqual(await offered(page), [2, 3, 4, 5, 6]);
    // the server refuses the leg the menu leaves out: L4 again, one step after k
    const again = await api('POST', '/api/runs', { continue: { run: sA.run.id, step: k + 1 }, faults: [{ leg: 4, step: k + 1 }] });
    assert.equal(again.status, 400, JSON.stringify(again.body));
    assert.match(JSON.stringify(again.body), /L4 is already broken/);

    // a third leg, L2, where it stands at or after k: then three legs are out, and breaking a
    // fourth would leave two, fewer than the three a hexapod stands on: none is offered
    await goToStep(page, k);
    const j = standingStep(planA, 2, k);
    assert.ok(j >= k, `L2 stands at a step >= ${k} of the continued plan`);
    await goToStep(page, j);
    const sB = await breakAndReplan(page, 2, sA.run.id);
    assert.equal(sB.playback.step, j);
    assert.deepEqual(await offered(page), []);
    assert.match(await menuText(page), /no leg left to break/);
    assert.equal(await page.getByTestId('replan').isDisabled(), true, 'nothing to replan with');
    assert.equal(await page.locator('#replan-leg').isDisabled(), true);
    // back to the step before L2 broke: L2 works there again (L4 too if that is before k)
    await goToStep(page, j - 1);
    assert.deepEqual(await offered(page), j - 1 >= k ? [2, 3, 5, 6] : [2, 3, 4, 5, 6]);
    assert.equal(await page.getByTestId('replan').isDisabled(), false);
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});
