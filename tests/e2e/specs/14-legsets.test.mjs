// The page tells the truth before Run about sets of broken legs (docs/model.md §7.4): a pair
// that is not opposite cannot walk, because when one leg swings the three left to hold the
// body are neighbours, and three neighbours' workspaces all lie at least 0.067 m beyond a
// line through the COG. The legs panel names the legs and that reason (the margin below
// zero said as "outside by"), and so does the replan menu when the leg chosen to break at
// the current step makes such a set with the legs already broken. Opposite pairs walk: no
// warning for them.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { openApp, closeBrowser, state, waitState } from '../lib/harness.mjs';

after(closeBrowser);

// The figure of §7.4, from the robot file: L4, L5, L6 reach at most y = -0.29 + 0.86 sin 15°
// (the outer corner of L6's sector: the coxa end at bearing -30°, the sector's edge at
// -30° + 45°), so the COG at y = 0 stays that far outside their polygon. By the 60°
// symmetry the same figure holds for any three neighbours.
const robot = JSON.parse(readFileSync(new URL('../../../assets/robots/elspider.json', import.meta.url), 'utf8'));
const rad = (d) => (d * Math.PI) / 180;
const apex = robot.body_radius + robot.coxa;
const b6 = robot.hip_bearing_deg[5];
const reachY = apex * Math.sin(rad(b6)) + robot.workspace_r_max * Math.sin(rad(b6 + robot.workspace_half_angle_deg));
const OUTSIDE = (-reachY).toFixed(3);

const legMessage = (page) => page.textContent('#leg-message');
const toggle = (page, leg) => page.getByTestId(`leg-toggle-${leg}`).click();

async function goToStep(page, k) {
  const [x, y] = await page.evaluate((kk) => window.hexplan.gaitCell(kk, 1), k);
  await page.getByTestId('gait-chart').click({ position: { x, y } });
  await waitState(page, (s, kk) => s.playback.step === kk && !s.playback.playing, k, 10000);
}

// The reason for a set that cannot walk: the swing leg, the three neighbours that would hold
// the body, and the figure, said as outside (never a negative margin).
function assertReason(text, set, swing, holders) {
  assert.ok(OUTSIDE === '0.067', `docs/model.md §7.4's figure from the robot file: ${OUTSIDE}`);
  assert.ok(text.includes(`${set} cannot walk: when ${swing} swings, ${holders} must hold the body`), text);
  assert.ok(text.includes('three neighbouring legs'), text);
  assert.ok(text.includes(`outside their polygon by at least ${OUTSIDE} m`), text);
  assert.ok(text.includes('docs/model.md §7.4'), text);
  assert.doesNotMatch(text, /-\d/, 'no negative figure');
  assert.doesNotMatch(text, /margin/i, 'no "margin" below zero');
}

