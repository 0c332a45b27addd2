// Playback of a plan: time t runs from 0 (states[0]) to N (states[N]); transition j plays
// for t in [j-1, j]. The body follows a quintic in time with zero velocity and acceleration
// at both ends of each transition (docs/model.md §11); support feet stay put; a swing foot lifts
// to the clearance height, travels and lands (height 16 c s^2 (1-s)^2 along the same
// quintic, so it too starts and stops at rest); a fault leg floats with the body, held up.
import { quintic } from './geom.js';

export function poseAt(states, robot, t, broken) {
  const N = states.length - 1;
  const clear = robot.swing_clearance;
  if (N <= 0 || t <= 0) return restPose(states[0], states[1] || null, clear, broken);
  if (t >= N) return restPose(states[N], null, clear, broken);
  const j = Math.floor(t) + 1, u = t - (j - 1);
  if (u < 1e-9) return restPose(states[j - 1], states[j], clear, broken);
  const a = states[j - 1], b = states[j];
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
    feet.push(lerp(a.feet[i], b.feet[i]));
    const z0 = a.contact[i] ? 0 : clear;
    const z1 = b.contact[i] ? 0 : clear;
    let z = z0 + (z1 - z0) * s;
    if (z0 === 0 && z1 === 0) z = 16 * clear * s * s * (1 - s) * (1 - s);
    else if (z0 === 0 && z1 > 0) z = clear * quintic(Math.min(1, 2 * u)); // lifts and stays up
    lift.push(z); contact.push(false); fault.push(!!isFault);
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
