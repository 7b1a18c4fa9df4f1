/** The earcon scheduler: pulse rate by distance, the close tone, pan, hold, hush. */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  EarconScheduler, pulseIntervalMs, panOf, pulseFor, CUES,
  SLOWEST_PULSE_MS, FASTEST_PULSE_MS, CLOSE_PULSE_MS, TARGET_HOLD_MS, TARGET_OFF_MARGIN_M, HUSH_MS,
} from '../js/earcons.js';

const DIST = { warnM: 2.5, closeM: 1.0 };
const report = (distance_m, bearing_deg = 0, status = 'ok') => ({ status, obstacles: distance_m === null ? [] : [{ distance_m, bearing_deg }] });

/** Runs the scheduler every 10 ms from `fromMs` to `toMs`, feeding `reportAt(t)` every 100 ms. */
function run(scheduler, fromMs, toMs, reportAt) {
  const played = [];
  for (let t = fromMs; t < toMs; t += 10) {
    if (t % 100 === 0) {
      const r = reportAt(t);
      if (r) scheduler.observe(r, t);
    }
    const sound = scheduler.due(t);
    if (sound) played.push({ t, ...sound });
  }
  return played;
}

test('pulse interval: slowest at the warning distance, faster as it closes, fastest inside close', () => {
  assert.equal(pulseIntervalMs(2.5, DIST), SLOWEST_PULSE_MS);
  assert.equal(pulseIntervalMs(1.0001, DIST), FASTEST_PULSE_MS);
  assert.equal(pulseIntervalMs(1.0, DIST), CLOSE_PULSE_MS);
  assert.equal(pulseIntervalMs(0.3, DIST), CLOSE_PULSE_MS);
  let last = Infinity;
  for (let d = 2.5; d > 1.0; d -= 0.1) {
    const ms = pulseIntervalMs(d, DIST);
    assert.ok(ms <= last, `${d} m: ${ms} ms`);
    last = ms;
  }
  assert.equal(pulseIntervalMs(1.75, DIST), Math.round((SLOWEST_PULSE_MS + FASTEST_PULSE_MS) / 2));
});

test('pan follows the bearing, full at 30°', () => {
  assert.equal(panOf(0), 0);
  assert.equal(panOf(-15), -0.5);
  assert.equal(panOf(45), 1);
  assert.equal(panOf(-90), -1);
});

test('the close tone is a distinct sound', () => {
  const far = pulseFor({ distance_m: 2, bearing_deg: 0 }, DIST);
  const near = pulseFor({ distance_m: 0.8, bearing_deg: 0 }, DIST);
  assert.equal(far.kind, 'pulse');
  assert.equal(near.kind, 'close');
  assert.notEqual(far.notes[0].frequency_hz, near.notes[0].frequency_hz);
  assert.notEqual(far.notes[0].wave, near.notes[0].wave);
  assert.ok(near.vibrate_ms[0] > far.vibrate_ms[0], 'and a longer buzz');
  assert.equal(CUES.failure.kind, 'failure');
  assert.ok(CUES.failure.notes.length >= 2 && CUES.clear.notes.length >= 2);
});

test('an approach: silent beyond the warning distance, then pulses that speed up, then the close tone', () => {
  const s = new EarconScheduler(DIST);
  // 4 m → 0.6 m over 8 s, straight ahead.
  const distanceAt = (t) => 4 - (3.4 * t) / 8000;
  const played = run(s, 0, 8000, (t) => report(distanceAt(t)));
  const first = played[0];
  assert.ok(distanceAt(first.t) <= 2.5, `the first pulse at ${distanceAt(first.t).toFixed(2)} m`);
  // Each pulse comes its own interval after the one before (measured when it is due, so a
  // closer obstacle speeds the pulses up at once), to the 10 ms tick.
  for (let i = 1; i < played.length; i++) {
    const gap = played[i].t - played[i - 1].t;
    assert.ok(gap >= played[i].interval_ms && gap < played[i].interval_ms + 20, `gap ${gap} ms vs interval ${played[i].interval_ms} ms`);
  }
  const pulses = played.filter((p) => p.kind === 'pulse');
  for (let i = 1; i < pulses.length; i++) assert.ok(pulses[i].interval_ms <= pulses[i - 1].interval_ms, 'never slower while closing');
  assert.ok(pulses[0].interval_ms > 800 && pulses.at(-1).interval_ms < 350, `${pulses[0].interval_ms} → ${pulses.at(-1).interval_ms} ms`);
  const closes = played.filter((p) => p.kind === 'close');
  assert.ok(closes.length > 5, 'the close tone repeats inside the close distance');
  assert.ok(closes.every((p) => p.distance_m <= 1.0 && p.interval_ms === CLOSE_PULSE_MS));
  assert.ok(played.every((p) => p.pan === 0));
});

test('pulses pan toward the side; they stop when the obstacle is lost, has no pose, or leaves', () => {
  const s = new EarconScheduler(DIST);
  s.observe(report(2, -20), 0);
  assert.equal(s.due(0).pan, -20 / 30);
  // Not seen again: pulses stop after the hold.
  assert.equal(run(s, 10, 2000, () => null).filter((p) => p.t > TARGET_HOLD_MS).length, 0);
  s.observe(report(2, 0), 3000);
  assert.ok(s.due(3000));
  s.observe(report(2, 0, 'no_pose'), 3100);
  assert.equal(s.due(4000), null, 'no pose: no pulses');
  s.observe(report(2, 0), 5000);
  s.lose();
  assert.equal(s.due(6000), null, 'lost');
  // Hysteresis at the edge: starts within 2.5 m, stops only beyond 2.5 + margin.
  s.observe(report(2.6), 7000);
  assert.equal(s.due(7000), null);
  s.observe(report(2.4), 7100);
  assert.ok(s.due(7100));
  s.observe(report(2.5 + TARGET_OFF_MARGIN_M - 0.01), 8100);
  assert.ok(s.due(8100), 'still pulsing at the edge');
  s.observe(report(2.5 + TARGET_OFF_MARGIN_M + 0.01), 9100);
  assert.equal(s.due(9100), null);
  s.observe(report(null), 9200);
  assert.equal(s.due(9300), null);
});

test('hush silences the distance pulses for a while, never the close tone', () => {
  const s = new EarconScheduler(DIST);
  s.hush(0);
  const far = run(s, 0, 3000, () => report(2));
  assert.deepEqual(far, []);
  const near = run(s, 3000, 4000, () => report(0.8));
  assert.ok(near.length > 3 && near.every((p) => p.kind === 'close'));
  const after = run(s, HUSH_MS, HUSH_MS + 2000, () => report(2));
  assert.ok(after.length >= 2, 'pulses come back after the hush');
});
