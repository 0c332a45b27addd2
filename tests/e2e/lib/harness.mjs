// Shared by the e2e specs: launches Debian's Chromium through playwright-core (no browser
// download), opens the app served by the `hexplan serve` that
// run.sh started (HEXPLAN_URL), and records console errors and page errors so each test can
// assert there were none.
import { chromium } from 'playwright-core';

export const BASE = process.env.HEXPLAN_URL || 'http://127.0.0.1:8123';
export const CHROMIUM = process.env.HEXPLAN_CHROMIUM || '/usr/bin/chromium';
export const VIEWPORT = { width: 1440, height: 900 };
const ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--font-render-hinting=none', '--force-color-profile=srgb', '--hide-scrollbars'];

// One browser per spec file (each file runs in its own process). chromium.launch() starts it
// with a fresh temporary user data dir (removed on close); every test gets its own context
// (fresh storage and cookies).
let browserPromise = null;
export function getBrowser() {
  if (!browserPromise) browserPromise = chromium.launch({ executablePath: CHROMIUM, args: ARGS, headless: true });
  return browserPromise;
}
export async function closeBrowser() {
  if (!browserPromise) return;
  const b = await browserPromise;
  browserPromise = null;
  await b.close();
}

// Opens the app in a new context; returns {context, page, errors, close}. The fixture every
// spec uses: every console error and page error from the moment the page opens is
// recorded, and close() fails the test when there was any (opts.allowErrors: regexes of
// errors the test provokes on purpose, e.g. a 422 it asks for).
export async function openApp(hash = '', opts = {}) {
  const browser = await getBrowser();
  const context = await browser.newContext({
    viewport: opts.viewport || VIEWPORT, deviceScaleFactor: 1, reducedMotion: 'reduce', acceptDownloads: true,
  });
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(`console.error: ${m.text()}`); });
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  page.setDefaultTimeout(30000);
  await page.goto(BASE + '/' + (hash ? '#' + hash : ''));
  await waitReady(page);
  const allowed = opts.allowErrors || [];
  const unexpected = () => errors.filter((e) => !allowed.some((re) => re.test(e)));
  const close = async () => {
    await context.close();
    const bad = unexpected();
    if (bad.length) throw new Error(`the page logged ${bad.length} error(s):\n${bad.join('\n')}`);
  };
  return { context, page, errors, unexpected, close };
}

export async function waitReady(page) {
  await page.waitForFunction(() => window.hexplan && window.hexplan.state.ready, null, { timeout: 20000 });
}
export const state = (page) => page.evaluate(() => window.hexplan.state);
export async function waitState(page, fn, arg, timeout = 60000) {
  await page.waitForFunction(new Function('arg', `const s = window.hexplan.state; return (${fn})(s, arg);`), arg, { timeout, polling: 100 });
  return state(page);
}
// The viewports the session journeys run at.
export const VIEWPORTS = { desktop: { width: 1280, height: 720 }, narrow: { width: 800, height: 900 } };
// Polls fn() until it returns a truthy value, at most `tries` times `ms` apart; throws with
// `what` when it never does (every wait in a test is bounded).
export async function poll(fn, what, { tries = 100, ms = 200 } = {}) {
  for (let k = 0; k < tries; k++) {
    const v = await fn();
    if (v) return v;
    await new Promise((r) => setTimeout(r, ms));
  }
  throw new Error(`timed out after ${(tries * ms) / 1000} s waiting for ${what}`);
}
// Fails when an element is not reachable: it must be visible after scrolling it into view
// and lie inside the viewport's width (nothing drawn off the right edge or under a panel).
export async function assertReachable(page, selector) {
  const loc = page.locator(selector).first();
  await loc.scrollIntoViewIfNeeded();
  const box = await loc.boundingBox();
  if (!box) throw new Error(`${selector} is not visible`);
  const vp = page.viewportSize();
  if (box.x < 0 || box.x + box.width > vp.width + 0.5 || box.y < 0 || box.y + box.height > vp.height + 0.5)
    throw new Error(`${selector} at ${JSON.stringify(box)} lies outside the ${vp.width}x${vp.height} viewport`);
  // and it is the element that gets a click at its centre (not covered by another panel)
  const top = await page.evaluate(([sel, x, y]) => {
    const el = document.elementFromPoint(x, y);
    const target = document.querySelector(sel);
    return !!el && (el === target || target.contains(el));
  }, [selector, box.x + box.width / 2, box.y + box.height / 2]);
  if (!top) throw new Error(`${selector} is covered by another element at its centre`);
}
// A request to the server under test, bounded: it fails after 30 s without an answer.
export async function api(method, route, body) {
  const res = await fetch(BASE + route, {
    method, headers: body ? { 'Content-Type': 'application/json' } : {}, body: body ? JSON.stringify(body) : undefined,
    signal: AbortSignal.timeout(30000),
  });
  const text = await res.text();
  return { status: res.status, body: text ? JSON.parse(text) : null };
}
// Screen point of a world point (metres) on the map canvas.
export async function mapPoint(page, x, y) {
  return page.evaluate(([x, y]) => {
    const v = window.__hexplanApp && document.querySelector('[data-testid=map-canvas]');
    const r = v.getBoundingClientRect();
    const [sx, sy] = window.hexplan.mapToScreen(x, y);
    return [r.left + sx, r.top + sy];
  }, [x, y]);
}
