// Draw footholds and a hole, save, reload, see them; a failed save loses nothing; undo/redo.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, closeBrowser, state, waitState, api } from '../lib/harness.mjs';

after(closeBrowser);

const NAME = 'e2e-field-' + process.pid;

async function clickMap(page, x, y, opts) {
  const [sx, sy] = await page.evaluate(([x, y]) => window.hexplan.mapToScreen(x, y), [x, y]);
  const box = await page.getByTestId('map-canvas').boundingBox();
  await page.mouse.click(box.x + sx, box.y + sy, opts);
}
async function dragMap(page, a, b) {
  const box = await page.getByTestId('map-canvas').boundingBox();
  const [ax, ay] = await page.evaluate(([x, y]) => window.hexplan.mapToScreen(x, y), a);
  const [bx, by] = await page.evaluate(([x, y]) => window.hexplan.mapToScreen(x, y), b);
  await page.mouse.move(box.x + ax, box.y + ay);
  await page.mouse.down();
  await page.mouse.move(box.x + (ax + bx) / 2, box.y + (ay + by) / 2, { steps: 4 });
  await page.mouse.move(box.x + bx, box.y + by, { steps: 4 });
  await page.mouse.up();
}

test('draw footholds and a hole, save, reload, see them', async () => {
  let app = await openApp('map=flat');
  try {
    const { page, errors } = app;
    let s = await state(page);
    assert.equal(s.map.name, 'flat');
    await page.click('#tools [data-tool=point]');
    const pts = [[1.0, 1.0], [1.5, -1.0], [2.0, 0.5], [2.5, -0.5], [3.0, 1.5]];
    for (const [x, y] of pts) await clickMap(page, x, y);
    s = await state(page);
    assert.equal(s.map.points, 5, 'five footholds added');
    assert.equal(s.map.dirty, true);
    // a hole: rectangle tool in hole mode
    await page.click('#tools [data-tool=rect]');
    await page.click('#shape-kind label:has-text("hole")');
    await dragMap(page, [5, 0.5], [6.5, 2]);
    s = await state(page);
    assert.equal(s.map.holes, 1);
    assert.equal(s.map.undo, 6, 'one undo entry per edit');
    // undo and redo the hole
    await page.keyboard.press('Control+z');
    assert.equal((await state(page)).map.holes, 0);
    await page.keyboard.press('Control+Shift+z');
    assert.equal((await state(page)).map.holes, 1);

    // failed saves: bad name, built-in name; the drawing stays
    await page.fill('[data-testid=map-name-input]', 'bad name!');
    await page.click('[data-testid=save-map-button]');
    await page.waitForSelector('#toast.error');
    assert.match(await page.textContent('#toast'), /Map name/);
    await page.fill('[data-testid=map-name-input]', 'flat');
    await page.click('[data-testid=save-map-button]');
    await page.waitForFunction(() => /built-in/.test(document.querySelector('#toast').textContent));
    s = await state(page);
    assert.equal(s.map.points, 5);
    assert.equal(s.map.holes, 1);
    assert.equal(s.map.dirty, true);

    // save for real
    await page.fill('[data-testid=map-name-input]', NAME);
    await page.click('[data-testid=save-map-button]');
    s = await waitState(page, (s) => !s.map.dirty);
    assert.equal(s.map.name, NAME);
    const onServer = await api('GET', `/api/maps/${NAME}`);
    assert.equal(onServer.status, 200);
    assert.equal(onServer.body.points.length, 5);
    assert.equal(onServer.body.holes.length, 1);
    // a reload opens it again from the URL
    assert.match(await page.evaluate(() => location.hash), new RegExp(`map=${NAME}`));
    await page.reload();
    await page.waitForFunction(() => window.hexplan && window.hexplan.state.ready);
    s = await state(page);
    assert.equal(s.map.name, NAME);
    assert.equal(s.map.points, 5);
    assert.equal(s.map.holes, 1);
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
  // reload: a fresh browser opens the saved map from the list
  app = await openApp();
  try {
    const { page, errors } = app;
    await page.getByTestId('map-select').selectOption(NAME);
    const s = await waitState(page, (s, n) => s.map.name === n, NAME);
    assert.equal(s.map.points, 5);
    assert.equal(s.map.holes, 1);
    assert.equal(s.map.regions, 1);
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});

test('an invalid edit gets a clear message', async () => {
  const app = await openApp('map=flat');
  try {
    const { page, errors } = app;
    // a foothold outside the bounds is refused with a message
    await page.click('#tools [data-tool=point]');
    await clickMap(page, 4, 3.2);
    await page.waitForSelector('#toast.error');
    assert.match(await page.textContent('#toast'), /inside the map bounds/);
    assert.equal((await state(page)).map.points, 0);
    // a polygon of two vertices is refused
    await page.click('#tools [data-tool=polygon]');
    await clickMap(page, 1, 1);
    await clickMap(page, 2, 1);
    await page.keyboard.press('Enter');
    await page.waitForFunction(() => /three vertices/.test(document.querySelector('#toast').textContent));
    assert.equal((await state(page)).map.regions, 1);
    // a triangle region is accepted
    await clickMap(page, 1, 1);
    await clickMap(page, 2, 1);
    await clickMap(page, 1.5, 2);
    await page.keyboard.press('Enter');
    assert.equal((await state(page)).map.regions, 2);
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});

// A saved map is deleted from the picker: Delete is disabled for built-in maps, asks first,
// and a declined question keeps the map; accepted, the server answers 404 for it and the
// picker no longer offers it.
test('delete a saved map from the picker, after changing your mind once', async () => {
  const name = 'e2e-delete-' + process.pid;
  const map = (await api('GET', '/api/maps/flat')).body;
  const put = await api('PUT', `/api/maps/${name}`, { ...map, name });
  assert.ok(put.status === 200 || put.status === 201, `PUT answered ${put.status}`);
  const app = await openApp('map=flat');
  try {
    const { page, errors } = app;
    const button = page.getByTestId('delete-map-button');
    assert.equal(await button.isDisabled(), true, 'a built-in map cannot be deleted');
    await page.getByTestId('map-select').selectOption(name);
    await waitState(page, (s, n) => s.map.name === n, name);
    await page.waitForFunction(() => !document.getElementById('delete-map').disabled, null, { timeout: 5000 });
    // first the user says no: nothing happens
    page.once('dialog', (d) => d.dismiss());
    await button.click();
    assert.equal((await api('GET', `/api/maps/${name}`)).status, 200);
    // then yes
    page.once('dialog', (d) => d.accept());
    await button.click();
    await page.waitForFunction((n) => ![...document.querySelectorAll('#map-select option')].some((o) => o.value === n), name, { timeout: 5000 });
    assert.equal((await api('GET', `/api/maps/${name}`)).status, 404);
    assert.ok(!(await api('GET', '/api/maps')).body.some((m) => m.name === name), 'the list no longer has it');
    assert.deepEqual(errors, []);
  } finally {
    await app.close();
  }
});
