// The teaching panel agrees with itself and with the server (issue 23, items 6-11), and the
// server's gait-chart picture agrees with the page's chart. Each test is one page and the
// user's steps in order; the fixture fails on any console or page error.
//
// The rules checked:
//  - depth (item 6): one convention everywhere, levels below the current search root. The
//    test derives it from the API alone: the number of `parent` hops from the node to the
//    node with `search_root` true (GET /api/runs/{id}/nodes/{n}); the API's own `depth`
//    counts from the start, so once the sliding root has moved the two differ.
//  - figures (item 7): in every row of the UCB table the shown value and exploration term
//    add up, digit for digit, to the shown UCB; the chosen child's shown UCB is larger than
//    every other compared child's unless their true UCBs are equal, and the caption's lead
//    ("by X over node M (Y)") is the difference of the two shown figures, never 0 unless it
//    says "tied".
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, closeBrowser, waitState, api } from '../lib/harness.mjs';

after(closeBrowser);

// Depth below the search root from the API's parent chain (null: not under it).
async function apiDepth(runId, id, cache = new Map()) {
  const chain = [];
  for (let a = id, hops = 0; a !== null && hops < 10000; hops++) {
    let n = cache.get(a);
    if (!n) {
      const r = await api('GET', `/api/runs/${runId}/nodes/${a}`);
      assert.equal(r.status, 200, `node ${a}`);
      n = r.body;
      cache.set(a, n);
    }
    if (n.search_root) return { depth: chain.length, root: a, apiDepth: (cache.get(id) || n).depth };
    chain.push(a);
    a = n.parent;
  }
  return null;
}

// Plays the phases of the iteration under way through (next ›) and waits for its end.
async function stepOnce(page) {
  const before = (await page.evaluate(() => window.hexplan.state.iterations));
  await page.getByTestId('step-button').click();
  return waitState(page, (s, n) => {
    if (s.phasesPending) document.querySelector('#phase-next').click();
    return s.iterations >= n && !s.phasesPending && (s.status === 'paused' || s.status === 'finished') && s.teach;
  }, before + 1, 30000);
}

// The UCB table as shown: digits, rows' cell texts, the chosen one.
async function readSelectTable(page) {
  return page.evaluate(() => {
    const t = document.querySelector('#teach table.teach-table');
    if (!t) return null;
    return {
      head: document.querySelector('#teach .teach-h').textContent,
      choice: (document.querySelector('#teach [data-choice]') || {}).textContent || '',
      rows: [...t.querySelectorAll('tr[data-node]')].map((tr) => ({
        id: Number(tr.dataset.node), chosen: tr.classList.contains('chosen'), skipped: tr.classList.contains('skipped'),
        cells: [...tr.cells].map((c) => c.textContent.replace('▶ ', '')),
      })),
    };
  });
}
// "1.7125" -> [17125, 4]: the figure as an integer and its number of decimals.
const digitsOf = (s) => { const m = /^(-?)(\d+)\.(\d+)$/.exec(s); assert.ok(m, `a decimal figure: "${s}"`); return [Number(m[1] + m[2] + m[3]), m[3].length]; };

function checkTable(shown, level, where) {
  const live = shown.rows.filter((r) => !r.skipped && r.cells[2] !== '—');
  let decimals = null;
  for (const r of live) {
    const [v, dv] = digitsOf(r.cells[2]), [e, de] = digitsOf(r.cells[3]), [u, du] = digitsOf(r.cells[4]);
    assert.ok(dv === de && de === du, `${where}: node ${r.id}'s figures share their decimals (${r.cells.join(' | ')})`);
    decimals ??= du;
    assert.equal(du, decimals, `${where}: one number of decimals per table`);
    assert.equal(v + e, u, `${where}: node ${r.id}: ${r.cells[2]} + ${r.cells[3]} must read ${r.cells[4]}`);
    const t = level.rows.find((x) => x.id === r.id);
    assert.ok(Math.abs(e - t.explore * 10 ** de) <= 1 + 1e-6, `${where}: node ${r.id}'s exploration term ${r.cells[3]} is ${t.explore} to one unit of its last decimal`);
    assert.ok(Math.abs(u - t.ucb * 10 ** du) <= 0.5 + 1e-6 && Math.abs(v - t.mean * 10 ** dv) <= 0.5 + 1e-6, `${where}: node ${r.id}'s value and UCB are rounded`);
  }
  const chosen = shown.rows.find((r) => r.chosen);
  assert.ok(chosen, `${where}: a chosen row`);
  const truth = new Map(level.rows.map((r) => [r.id, r]));
  if (chosen.cells[4] !== '∞') {
    const [cu] = digitsOf(chosen.cells[4]);
    for (const r of live) {
      if (r.chosen) continue;
      const [u] = digitsOf(r.cells[4]);
      if (truth.get(r.id).ucb < truth.get(chosen.id).ucb) assert.ok(u < cu, `${where}: node ${chosen.id}'s shown UCB ${chosen.cells[4]} is visibly larger than node ${r.id}'s ${r.cells[4]}`);
    }
  }
  return decimals;
}

