/** The camera watch (stopped, frozen, black, muted; back after fresh frames), the sound watch and the pose watch. */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { CameraWatch, digestOf, isBlack, STILL_MS, FRESH_FRAMES } from '../js/camera-watch.js';
import { AudioWatch, PAUSE_GRACE_MS } from '../js/audio-watch.js';
import { PoseWatch, NO_POSE_GRACE_MS } from '../js/pose-watch.js';
import { TonePlayer } from '../js/tones.js';

/** An RGBA frame of `n` samples: a grey level plus per-sample noise from `seed` (0: none). */
function frame(level, seed, n = 1200) {
  const rgba = new Uint8ClampedArray(n * 4);
  let s = seed;
  for (let i = 0; i < rgba.length; i += 4) {
    s = (s * 1103515245 + 12345) >>> 0;
    const noise = seed ? (s >>> 29) - 3 : 0;
    rgba[i] = rgba[i + 1] = rgba[i + 2] = level + noise;
    rgba[i + 3] = 255;
  }
  return rgba;
}

/** Grabs every `stepMs` from `fromMs` to `toMs`, `frameAt(t)` each time; returns the reasons seen. */
function run(watch, fromMs, toMs, frameAt, stepMs = 66) {
  const seen = [];
  for (let t = fromMs; t < toMs; t += stepMs) {
    const rgba = frameAt(t);
    if (rgba) watch.frame(digestOf(rgba), t);
    else watch.noFrame();
    seen.push({ t, reason: watch.lost(t) });
  }
  return seen;
}

test('digest: noise changes the hash, a still frame keeps it; black is black', () => {
  assert.notEqual(digestOf(frame(120, 1)).hash, digestOf(frame(120, 2)).hash);
  assert.equal(digestOf(frame(120, 5)).hash, digestOf(frame(120, 5)).hash);
  assert.equal(isBlack(digestOf(frame(0, 0))), true);
  assert.equal(isBlack(digestOf(frame(3, 9))), true, 'a covered lens: noise near black');
  assert.equal(isBlack(digestOf(frame(30, 9))), false, 'a dark room is not black');
});

test('a live camera (noise in every frame) never counts as stopped, even grabbed slowly', () => {
  const w = new CameraWatch();
  w.begin(0);
  assert.ok(run(w, 0, 10000, (t) => frame(100, t + 1)).every((s) => s.reason === null));
  const slow = new CameraWatch();
  slow.begin(0);
  assert.ok(run(slow, 0, 20000, (t) => frame(100, t + 1), 1500).every((s) => s.reason === null), 'a grab every 1.5 s');
});

test('frozen frames count as stopped after a second; fresh ones bring it back after a few', () => {
  const w = new CameraWatch();
  w.begin(0);
  run(w, 0, 2000, (t) => frame(100, t + 1));
  const frozen = run(w, 2000, 5000, () => frame(100, 77));
  const first = frozen.find((s) => s.reason);
  assert.equal(first.reason, 'frozen');
  assert.ok(first.t - 2000 >= STILL_MS && first.t - 2000 <= STILL_MS + 140, `after ${first.t - 2000} ms`);
  const back = run(w, 5000, 6000, (t) => frame(100, t + 1));
  assert.equal(back[FRESH_FRAMES - 2].reason, 'frozen', 'not back after fewer fresh frames');
  assert.equal(back[FRESH_FRAMES - 1].reason, null);
});

test('no frame at all for a second counts as stopped; black frames too; a muted or ended track at once', () => {
  const none = new CameraWatch();
  none.begin(0);
  assert.equal(run(none, 0, 1200, () => null).at(-1).reason, 'frozen');
  const black = new CameraWatch();
  black.begin(0);
  run(black, 0, 1000, (t) => frame(100, t + 1));
  assert.equal(run(black, 1000, 2200, (t) => frame(2, t + 1)).at(-1).reason, 'black', 'noisy black is still black');
  const track = new CameraWatch();
  track.begin(0);
  run(track, 0, 500, (t) => frame(100, t + 1));
  track.trackState('muted');
  assert.equal(track.lost(510), 'muted');
  track.trackState('live');
  assert.equal(run(track, 520, 800, (t) => frame(100, t + 1)).at(-1).reason, null, 'unmuted, and fresh frames');
  track.trackState('ended');
  assert.equal(track.lost(900), 'ended');
  assert.equal(track.frame(digestOf(frame(100, 3)), 950), false, 'frames of an ended track are not fresh');
});

test('sound watch: a pause told once when the pulses are all there is, after a grace; back told once', () => {
  const w = new AudioWatch();
  assert.equal(w.check('running', true, 0), null);
  assert.equal(w.check('suspended', true, 100), null, 'within the grace');
  assert.equal(w.check('suspended', true, 100 + PAUSE_GRACE_MS), 'paused');
  assert.equal(w.check('interrupted', true, 2000), null, 'once');
  assert.equal(w.check('running', true, 3000), 'back');
  assert.equal(w.check('running', true, 3100), null);
  const spoken = new AudioWatch();
  assert.equal(spoken.check('suspended', false, 0), null);
  assert.equal(spoken.check('suspended', false, 5000), null, 'warnings are spoken: not worth a word');
  assert.equal(spoken.check('none', true, 9000), null, 'no WebAudio at all is not a pause');
});

test('tone player: its state follows the context, and resume() asks a paused one to run', () => {
  const contexts = [];
  class FakeContext extends EventTarget {
    constructor() {
      super();
      this.state = 'running';
      this.resumed = 0;
      contexts.push(this);
    }
    resume() {
      this.resumed += 1;
      this.state = 'running';
      this.dispatchEvent(new Event('statechange'));
      return Promise.resolve();
    }
  }
  const states = [];
  const player = new TonePlayer({ AudioContext: FakeContext, vibrate: null, onState: (s) => states.push(s) });
  assert.equal(player.state, 'none');
  player.unlock();
  const [context] = contexts;
  assert.equal(player.state, 'running');
  context.state = 'interrupted';
  context.dispatchEvent(new Event('statechange'));
  assert.equal(player.state, 'interrupted');
  player.resume();
  assert.equal(context.resumed, 1);
  assert.deepEqual(states, ['interrupted', 'running']);
  player.resume();
  assert.equal(context.resumed, 1, 'a running context is left alone');
});

test('pose watch: no pose is told once after the grace, and its return once; a refusal told already is not told again, the pose coming after all is', () => {
  const watch = new PoseWatch();
  assert.equal(watch.report('ok', 0), null, 'a pose from the start: nothing to say');
  assert.equal(watch.report('no_pose', 100), null);
  assert.equal(watch.report('no_pose', 100 + NO_POSE_GRACE_MS), null, 'within the grace');
  assert.equal(watch.report('no_pose', 101 + NO_POSE_GRACE_MS), 'lost');
  assert.equal(watch.report('no_pose', 5000), null, 'told once');
  assert.equal(watch.report('ok', 5100), 'back');
  assert.equal(watch.report('ok', 5200), null, 'back told once');
  assert.equal(watch.report('no_pose', 5300), null, 'a short gap…');
  assert.equal(watch.report('ok', 5400), null, '…is not worth a word either way');
  const refused = new PoseWatch({ told: true });
  assert.equal(refused.report('no_pose', 0), null);
  assert.equal(refused.report('no_pose', 10 * NO_POSE_GRACE_MS), null, 'the refusal was the word');
  assert.equal(refused.report('ok', 30000), 'back', 'the pose coming after all is told');
  assert.equal(new PoseWatch({ told: true }).report('ok', 0), null, 'a refusal with a pose at once: nothing owed');
});
