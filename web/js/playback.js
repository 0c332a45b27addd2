// Playback of a plan: time t runs from 0 (states[0]) to N (states[N]); transition j plays
// for t in [j-1, j]. The body follows a quintic in time with zero velocity and acceleration
// at both ends of each transition (docs/model.md §11); support feet stay put; a swing foot
// (the planner's gait row says "swing") follows the planner's swing profile (docs/api.md
// `swing_profile`: the fraction of the way and the height at each sampled time, read here
// between samples, not recomputed); a leg up at the end (held or broken) lifts to the
// clearance and floats with the body.
import { quintic } from './geom.js';

// The profile's column `key` at time u in [0, 1], linear between its samples.
function sampled(profile, key, u) {
  const ts = profile.t, v = profile[key];
  const n = ts.length - 1;
  const x = Math.max(0, Math.min(1, u)) * n;
  const i = Math.min(n - 1, Math.floor(x));
  return v[i] + (v[i + 1] - v[i]) * (x - i);
}

// motion: {gait: the plan's rows (six phase names per transition), swing: its swing_profile}.
export function poseAt(states, robot, t, broken, motion) {
  const N = states.length - 1;
  const clear = robot.swing_clearance;
  if (N <= 0 || t <= 0) return restPose(states[0], states[1] || null, clear, broken);
  if (t >= N) return restPose(states[N], null, clear, broken);
  const j = Math.floor(t) + 1, u = t - (j - 1);
  if (u < 1e-9) return restPose(states[j - 1], states[j], clear, broken);
  const a = states[j - 1], b = states[j];
  const row = motion && motion.gait && motion.gait[j - 1];
  if (!row || !motion.swing) throw new Error(`playback: no gait row or swing profile for transition ${j}`);
  const s = quintic(u);
  const lerp = (p, q) => [p[0] + (q[0] - p[0]) * s, p[1] + (q[1] - p[1]) * s];
  const body = [a.body[0] + (b.body[0] - a.body[0]) * s, a.body[1] + (b.body[1] - a.body[1]) * s, (a.body[2] || 0) + ((b.body[2] || 0) - (a.body[2] || 0)) * s];
  const feet = [], lift = [], contact = [], fault = [];
  for (let i = 0; i < 6; i++) {
    const sup = b.support && b.support[i];
    if (sup) {
      feet.push(a.feet[i].slice()); lift.push(0); contact.push(true); fault.push(false);
      continue;
    }
    const isFault = broken.has(i + 1) || (b.fault && b.fault[i]);
    if (row[i] === 'swing') {
      const f = sampled(motion.swing, 'along', u);
      feet.push([a.feet[i][0] + (b.feet[i][0] - a.feet[i][0]) * f, a.feet[i][1] + (b.feet[i][1] - a.feet[i][1]) * f]);
      lift.push(sampled(motion.swing, 'height', u));
    } else {
      // up at the end: lifts (when it was down) and stays up at the clearance
      feet.push(lerp(a.feet[i], b.feet[i]));
      lift.push(a.contact[i] ? clear * quintic(Math.min(1, 2 * u)) : clear);
    }
    contact.push(false); fault.push(!!isFault);
  }
  return { body, feet, lift, contact, fault, support: b.support ? b.support.slice() : null, transition: j, u };
}

// A state at rest; its support polygon is that of the transition about to start (or the
// feet on the ground at the end).
function restPose(s, nextState, clear, broken) {
  const support = nextState && nextState.support ? nextState.support.slice() : s.contact.slice();
  return {
    body: s.body.slice(), feet: s.feet.map((f) => f.slice()),
    lift: s.contact.map((c) => (c ? 0 : clear)), contact: s.contact.slice(),
    fault: s.fault.map((f, i) => f || broken.has(i + 1)), support, transition: 0, u: 0,
  };
}

export class Player {
  constructor(onFrame) {
    this.states = null;
    this.t = 0;
    this.speed = 1;   // transitions per second
    this.playing = false;
    this.onFrame = onFrame;
    this.last = 0;
    this.tick = this.tick.bind(this);
  }
  get n() { return this.states ? this.states.length - 1 : 0; }
  load(states) {
    this.states = states;
    this.t = Math.min(this.t, this.n);
    this.onFrame();
  }
  clear() { this.pause(); this.states = null; this.t = 0; this.onFrame(); }
  seek(t) { this.t = Math.max(0, Math.min(this.n, t)); this.onFrame(); }
  play() {
    if (!this.states || this.n === 0) return;
    if (this.t >= this.n) this.t = 0;
    this.playing = true;
    this.last = performance.now();
    requestAnimationFrame(this.tick);
    this.onFrame();
  }
  pause() { if (this.playing) { this.playing = false; this.onFrame(); } }
  toggle() { if (this.playing) this.pause(); else this.play(); }
  tick(now) {
    if (!this.playing) return;
    const dt = Math.min(0.1, (now - this.last) / 1000);
    this.last = now;
    this.t = Math.min(this.n, this.t + dt * this.speed);
    if (this.t >= this.n) this.playing = false;
    this.onFrame();
    if (this.playing) requestAnimationFrame(this.tick);
  }
  // The committed step the time shows: ceil(t) (the transition in progress, or just done).
  get step() { return Math.ceil(this.t - 1e-9); }
}
