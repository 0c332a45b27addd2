// Screenshot comparison against stored baselines (tests/e2e/baselines/NAME.png) with a
// tolerance: pixelmatch counts the pixels whose colour differs beyond `threshold`, and the
// test fails when more than `maxDiffRatio` of all pixels differ. On failure the actual
// image and a diff image go to tests/e2e/artifacts/. A missing baseline fails too.
// UPDATE_BASELINES=1 writes the baselines instead (review them before committing).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { PNG } from 'pngjs';
import pixelmatch from 'pixelmatch';

const HERE = path.dirname(fileURLToPath(import.meta.url));
export const BASELINES = path.join(HERE, '..', 'baselines');
export const ARTIFACTS = path.join(HERE, '..', 'artifacts');

// Elements whose text depends on timing are masked out of every screenshot. Their numbers
// (times, counts) and run ids are also written as one character each while the picture is
// taken, so that a time of "0.0123 s" against "0.012 s" cannot wrap a line and move what
// lies below the mask (their own text is put back right after).
export const VOLATILE = ['#progress-text', '#metrics', '#toast', '#coords', '#run-id'];

async function steadyVolatileText(page) {
  return page.evaluate((selectors) => {
    const saved = [];
    for (const sel of selectors)
      for (const el of document.querySelectorAll(sel)) {
        const walk = document.createTreeWalker(el, NodeFilter.SHOW_TEXT);
        for (let n; (n = walk.nextNode());) {
          saved.push([n, n.nodeValue]);
          n.nodeValue = n.nodeValue.replace(/\b[0-9a-f]*\d[0-9a-f]*\b|\d+(?:[.,]\d+)*/g, '0');
        }
      }
    window.__volatileText = saved;
  }, VOLATILE);
}
async function restoreVolatileText(page) {
  await page.evaluate(() => {
    for (const [n, v] of window.__volatileText || []) n.nodeValue = v;
    window.__volatileText = null;
  });
}

export async function expectScreenshot(page, name, { clip, locator, maxDiffRatio = 0.004, threshold = 0.12 } = {}) {
  const mask = VOLATILE.map((s) => page.locator(s));
  const opts = { animations: 'disabled', caret: 'hide', mask, maskColor: '#ff00ff', scale: 'css' };
  await steadyVolatileText(page);
  let buf;
  try {
    buf = locator ? await locator.screenshot(opts) : await page.screenshot({ ...opts, clip });
  } finally {
    await restoreVolatileText(page);
  }
  fs.mkdirSync(ARTIFACTS, { recursive: true });
  const base = path.join(BASELINES, name + '.png');
  if (process.env.UPDATE_BASELINES === '1') {
    fs.mkdirSync(BASELINES, { recursive: true });
    fs.writeFileSync(base, buf);
    return { updated: true, diff: 0 };
  }
  if (!fs.existsSync(base)) {
    // A missing baseline fails: baselines are written only on purpose (UPDATE_BASELINES=1).
    fs.writeFileSync(path.join(ARTIFACTS, name + '.actual.png'), buf);
    throw new Error(`no baseline ${name}.png in ${BASELINES}; actual image in ${ARTIFACTS} (make baselines on purpose with UPDATE_BASELINES=1, then review them)`);
  }
  const a = PNG.sync.read(buf), b = PNG.sync.read(fs.readFileSync(base));
  if (a.width !== b.width || a.height !== b.height) {
    fs.writeFileSync(path.join(ARTIFACTS, name + '.actual.png'), buf);
    throw new Error(`${name}: size ${a.width}x${a.height} differs from the baseline's ${b.width}x${b.height}; actual image in ${ARTIFACTS}`);
  }
  const diff = new PNG({ width: a.width, height: a.height });
  const n = pixelmatch(a.data, b.data, diff.data, a.width, a.height, { threshold, includeAA: false });
  const ratio = n / (a.width * a.height);
  if (ratio > maxDiffRatio) {
    fs.writeFileSync(path.join(ARTIFACTS, name + '.actual.png'), buf);
    fs.writeFileSync(path.join(ARTIFACTS, name + '.diff.png'), PNG.sync.write(diff));
    fs.copyFileSync(base, path.join(ARTIFACTS, name + '.expected.png'));
    throw new Error(`${name}: ${n} pixels (${(ratio * 100).toFixed(2)}%) differ from the baseline, over ${(maxDiffRatio * 100).toFixed(2)}%; expected/actual/diff images in ${ARTIFACTS}`);
  }
  return { updated: false, diff: ratio };
}
