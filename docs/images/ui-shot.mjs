// The README's picture of the UI (docs/images/ui.png), taken from the page as a user makes
// it: Sliding-MCTS across `hole` (seed 1, the UI's default extended model) plans to the
// goal; at step 8 the user breaks L5 and replans from there; the continued plan reaches the
// goal and the picture shows its step 24 (the gait chart red for L5 from its lift on).
// Then the same page at 1600x1000, 1280x720, 800x900 and 390x844 (ui-WxH.png beside OUT).
// Run by docs/images/make-images.sh against a `hexplan serve` it starts:
//   HEXPLAN_URL=http://127.0.0.1:PORT node docs/images/ui-shot.mjs OUT.png
// Every wait is bounded; it fails loudly when the page logs an error or a plan differs
// from the story above.
import { openApp, closeBrowser, waitState } from '../../tests/e2e/lib/harness.mjs';

const out = process.argv[2] || 'docs/images/ui.png';
const K = 8, LEG = 5, SHOW = 24;
const app = await openApp(`map=hole&method=sliding-mcts&seed=1&step=${K}`, { viewport: { width: 1440, height: 900 } });
try {
  const { page } = app;
  const first = await waitState(page, (s, k) => s.status === 'finished' && s.run && s.run.result && s.playback.steps > 0 && s.playback.step === k, K, 120000);
  if (!first.run.result.reached_goal) throw new Error(`the healthy run stopped: ${first.run.result.reason}`);
  await page.selectOption('#replan-leg', String(LEG));
  await page.getByTestId('replan').click();
  const s = await waitState(page, (s, id) => s.run && s.run.id !== id && s.status === 'finished' && s.run.result && s.playback.steps > 0, first.run.id, 120000);
  if (!s.run.result.reached_goal) throw new Error(`the continued run stopped: ${s.run.result.reason}`);
  // to step SHOW with the arrow key, as a user steps
  for (let k = s.playback.step; k < SHOW; k++) await page.keyboard.press('ArrowRight');
  await waitState(page, (st, k) => st.playback.step === k && !st.playback.playing, SHOW, 10000);
  await page.mouse.move(0, 0);
  await page.waitForTimeout(300);  // the last frame of the canvases
  await page.screenshot({ path: out });
  // The same page at the four window sizes a user has (docs/images/ui-WxH.png beside OUT):
  // a large and a laptop screen, a narrow window and a phone.
  const dir = out.includes('/') ? out.slice(0, out.lastIndexOf('/') + 1) : '';
  for (const [width, height] of [[1600, 1000], [1280, 720], [800, 900], [390, 844]]) {
    await page.setViewportSize({ width, height });
    await page.waitForTimeout(500);  // the canvases redraw at the new size
    await page.screenshot({ path: `${dir}ui-${width}x${height}.png` });
  }
  const bad = app.unexpected();
  if (bad.length) throw new Error(`the page logged errors:\n${bad.join('\n')}`);
  console.log(`${out}: ${s.run.method}, L${LEG} broken at step ${K}, ${s.committedSteps} steps, shown at step ${SHOW}`);
} finally {
  await app.close();
  await closeBrowser();
}
