// The playback panel: play/pause, step, scrub and speed of the plan, the step label, and
// the gait chart's cursor, hover text and clicks.
import { $, fmt, setDisabled } from './ui.js';
import { poseAt } from './playback.js';
import { walkVerdict } from './legpanel.js';
import { legset } from './legsets.js';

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
    const legs = ended && n > 0 ? breakableLegs(ctx.run.plan, Math.round(player.t)) : null;
    setLegMenu(legs);
    setDisabled($('#replan'), !ended || n === 0 || legs.length === 0);
    setDisabled($('#replan-leg'), !ended || n === 0 || legs.length === 0);
    setWarning(ended && n > 0 && legs.length ? Math.round(player.t) : -1);
  }

  // The warning beside the menu, before the user presses replan: the leg the user picked,
  // with the legs already broken at step k, makes a set that cannot walk (docs/model.md
  // §7.4; the server's answer, legsets.js). Only for a leg the user picked in the menu: the
  // leg the menu merely starts on is no choice of theirs, so it warns of nothing (picked
  // is reset when the menu is rebuilt for another run or set of legs). Recomputed only when
  // the run, the step, the set, the pick or bm_min changes, or the server's answer comes
  // (update runs on every frame).
  let picked = false;
  function setWarning(k) {
    const el = $('#replan-warning');
    const leg = Number($('#replan-leg').value);
    const bmMin = ctx.methods.value('bm_min');  // the server's default until the user sets one
    if (bmMin === undefined) return;  // GET /api/params has not answered: no verdict yet
    const broken = picked && k >= 0 && leg >= 1 && leg <= 6 ? brokenAt(ctx.run.plan, k) : null;
    const a = broken ? legset(bmMin, new Set([...broken, leg])) : null;
    const key = broken ? `${ctx.run.run.id}|${k}|${[...broken].sort().join(',')}|${leg}|${bmMin}|${a ? 1 : 0}` : '';
    if (el.dataset.key === key) return;
    el.dataset.key = key;
    const v = walkVerdict(a);
    el.textContent = v ? `Breaking L${leg} at step ${k} leaves ${v.set} broken, which cannot walk: ${v.why}. The robot stops where that leg first has to swing.` : '';
    el.hidden = !v;
    $('#replan-leg').classList.toggle('warn', !!v);
  }

  // The legs broken in state k of a plan: at the start, or by a fault at a step <= k (a leg
  // broken then is broken in state k, docs/model.md §7.3).
  function brokenAt(plan, k) {
    const broken = new Set(plan.broken_legs || []);
    for (const f of plan.faults || []) if (f.step <= k) broken.add(f.leg);
    return broken;
  }

  // The legs the replan menu offers at step k: those still working there (a leg broken at
  // the start or by a fault at a step <= k is broken in state k, docs/model.md §7.3, and
  // the server refuses to break it again). None when breaking one more would leave fewer
  // than three usable legs (the server refuses that too): the menu then says so.
  function breakableLegs(plan, k) {
    const broken = brokenAt(plan, k);
    const working = [1, 2, 3, 4, 5, 6].filter((l) => !broken.has(l));
    return working.length > 3 ? working : [];
  }

  // Rebuilds the menu's options only when the set changes (update runs on every frame); the
  // selected leg stays selected while it is offered, else the first offered one is.
  function setLegMenu(legs) {
    const sel = $('#replan-leg');
    const run = ctx.run.run ? ctx.run.run.id : '';
    const key = `${run}|${legs === null ? 'all' : legs.join(',')}`;
    if (sel.dataset.legs === key) return;
    sel.dataset.legs = key;
    picked = false;  // another run or set of legs: the leg shown is not the user's pick
    const keep = Number(sel.value) || 3;
    const offered = legs === null ? [1, 2, 3, 4, 5, 6] : legs;
    sel.replaceChildren(...offered.map((l) => new Option(`L${l}`, String(l))));
    if (offered.length === 0) {
      sel.append(new Option('no leg left to break', ''));
      sel.title = 'No leg can break here: breaking one more would leave fewer than three working legs, and a hexapod needs three to stand';
    } else {
      sel.title = legs === null ? 'The leg that breaks at the current step' : 'The leg that breaks at the current step (only the legs still working here)';
    }
    sel.value = String(offered.includes(keep) ? keep : offered.length ? offered[0] : '');
  }

  async function replan() {
    app.followLive = false;
    player.pause();
    const k = Math.round(player.t);
    const leg = Number($('#replan-leg').value);
    if (!(leg >= 1 && leg <= 6)) return;  // no leg offered (the button is disabled then)
    player.seek(k);
    await ctx.runs.replanFrom(k, leg);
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
    $('#replan-leg').addEventListener('change', () => { picked = true; update(); });
    $('#speed').addEventListener('change', (e) => { player.speed = Number(e.target.value); });
  }

  return { onFrame, update, step, toggle, bind };
}
