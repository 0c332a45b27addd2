// Benchmark (not a test): frame times of the page while a real 100,000-node Sliding-MCTS
// tree streams into the tree view. Run against a server:
//   build/hexplan serve --port 8123 &  HEXPLAN_URL=http://127.0.0.1:8123 node tests/e2e/bench/tree-stream.mjs
// It starts the run from the page (Run), records every requestAnimationFrame interval in the
// page until the tree holds NODES nodes, cancels, and prints the median, 95th and 99th
// percentile and worst frame interval and how many frames took over 50 ms. The frame
// counter is its own, installed with page.evaluate: the shipped page holds no measuring
// code (it reads the node count from the read-only window.hexplan.state).
import { openApp, closeBrowser, waitState } from '../lib/harness.mjs';

const NODES = Number(process.env.NODES || 100000);
const app = await openApp('map=random-300&method=sliding-mcts&seed=1&params=n_samp:20000', { viewport: { width: 1600, height: 1000 } });
const { page } = app;
await page.evaluate(() => {
  window.__frames = [];
  let last = performance.now();
  const tick = (t) => { window.__frames.push(t - last); last = t; if (!window.__stopFrames) requestAnimationFrame(tick); };
  requestAnimationFrame(tick);
});
await page.getByTestId('run-button').click();
const t0 = Date.now();
await waitState(page, (s, n) => s.tree.nodes >= n || s.status === 'finished', NODES, 180000);
const s = await page.evaluate(() => { window.__stopFrames = true; return window.hexplan.state; });
const frames = (await page.evaluate(() => window.__frames)).slice(1).sort((a, b) => a - b);
const q = (p) => frames[Math.min(frames.length - 1, Math.floor(p * frames.length))];
console.log(JSON.stringify({
  nodes: s.tree.nodes, seconds: (Date.now() - t0) / 1000, frames: frames.length,
  medianMs: +q(0.5).toFixed(1), p95Ms: +q(0.95).toFixed(1), p99Ms: +q(0.99).toFixed(1), worstMs: +frames[frames.length - 1].toFixed(1),
  over50ms: frames.filter((f) => f > 50).length,
}));
if (s.status !== 'finished') await page.getByTestId('cancel-button').click();
await app.close();
await closeBrowser();