// The caption's "picked node C (depth d) with X by L over node M (Y)" for each level.
function checkCaptionLead(caption, level, k) {
  const re = new RegExp(`picked node ${level.chosen} \\(depth ${k + 1}\\) with (\\S+?)(?:,| by (\\S+) over node (\\d+) \\((\\S+?)\\)|$| \\()`);
  const m = re.exec(caption);
  assert.ok(m, `the caption names level ${k}'s choice, node ${level.chosen} at depth ${k + 1}: ${caption}`);
  if (m[2] !== undefined) {
    const [x] = digitsOf(m[1]), [lead] = digitsOf(m[2]), [y] = digitsOf(m[4]);
    assert.equal(x - y, lead, `the lead ${m[2]} is ${m[1]} − ${m[4]}`);
    assert.ok(lead > 0, `a lead is never "by 0": ${m[0]}`);
  } else {
    const rest = caption.slice(m.index);
    if (/^[^;]*tied with/.test(rest)) return;  // a tie, said as one
  }
}

test('Sliding-MCTS stepped after the root slid: depth below the search root everywhere, figures that add up', async () => {
  // n_samp 200: the sliding root moves every 200 iterations, so after 300 it is below the
  // start (the API's depth, from the start, differs from the depth below the search root)
  // and has had 100 iterations to fill its fan of about 70 (so selection goes through UCB)
  const app = await openApp('map=flat&method=sliding-mcts&seed=1&params=n_samp:200', { viewport: { width: 1280, height: 720 } });
  try {
    const { page } = app;
    for (const n of [100, 200, 300]) {
      await page.click('#step-100');
      await waitState(page, (s, n) => s.status === 'paused' && !s.phasesPending && s.iterations >= n, n, 60000);
    }
    let s = await waitState(page, (s) => s.status === 'paused', null, 1000);
    const runId = s.run.id;
    let checkedLevels = 0, sawDeeperRoot = false, ties = 0;
    for (let round = 0; round < 6; round++) {
      s = await stepOnce(page);
      const sel = s.teach.select;
      if (!sel || !sel.levels.length) continue;
      const cache = new Map();
      const rootInfo = await apiDepth(runId, sel.path[0], cache);
      assert.equal(rootInfo.depth, 0, 'the selection starts at the search root');
      if (rootInfo.apiDepth > 0) sawDeeperRoot = true;
      const caption = await page.textContent('#caption');
      assert.match(caption, new RegExp(`From the search root, node ${sel.path[0]} \\(depth 0; every depth here counts levels below it\\)`));
      // the convention is said once in the caption
      assert.equal((caption.match(/levels below/g) || []).length, 1, `said once: ${caption}`);
      for (let k = 0; k < Math.min(4, sel.levels.length); k++) {
        const L = sel.levels[k];
        const d = await apiDepth(runId, L.chosen, cache);
        assert.equal(d.depth, k + 1, `node ${L.chosen} lies ${k + 1} below the search root by the API's parents`);
        if (k > 0) assert.match(caption, new RegExp(`at node ${L.parent} \\(depth ${k}\\) UCB picked node ${L.chosen} \\(depth ${k + 1}\\)`));
        checkCaptionLead(caption, L, k);
      }
      // the panel, level by level (the user clicks each depth, then comes back to the last)
      const levels = sel.levels.length;
      for (const k of [...Array(levels).keys(), levels - 1]) {
        if (levels > 1) await page.click(`#teach [data-level="${k}"]`);
        const shown = await readSelectTable(page);
        const L = sel.levels[k];
        const pd = await apiDepth(runId, L.parent, cache);
        assert.match(shown.head, new RegExp(`^Select at node ${L.parent} \\(depth ${pd.depth}; depth counts levels below the search root, node ${sel.path[0]}\\)`));
        checkTable(shown, L, `iteration ${s.iterations}, depth ${k}`);
        assert.match(shown.choice, new RegExp(`^Picked node ${L.chosen} \\(depth ${pd.depth + 1}\\) with `));
        if (/tied with/.test(shown.choice)) ties++;
        checkedLevels++;
      }
      // the inspector: a row of the table clicked, then the node expanded (the user changes
      // their mind); each says the depth the API's parent chain gives
      const rowId = (await readSelectTable(page)).rows.find((r) => !r.chosen)?.id ?? sel.levels[levels - 1].chosen;
      for (const id of [rowId, s.teach.backup ? s.teach.backup.node : sel.path[sel.path.length - 1]]) {
        if (await page.locator(`#teach tr[data-node="${id}"]`).count()) await page.click(`#teach tr[data-node="${id}"]`);
        else {
          const box = await page.getByTestId('tree-view').boundingBox();
          const p = await page.evaluate((id) => window.hexplan.treeNode(id), id);
          if (!p) continue;
          await page.mouse.click(box.x + p[0], box.y + p[1]);
        }
        const st = await waitState(page, (s, id) => s.nodeState && s.nodeState.id === id, id, 10000);
        const d = await apiDepth(runId, id, cache);
        const info = await page.getByTestId('node-info').textContent();
        const want = d.depth === 0 ? 'depth 0 (the search root)' : `depth ${d.depth} below the search root (node ${d.root})`;
        assert.ok(info.includes(want), `inspector of node ${id}: "${want}" (API depth from the start: ${st.nodeState.depth}) in ${info}`);
      }
    }
    assert.ok(sawDeeperRoot, 'the search root had moved below the start, so the two depths differ');
    assert.ok(checkedLevels >= 6, `levels checked: ${checkedLevels} (ties ${ties})`);
    await page.getByTestId('cancel-button').click();
    await waitState(page, (s) => s.status === 'cancelled');
  } finally {
    await app.close();
  }
});