test('the legs panel and the replan menu name the legs that cannot walk together, and why', async () => {
  const app = await openApp('map=flat&method=free-gait&seed=1');
  try {
    const { page, errors } = app;
    // L1 then L3: when L2 swings, L4 L5 L6 (the right side, three neighbours) must hold it
    await toggle(page, 1);
    assert.doesNotMatch(await legMessage(page), /cannot|outside/, 'L1 alone walks');
    await toggle(page, 3);
    assert.deepEqual((await state(page)).broken, [1, 3]);
    assertReason(await legMessage(page), 'L1+L3', 'L2', 'L4 L5 L6');

    // L3 off, L4 on: the opposite pair L1+L4 can walk, the warning goes
    await toggle(page, 3);
    await toggle(page, 4);
    assert.deepEqual((await state(page)).broken, [1, 4]);
    const opposite = await legMessage(page);
    assert.doesNotMatch(opposite, /cannot|outside/, opposite);
    assert.match(opposite, /Broken: L1, L4/);

    // a plan with L1 broken; at a step, the replan menu: L3 would make L1+L3, L4 L1+L4
    await toggle(page, 4);
    assert.deepEqual((await state(page)).broken, [1]);
    await page.getByTestId('run-button').click();
    const s = await waitState(page, (st) => st.status === 'finished' && st.run && st.run.result && st.playback.steps > 0, null, 90000);
    assert.ok(s.playback.steps > 3, `the plan has ${s.playback.steps} steps`);
    const k = 3;
    await goToStep(page, k);
    const warning = page.getByTestId('replan-warning');
    await page.selectOption('#replan-leg', '3');
    await warning.waitFor({ state: 'visible', timeout: 5000 });
    const text = await warning.textContent();
    assert.ok(text.startsWith(`Breaking L3 at step ${k} leaves L1+L3 broken, which cannot walk: `), text);
    assertReason(text.replace(/^.*?which cannot walk: /, 'L1+L3 cannot walk: '), 'L1+L3', 'L2', 'L4 L5 L6');
    assert.equal(await page.getByTestId('replan').isDisabled(), false, 'a warning, not a refusal');

    await page.selectOption('#replan-leg', '4');
    await warning.waitFor({ state: 'hidden', timeout: 5000 });
    assert.equal((await warning.textContent()).trim(), '');
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});

test('adjacent legs: cannot walk on the extended model, cannot even stand with the legs up from the start', async () => {
  // fault_standing 1 (the default): L1+L2 stand at the start, but L3's swing needs L4 L5 L6
  let app = await openApp('map=flat&method=free-gait&broken=1,2');
  try {
    assertReason(await legMessage(app.page), 'L1+L2', 'L3', 'L4 L5 L6');
    assert.doesNotMatch(await legMessage(app.page), /cannot stand/);
  } finally {
    await app.close();
  }
  // fault_standing 0 (the paper): up from the start, the nominal feet of L3 L4 L5 L6 put
  // the COG on the line from L3's to L6's (bearings 150° and -30°, through the centre)
  app = await openApp('map=flat&method=free-gait&broken=1,2&params=fault_standing:0');
  try {
    const text = await legMessage(app.page);
    assert.ok(text.startsWith('L1+L2 cannot stand: with the broken legs up from the start, L3 L4 L5 L6 at their nominal footholds leave the COG on the edge of their polygon'), text);
    assert.match(text, /step 0 as stuck/);
    assert.doesNotMatch(text, /-\d/);
  } finally {
    await app.close();
  }
});

// The replan menu warns about the leg the user picks, not about the leg it merely starts
// on: with L5 broken, the menu opens on a leg (L3 at first, L1 once L1 was the pick of an
// earlier run) whose pair with L5 cannot walk, and nothing is said, in red or otherwise,
// until the user picks a leg. Picking L1 then says L1+L5 cannot walk (L1 and L5 are not
// opposite: 5 - 1 != 3), picking L2 (opposite L5) says nothing.
test('the replan menu warns only once the user picks the leg', async () => {
  const app = await openApp('map=flat&method=free-gait&seed=1&broken=5');
  try {
    const { page, errors } = app;
    const warning = page.getByTestId('replan-warning');
    const menuWarns = () => page.evaluate(() => document.querySelector('#replan-leg').classList.contains('warn'));
    const runToEnd = async (oldId) => {
      await page.getByTestId('run-button').click();
      return waitState(page, (st, id) => st.status === 'finished' && st.run && st.run.id !== id && st.run.result && st.playback.steps > 0, oldId, 90000);
    };
    let s = await runToEnd(null);
    assert.ok(s.playback.steps > 3, `the plan has ${s.playback.steps} steps`);
    const k = 3;
    await goToStep(page, k);
    const opened = Number(await page.inputValue('#replan-leg'));
    assert.ok(opened !== 5 && opened !== 2, `the menu opens on L${opened}, a leg that makes a pair with L5 that cannot walk`);
    await page.waitForTimeout(300);
    assert.equal(await warning.isHidden(), true, 'no warning before the user picks a leg');
    assert.equal((await warning.textContent()).trim(), '');
    assert.equal(await menuWarns(), false, 'the menu is not marked red before a pick');

    // the user picks L1: now the warning, naming L1+L5
    await page.selectOption('#replan-leg', '1');
    await warning.waitFor({ state: 'visible', timeout: 5000 });
    const text = await warning.textContent();
    assert.ok(text.startsWith(`Breaking L1 at step ${k} leaves L1+L5 broken, which cannot walk: `), text);
    assert.equal(await menuWarns(), true);
    // L2 with L5 is an opposite pair: it walks, nothing to say
    await page.selectOption('#replan-leg', '2');
    await warning.waitFor({ state: 'hidden', timeout: 5000 });
    await page.selectOption('#replan-leg', '1');
    await warning.waitFor({ state: 'visible', timeout: 5000 });

    // another run: the menu stays on L1, but that is no pick for this plan yet
    s = await runToEnd(s.run.id);
    await goToStep(page, k);
    assert.equal(await page.inputValue('#replan-leg'), '1', 'the menu opens on L1');
    await page.waitForTimeout(300);
    assert.equal(await warning.isHidden(), true, 'no "L1+L5 cannot walk" before the user picks');
    assert.equal(await menuWarns(), false);
    await page.selectOption('#replan-leg', '1');
    await warning.waitFor({ state: 'visible', timeout: 5000 });
    assert.ok((await warning.textContent()).includes('leaves L1+L5 broken, which cannot walk'));
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});
