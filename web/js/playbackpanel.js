// The playback panel: play/pause, step, scrub and speed of the plan, the step label, and
// the gait chart's cursor, hover text and clicks.
import { $, fmt } from './ui.js';
import { poseAt } from './playback.js';

export function installPlaybackPanel(ctx) {
  const { app, view, player, gait } = ctx;

  function onFrame() {
    update();
    view.invalidate();
  }

  function update() {
    const slider = $('#playback');
    const n = player.n;
    slider.max = String(n);
    slider.disabled = n === 0;
    if (document.activeElement !== slider || player.playing) slider.value = String(player.t);
    const k = player.step;
    const states = ctx.currentStates();
    const pose = n && states ? poseAt(states, ctx.currentRobot(), player.t, ctx.currentBroken(), ctx.currentMotion()) : null;
    $('#step-label').textContent = n ? `step ${k} / ${n}${pose ? ` · x ${fmt(pose.body[0], 2)} m` : ''}` : 'step 0 / 0';
    $('#play').textContent = player.playing ? '▮▮' : '▶';
    $('#play').disabled = n === 0;
    $('#prev-step').disabled = n === 0;
    $('#next-step').disabled = n === 0;
    gait.setCursor(n ? k : -1);
    // replan from here: an ended run's plan, at a whole step before its end
    const ended = !!(ctx.run.plan && ctx.run.run && !ctx.run.active && !ctx.run.busy);
    $('#replan').disabled = !ended || n === 0;
    $('#replan-leg').disabled = !ended || n === 0;
  }

  async function replan() {
    app.followLive = false;
    player.pause();
    const k = Math.round(player.t);
    player.seek(k);
    await ctx.runs.replanFrom(k, Number($('#replan-leg').value));
  }

  function step(d) {
    app.followLive = false;
    player.pause();
    const k = player.step;
    player.seek(d < 0 ? (Math.abs(player.t - k) > 1e-6 ? Math.floor(player.t) : k - 1) : Math.floor(player.t + 1e-9) + 1);
    ctx.url.save();
  }

  function toggle() { app.followLive = false; player.toggle(); }

  function bind() {
    gait.onPick = (k) => { app.followLive = false; player.pause(); player.seek(k); ctx.url.save(); };
    gait.describe = (k) => {
      const s = ctx.currentStates();
      const st = s && s[k];
      return st ? `step ${fmt(st.step, 3)} m · margin ${fmt(st.margin, 3)} m · body x ${fmt(st.body[0], 2)} m` : '';
    };
    $('#play').addEventListener('click', toggle);
    $('#prev-step').addEventListener('click', () => step(-1));
    $('#next-step').addEventListener('click', () => step(1));
    $('#playback').addEventListener('input', (e) => { app.followLive = false; player.pause(); player.seek(Number(e.target.value)); });
    $('#playback').addEventListener('change', () => ctx.url.save());
    $('#replan').addEventListener('click', replan);
    $('#speed').addEventListener('change', (e) => { player.speed = Number(e.target.value); });
  }

  return { onFrame, update, step, toggle, bind };
}