test('the issue\'s case: 1.14609 + 0.56642 against 1.71249 is never "1.713 by 0.000"', async () => {
  const app = await openApp('map=flat&method=sliding-mcts&seed=1');
  try {
    const { page } = app;
    const out = await page.evaluate(async () => {
      const cap = await import('/js/caption.js');
      const rows = [
        { id: 26, visits: 7, mean: 1.14609, explore: 0.56642, ucb: 1.14609 + 0.56642, chosen: true, skipped: false },
        { id: 50, visits: 9, mean: 1.2, explore: 0.51249, ucb: 1.2 + 0.51249, chosen: false, skipped: false },
        { id: 51, visits: 9, mean: 1.2, explore: 0.51, ucb: 1.71, chosen: false, skipped: true },
      ];
      const L = { parent: 3, chosen: 26, rows, skipped: 1, digits: cap.ucbDigits(rows) };
      const tie = rows.map((r) => ({ ...r, ucb: r.id === 50 ? rows[0].ucb : r.ucb, mean: r.id === 50 ? rows[0].mean : r.mean, explore: r.id === 50 ? rows[0].explore : r.explore }));
      return { digits: L.digits, words: cap.choiceWords(L), row: cap.rowFigures(rows[0], L.digits), old: cap.rowFigures(rows[0], 3), tie: cap.choiceWords({ ...L, rows: tie, digits: cap.ucbDigits(tie) }) };
    });
    // a lead of 0.00002 needs five decimals to show
    assert.equal(out.digits, 5);
    assert.equal(out.words, '1.71251 by 0.00002 over node 50 (1.71249)');
    assert.deepEqual(out.row, { mean: '1.14609', explore: '0.56642', ucb: '1.71251' });
    // at three decimals the row still adds up: 1.146 + 0.567 = 1.713
    assert.deepEqual(out.old, { mean: '1.146', explore: '0.567', ucb: '1.713' });
    assert.match(out.tie, /^1\.713, tied with node 50 \(1\.713\), the tie broken by the order the children were added: the first of equals wins$/);
  } finally {
    await app.close();
  }
});

// The server's picture of the gait chart (GET image.png?view=gait, what `hexplan render`
// draws) against the page's chart, column by column: each cell's colour is the page's
// (support yellow, swing black, broken red, held up grey).
const PAGE = { support: [242, 194, 0], broken_support: [242, 194, 0], swing: [27, 27, 27], broken: [211, 47, 47], held: [158, 158, 158] };
const SERVER = { support: [245, 200, 0], swing: [20, 20, 20], broken: [214, 39, 40], held: [158, 158, 158] };
const serverKind = { support: 'support', broken_support: 'support', swing: 'swing', broken: 'broken', held: 'held' };

test('the exported gait chart paints a leg held up for want of a foothold grey and a broken one red, as the page does', async () => {
  // hole with L5 broken: L5 red from the start, and healthy legs held up over the hole
  const app = await openApp('map=hole&method=sliding-mcts&seed=1&broken=5', { viewport: { width: 1280, height: 720 } });
  try {
    const { page } = app;
    await page.getByTestId('run-button').click();
    const s = await waitState(page, (s) => s.status === 'finished' && s.playback.steps > 0, null, 120000);
    const rows = s.gait;  // rows[leg][k-1]
    const n = s.gaitColumns;
    const kinds = new Set(rows.flat());
    assert.ok(kinds.has('held') && kinds.has('broken'), `the plan has held and broken cells: ${[...kinds]}`);
    // the page's own chart: held grey, broken red
    const pageColour = await page.evaluate(([k, leg]) => {
      const cv = document.querySelector('.gait-wrap canvas');
      const [x, y] = window.hexplan.gaitCell(k, leg);
      const d = cv.getContext('2d').getImageData(Math.round(x * devicePixelRatio), Math.round(y * devicePixelRatio), 1, 1).data;
      return [d[0], d[1], d[2]];
    }, (() => { for (let k = 0; k < n; k++) for (let l = 0; l < 6; l++) if (rows[l][k] === 'held') return [k + 1, l + 1]; return [1, 1]; })());
    assert.deepEqual(pageColour, PAGE.held, 'the page draws a held-up leg grey');
    // the server's picture, decoded in the page: per pixel column, the runs of chart colours
    const cols = await page.evaluate(async ([id, SERVER]) => {
      const res = await fetch(`/api/runs/${id}/image.png?view=gait&w=1600&h=420`);
      const bmp = await createImageBitmap(await res.blob());
      const cv = new OffscreenCanvas(bmp.width, bmp.height);
      const ctx = cv.getContext('2d');
      ctx.drawImage(bmp, 0, 0);
      const px = ctx.getImageData(0, 0, bmp.width, bmp.height).data;
      const kindAt = (x, y) => {
        const i = (y * bmp.width + x) * 4;
        for (const [k, c] of Object.entries(SERVER)) if (Math.abs(px[i] - c[0]) <= 6 && Math.abs(px[i + 1] - c[1]) <= 6 && Math.abs(px[i + 2] - c[2]) <= 6) return k;
        return null;
      };
      // a column of cells: six runs of chart colours from top to bottom, each at least 20 px
      // tall (a cell is (420 px less the title and axis) / 6; the legend's boxes are smaller)
      const seq = [];
      for (let x = 0; x < bmp.width; x++) {
        const runs = [];
        let cur = null, len = 0;
        for (let y = 0; y <= bmp.height; y++) {
          const k = y < bmp.height ? kindAt(x, y) : null;
          if (k === cur) { len++; continue; }
          if (cur && len >= 20) runs.push(cur);
          cur = k; len = 1;
        }
        seq.push(runs.length === 6 ? runs.join(',') : null);
      }
      // consecutive pixel columns with six runs make one cell column (white gaps between)
      const out = [];
      for (let x = 0; x < seq.length; x++) if (seq[x] && (x === 0 || !seq[x - 1])) out.push(seq[x + 2] || seq[x]);
      return out;
    }, [s.run.id, SERVER]);
    assert.equal(cols.length, n, `the picture has one column per transition (${n})`);
    for (let k = 0; k < n; k++) {
      const want = rows.map((r) => serverKind[r[k]]).join(',');
      assert.equal(cols[k], want, `transition ${k + 1}: the picture's cells L1..L6`);
    }
  } finally {
    await app.close();
  }
});

// Item 8. Fast-MCTS: each Step 1's caption tells that iteration only; the map highlights the
// rollout the caption and the table name (the farthest, the first of equals); a search that
// ends in one iteration says so and offers a case with backtracking, and Back returns.
test('Fast-MCTS stepped: a caption per iteration, the farthest rollout highlighted, a teaching case offered', async () => {
  const app = await openApp('map=hole&method=fast-mcts-random&seed=1', { viewport: { width: 1280, height: 720 } });
  try {
    const { page } = app;
    let s = await stepOnce(page);
    s = await waitState(page, (s) => s.teach && s.teach.fast && s.teach.fast.phase === 'done', null, 30000);
    // hole: the first rollout reaches the goal, so there is nothing to step through
    const hint = page.locator('#teach [data-one-iteration]');
    assert.equal(await hint.count(), 1, 'a one-iteration search says so');
    assert.match(await hint.textContent(), /reached the goal in this one iteration/);
    await page.click('#teach [data-teach-case]');
    s = await waitState(page, (s) => s.map.name === 'flat' && s.broken.join() === '3,6' && s.method === 'fast-mcts-random' && !s.run, null, 20000);
    let prev = null;
    for (let it = 1; it <= 4; it++) {
      s = await stepOnce(page);
      s = await waitState(page, (s) => s.teach && s.teach.fast && s.teach.fast.phase === 'done' && !s.phasesPending, null, 30000);
      const f = s.teach.fast;
      const caption = s.caption;
      // the caption starts with this iteration's expand and never repeats an earlier one
      assert.match(caption, new RegExp(`^Expand\\. Node ${f.node} \\(depth \\d+\\)`), `iteration ${it}: ${caption.slice(0, 120)}`);
      if (prev !== null && prev !== f.node) assert.ok(!caption.includes(`Node ${prev} (`), `iteration ${it}: no words left from the last iteration`);
      assert.ok(caption.length < 700, `iteration ${it}: the caption tells one iteration (${caption.length} characters)`);
      prev = f.node;
      // the farthest rolled-out child, the first of equals: the table's marked row, the
      // caption's "farthest" and the map's highlighted rollout are the same node
      const rolled = f.children.filter((c) => c.rolled);
      if (!rolled.length) continue;
      let far = null;
      for (const c of rolled) if (far === null || c.reach > far.reach) far = c;
      assert.deepEqual(s.rollout && { node: s.rollout.node, advance: s.rollout.advance }, { node: far.id, advance: far.reach }, `iteration ${it}: the highlighted rollout`);
      if (rolled.length > 1) assert.match(caption, new RegExp(`the farthest \\(from node ${far.id}, highlighted on the map\\) reached ${far.reach.toFixed(3)} m`));
      const marked = await page.locator('#teach .fast-table tr.chosen').getAttribute('data-node');
      let chosen = null;
      for (const c of f.children) if (chosen === null || c.reach > chosen.reach) chosen = c;
      assert.equal(Number(marked), chosen.id);
    }
    // Back, and Back again: the page before the stepped run, then the hole page the link
    // was followed from (the link was a step of the user's history, never leaving the app)
    let back = 0;
    for (; back < 3; back++) {
      await page.goBack();
      await page.waitForTimeout(500);
      const st = await waitState(page, (s) => s.ready && !s.run || s.map.name === 'hole', null, 20000);
      if (st.map.name === 'hole') break;
      assert.equal(st.map.name, 'flat');
    }
    assert.ok(back < 3, 'Back returns to the hole page');
    await waitState(page, (s) => s.map.name === 'hole' && s.broken.length === 0 && s.method === 'fast-mcts-random', null, 20000);
  } finally {
    await app.close();
  }
});

// Item 9. A click on the tree opens the node inspector in view, at 1600x1000 (the panel
// under the tree scrolls) and in a narrow window (the page scrolls).
async function inspectorInView(page) {
  return page.evaluate(() => {
    const el = document.querySelector('#node-info');
    const r = el.getBoundingClientRect();
    const box = el.closest('.explain').getBoundingClientRect();
    const cx = r.left + Math.min(r.width, 200) / 2, cy = r.top + Math.min(r.height, 40) / 2;
    const hit = document.elementFromPoint(cx, cy);
    return {
      top: r.top, bottom: r.bottom, boxTop: box.top, boxBottom: box.bottom, vh: innerHeight,
      ok: r.top >= box.top - 0.5 && r.top + Math.min(r.height, 40) <= box.bottom + 0.5 && r.top >= 0 && r.top + Math.min(r.height, 40) <= innerHeight && !!hit && (hit === el || el.contains(hit)),
    };
  });
}
for (const viewport of [{ width: 1600, height: 1000 }, { width: 800, height: 900 }]) {
  test(`the node inspector opens in view at ${viewport.width}x${viewport.height}`, async () => {
    const app = await openApp('map=flat&method=sliding-mcts&seed=1&params=n_samp:200', { viewport });
    try {
      const { page } = app;
      for (const n of [100, 200, 300]) {
        await page.click('#step-100');
        await waitState(page, (s, n) => s.status === 'paused' && !s.phasesPending && s.iterations >= n, n, 60000);
      }
      let s = await stepOnce(page);
      // the panel under the tree holds the UCB table and the caption above the inspector
      const ids = [s.teach.backup ? s.teach.backup.node : s.teach.select.path.at(-1), s.teach.select.path[0]];
      for (const id of ids) {
        await page.getByTestId('tree-view').scrollIntoViewIfNeeded();
        const box = await page.getByTestId('tree-view').boundingBox();
        const p = await page.evaluate((id) => window.hexplan.treeNode(id), id);
        assert.ok(p, `node ${id} is drawn`);
        await page.mouse.click(box.x + p[0], box.y + p[1]);
        s = await waitState(page, (s, id) => s.nodeState && s.nodeState.id === id, id, 10000);
        await page.waitForTimeout(100);
        const v = await inspectorInView(page);
        assert.ok(v.ok, `node ${id}: the inspector at y ${v.top}..${v.bottom}, its panel ${v.boxTop}..${v.boxBottom}, window ${v.vh}`);
        assert.match(await page.getByTestId('node-info').textContent(), new RegExp(`^node ${id} `));
      }
    } finally {
      await app.close();
    }
  });
}

// Item 10. The glossary opens from where a term appears, at its entry, and from `?`.
test('the glossary: from J in the UCB panel, from the gait legend, from the caption, and from ?', async () => {
  const app = await openApp('map=flat&method=sliding-mcts&seed=1&params=n_samp:40', { viewport: { width: 1280, height: 720 } });
  try {
    const { page } = app;
    await page.click('#step-10');
    await waitState(page, (s) => s.status === 'paused' && !s.phasesPending && s.iterations >= 10, null, 60000);
    await stepOnce(page);
    const entry = async (key) => page.evaluate((key) => {
      const dlg = document.querySelector('#glossary-dialog');
      const dt = document.getElementById(`gl-${key}`);
      const r = dt.getBoundingClientRect(), d = dlg.querySelector('dl').getBoundingClientRect();
      return { open: dlg.open, current: dt.classList.contains('current'), visible: r.top >= d.top - 0.5 && r.bottom <= d.bottom + 0.5, text: dt.textContent + ' ' + dt.nextElementSibling.textContent };
    }, key);
    await page.click('#teach [data-term=j]');
    let e = await entry('j');
    assert.ok(e.open && e.current && e.visible, `J's entry shown: ${JSON.stringify(e)}`);
    for (const t of ['J_SimStepL', 'J_StepExp', 'J_marginExp', 'J_disToPar']) assert.ok(e.text.includes(t), t);
    await page.keyboard.press('Escape');
    // the user goes on: the held-up entry from the gait chart's legend
    await page.click('.gait-legend [data-term=held]');
    e = await entry('held');
    assert.ok(e.open && e.current && e.visible && /no foothold|foothold/.test(e.text) && /Grey/i.test(e.text), JSON.stringify(e));
    assert.equal(await page.locator('#glossary-dialog .current').count(), 2, 'only the held-up entry is marked (term and text)');
    await page.keyboard.press('Escape');
    // a support string from the caption
    const sup = page.locator('#caption [data-term=support]').first();
    if (await sup.count()) {
      await sup.click();
      e = await entry('support');
      assert.ok(e.open && e.current && /110111/.test(e.text), JSON.stringify(e));
      await page.keyboard.press('Escape');
    }
    // ? lists the shortcuts and leads to the glossary
    await page.keyboard.press('?');
    assert.ok(await page.locator('#help-dialog').evaluate((d) => d.open));
    await page.click('#help-glossary');
    assert.ok(await page.locator('#glossary-dialog').evaluate((d) => d.open));
    assert.ok(!(await page.locator('#help-dialog').evaluate((d) => d.open)), 'the help dialog gave way');
    for (const key of ['sm', 'km', 'ms', 'j', 'support', 'held', 'broken', 'depth', 'ucb']) assert.equal(await page.locator(`#gl-${key}`).count(), 1, key);
    await page.keyboard.press('Escape');
    await page.getByTestId('cancel-button').click();
    await waitState(page, (s) => s.status === 'cancelled');
  } finally {
    await app.close();
  }
});

// Item 11. Layout: what is drawn stays clear of what is drawn over it, and nothing is cut.
const inside = (p, b) => p[0] >= b.x && p[0] <= b.x + b.w && p[1] >= b.y && p[1] <= b.y + b.h;
const meets = (a, b) => !(a.x + a.w <= b.x || b.x + b.w <= a.x || a.y + a.h <= b.y || b.y + b.h <= a.y);

test('the tree: no node or label under the statistics, the value legend or the scope menu', async () => {
  const app = await openApp('map=flat&method=sliding-mcts&seed=1', { viewport: { width: 1280, height: 720 } });
  try {
    const { page } = app;
    for (const n of [100, 200]) {
      await page.click('#step-100');
      await waitState(page, (s, n) => s.status === 'paused' && !s.phasesPending && s.iterations >= n, n, 60000);
    }
    const s = await stepOnce(page);
    await page.waitForTimeout(300);
    const got = await page.evaluate((max) => {
      const cv = document.querySelector('[data-testid=tree-view]').getBoundingClientRect();
      const boxes = [...document.querySelectorAll('.tree-wrap .tree-stats, .tree-wrap .tree-legend, .tree-wrap .tree-overlay')]
        .map((el) => el.getBoundingClientRect()).filter((r) => r.width && r.height)
        .map((r) => ({ x: r.left - cv.left, y: r.top - cv.top, w: r.width, h: r.height }));
      const nodes = [];
      for (let id = 0; id <= max; id++) { const p = window.hexplan.treeNode(id); if (p) nodes.push({ id, p }); }
      return { boxes, nodes, labels: window.hexplan.treeLabels() };
    }, s.tree.nodes + 10);
    assert.equal(got.boxes.length, 3, 'statistics, legend and menu');
    assert.ok(got.nodes.length > 50, `nodes drawn: ${got.nodes.length}`);
    for (const n of got.nodes) for (const b of got.boxes) assert.ok(!inside(n.p, b), `node ${n.id} at ${n.p} lies under ${JSON.stringify(b)}`);
    assert.ok(got.labels.length >= 1, 'labels drawn');
    for (const l of got.labels) for (const b of got.boxes) assert.ok(!meets(l, b), `label "${l.text}" meets ${JSON.stringify(b)}`);
    await page.getByTestId('cancel-button').click();
    await waitState(page, (s) => s.status === 'cancelled');
  } finally {
    await app.close();
  }
});

test('the run box, the map menu and the top bar: a long run title, a 64-character map name, a phone', async () => {
  const name = 'a'.repeat(30) + '-teaching-layout-' + 'b'.repeat(17);
  assert.equal(name.length, 64);
  const app = await openApp('map=flat&method=fast-mcts-random&seed=1&broken=3,6', { viewport: { width: 1280, height: 720 } });
  try {
    const { page } = app;
    // a step-mode run: its title "Run <id> · fast-mcts-random · step mode" wraps
    await stepOnce(page);
    const bar = await page.evaluate(() => {
      const box = document.querySelector('#result-panel'), p = document.querySelector('#progress');
      const cs = getComputedStyle(box);
      const h2 = box.querySelector('h2').getBoundingClientRect(), hint = box.querySelector('h2 .hint').getBoundingClientRect();
      return { bar: p.getBoundingClientRect().width, inner: box.clientWidth - parseFloat(cs.paddingLeft) - parseFloat(cs.paddingRight), wrapped: hint.top > h2.top + 4 || hint.height > 20 };
    });
    assert.ok(bar.wrapped, 'the title wraps (the case of the finding)');
    assert.ok(Math.abs(bar.bar - bar.inner) <= 1, `the progress bar spans the run box: ${bar.bar} of ${bar.inner} px`);
    await page.getByTestId('cancel-button').click();
    await waitState(page, (s) => s.status === 'cancelled');
    // save the map under the longest name allowed, and it stays selected
    await page.fill('[data-testid=map-name-input]', name);
    await page.click('[data-testid=save-map-button]');
    await waitState(page, (s, name) => s.map.name === name, name, 20000);
    const top = await page.evaluate(() => {
      const r = (sel) => document.querySelector(sel).getBoundingClientRect();
      return { select: r('#map-select').width, bar: r('.topbar').height, right: ['#pause', '#cancel', '#help-button', '#status'].map((s) => r(s).right) };
    });
    assert.ok(top.select <= 200.5, `the map menu is ${top.select} px wide`);
    assert.ok(top.bar <= 40.5, `the top bar stays one line: ${top.bar} px`);
    for (const x of top.right) assert.ok(x <= 1280, `a top-bar control ends at ${x} px, past the window`);
    // the same page on a phone: a compact top bar, and a run's metrics within a screen of Run
    await page.setViewportSize({ width: 390, height: 844 });
    await page.selectOption('#map-select', 'flat');
    await waitState(page, (s) => s.map.name === 'flat', null, 20000);
    await page.selectOption('[data-testid=method-select]', 'tripod');
    // mend L3 and L6 (keys 3 and 6) for the tripod gait
    await page.evaluate(() => document.activeElement && document.activeElement.blur());
    await page.keyboard.press('3');
    await page.keyboard.press('6');
    await waitState(page, (s) => s.broken.length === 0, null, 5000);
    await page.getByTestId('run-button').click();
    await waitState(page, (s) => s.status === 'finished' && s.playback.steps > 0, null, 60000);
    const phone = await page.evaluate(() => {
      const y = (sel) => document.querySelector(sel).getBoundingClientRect().top + scrollY;
      return { bar: document.querySelector('.topbar').getBoundingClientRect().height, run: y('#run'), metrics: y('#metrics'), width: document.documentElement.scrollWidth };
    });
    assert.ok(phone.bar <= 100, `the phone's top bar is ${phone.bar} px tall`);
    assert.ok(phone.metrics - phone.run <= 844, `the metrics are ${phone.metrics - phone.run} px below Run`);
    assert.ok(phone.width <= 390, `nothing wider than the phone: ${phone.width} px`);
  } finally {
    await app.close();
  }
});

test('compare at 1600x1000: every column of seven methods fits the panel', async () => {
  const app = await openApp('map=flat&method=tripod&seed=1', { viewport: { width: 1600, height: 1000 } });
  try {
    const { page } = app;
    await page.click('.tabs button[data-tab=compare]');
    for (const box of await page.locator('#compare-methods input').all()) if (!(await box.isChecked())) await box.click();
    const n = await page.locator('#compare-methods input').count();
    await page.click('#compare-run');
    await waitState(page, (s, n) => s.compare.length === n && s.compare.every((c) => c.advance !== null), n, 240000);
    const fit = await page.evaluate(() => {
      const t = document.querySelector('table.compare');
      const wrap = t.closest('.compare-table-wrap') || t.parentElement;
      const panel = document.querySelector('.side.right').getBoundingClientRect();
      const last = [...t.querySelectorAll('tr:first-child th')].at(-1).getBoundingClientRect();
      return { scroll: wrap.scrollWidth, client: wrap.clientWidth, lastRight: last.right, panelRight: panel.right, text: [...t.querySelectorAll('tr:first-child th')].at(-1).textContent };
    });
    assert.equal(fit.text, 'nodes');
    assert.ok(fit.scroll <= fit.client, `the table is ${fit.scroll} px in a ${fit.client} px panel`);
    assert.ok(fit.lastRight <= fit.panelRight && fit.lastRight <= 1600, `"nodes" ends at ${fit.lastRight} px`);
  } finally {
    await app.close();
  }
});
