/**
 * "Path clear": once after a warning, only after a real clear stretch with the floor in view;
 * never without a pose or frames; "Point the camera ahead." when only the view is wrong.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { ClearWatch, floorView, CLEAR_HOLD_MS, CLEAR_MARGIN_M, CLEAR_MAX_GAP_MS, CLEAR_MIN_REPORTS } from '../js/clear.js';
import { random } from './support.mjs';

const WARNING = { phrase: 'Obstacle, 2 metres, ahead' };
/** The floor a camera 1.4 m up, pitched 35° down, sees (0.8–8.4 m). */
const SEEN = { near_m: 0.8, far_m: 8.4 };
const ok = (distance_m = null, warning = null, floor = SEEN) => ({
  status: 'ok',
  pose: { pitch_deg: 35, floor },
  obstacles: distance_m === null ? [] : [{ distance_m }],
  warning,
});
const noPose = { status: 'no_pose', pose: null, obstacles: [], warning: null };
const DIST = { warnM: 2.5, closeM: 1.0 };

/** Feeds `report(t)` every `stepMs` from `fromMs` to `toMs`; returns the times something was due. */
function feed(watch, fromMs, toMs, report, stepMs = 100, want = 'clear') {
  const said = [];
  for (let t = fromMs; t < toMs; t += stepMs) if (watch.observe(report(t), t) === want) said.push(t);
  return said;
}

test('said once, after the path has been clear for the hold time after a warning', () => {
  const w = new ClearWatch(DIST);
  assert.deepEqual(feed(w, 0, 5000, () => ok()), [], 'no warning before: nothing to clear');
  assert.equal(w.observe(ok(2, WARNING), 5000), null);
  feed(w, 5100, 6000, () => ok(2));
  const said = feed(w, 6000, 20000, () => ok());
  assert.deepEqual(said, [6000 + CLEAR_HOLD_MS], 'once, after the hold');
});

test('an obstacle at the edge of the warning distance keeps the path from being clear', () => {
  const w = new ClearWatch(DIST);
  w.observe(ok(2, WARNING), 0);
  assert.deepEqual(feed(w, 100, 10000, () => ok(2.5 + CLEAR_MARGIN_M)), []);
  // The most urgent obstacle comes first in a report; a nearer one behind it counts as well.
  const both = { ...ok(), obstacles: [{ distance_m: 6 }, { distance_m: 2 }] };
  assert.deepEqual(feed(w, 10000, 15000, () => both), []);
  assert.deepEqual(feed(w, 15000, 20000, () => ok(2.5 + CLEAR_MARGIN_M + 0.1)), [15000 + CLEAR_HOLD_MS], 'far obstacles do not');
});

test('never while the pose is missing: a no-pose report restarts the wait', () => {
  const w = new ClearWatch(DIST);
  w.observe(ok(2, WARNING), 0);
  assert.deepEqual(feed(w, 100, 10000, () => noPose), []);
  // Clear stretches broken by no-pose reports every 2 s never reach the hold.
  assert.deepEqual(feed(w, 10000, 20000, (t) => (t % 2000 === 0 ? noPose : ok())), []);
});

test('never across a gap in the reports (the camera stopped, page hidden, engine restarting)', () => {
  const w = new ClearWatch(DIST);
  w.observe(ok(2, WARNING), 0);
  assert.deepEqual(feed(w, 100, 2500, () => ok()), []);
  // Frames stop for 2 s: the stretch starts again from the next report.
  assert.deepEqual(feed(w, 4500, 7400, () => ok()), []);
  assert.deepEqual(feed(w, 7400, 8000, () => ok()), [4500 + CLEAR_HOLD_MS]);
  const v = new ClearWatch(DIST);
  v.observe(ok(2, WARNING), 0);
  feed(v, 100, 2900, () => ok());
  v.interrupt();
  assert.deepEqual(feed(v, 3000, 5900, () => ok()), [], 'interrupt() restarts the stretch');
});

test('slow reports must still be enough of them', () => {
  const w = new ClearWatch({ ...DIST, holdMs: 1000, minReports: 5 });
  w.observe(ok(2, WARNING), 0);
  assert.deepEqual(feed(w, 900, 4000, () => ok(), 900), [], '4 reports 900 ms apart (each within the gap limit) are too few');
  assert.deepEqual(feed(w, 4500, 5000, () => ok(), 900), [4500]);
});

test('a new warning makes a new "clear" due later', () => {
  const w = new ClearWatch(DIST);
  w.observe(ok(2, WARNING), 0);
  assert.equal(feed(w, 100, 5000, () => ok()).length, 1);
  w.observe(ok(1.5, WARNING), 5000);
  assert.equal(feed(w, 5100, 10000, () => ok()).length, 1);
});

test('the floor in view: from the close distance or nearer out to the warning distance plus the margin', () => {
  const far = 2.5 + CLEAR_MARGIN_M;
  assert.equal(floorView({ floor: SEEN }, 1, far), 'seen');
  assert.equal(floorView({ floor: { near_m: 0.9, far_m: null } }, 1, far), 'seen', 'out to the horizon');
  assert.equal(floorView({ floor: { near_m: 2.2, far_m: null } }, 1, far), 'level', 'held level: the near floor is missed');
  assert.equal(floorView({ floor: { near_m: 0.3, far_m: 1.2 } }, 1, far), 'away', 'at the feet');
  assert.equal(floorView({ floor: null }, 1, far), 'away', 'at the sky');
  assert.equal(floorView(null, 1, far), 'away');
});

test('never with the camera at the feet or the sky: "point the camera ahead" once instead; clear once it is', () => {
  const atFeet = { near_m: 0.3, far_m: 1.1 };
  const w = new ClearWatch(DIST);
  w.observe(ok(2, WARNING), 0);
  assert.deepEqual(feed(w, 100, 8000, () => ok(null, null, atFeet)), [], 'no "clear"');
  const v = new ClearWatch(DIST);
  v.observe(ok(2, WARNING), 0);
  assert.deepEqual(feed(v, 100, 8000, () => ok(null, null, atFeet), 100, 'point'), [100 + CLEAR_HOLD_MS], 'asked once');
  // Pointed ahead: "clear" after a full hold of the floor in view.
  assert.deepEqual(feed(v, 8000, 14000, () => ok()), [8000 + CLEAR_HOLD_MS]);
  // Held level (the near floor unseen): no "clear" and no advice.
  const level = new ClearWatch(DIST);
  level.observe(ok(2, WARNING), 0);
  const due = [];
  for (let t = 100; t < 8000; t += 100) due.push(level.observe(ok(null, null, { near_m: 2.2, far_m: null }), t));
  assert.ok(due.every((d) => d === null), JSON.stringify(due.filter(Boolean)));
});

test('clear-watch properties on seeded random reports: "clear" only after a warning and a full checked, continuous, clear hold', () => {
  const RUNS = 300;
  let cleared = 0;
  for (let seed = 1; seed <= RUNS; seed++) {
    const next = random(seed);
    const watch = new ClearWatch(DIST);
    const seen = [];
    let t = 0;
    let warnedSinceClear = false;
    // Phases of 0.5–6 s: mostly clear, or an obstacle, a bad view, no pose, a gap — with odd
    // disturbances inside each.
    let phase = { until: 0, kind: 'clear' };
    for (let step = 0; step < 300; step++) {
      if (t >= phase.until) phase = { until: t + 500 + next() * 5500, kind: ['clear', 'clear', 'obstacle', 'view', 'nopose'][Math.floor(next() * 5)] };
      t += next() < 0.02 ? 1000 + Math.floor(next() * 2000) : 30 + Math.floor(next() * 250);
      const odd = next() < 0.03;
      const kind = odd ? ['obstacle', 'view', 'nopose'][Math.floor(next() * 3)] : phase.kind;
      const floor = kind !== 'view' ? SEEN : [null, { near_m: 0.3, far_m: 1.2 }, { near_m: 2.4, far_m: null }][Math.floor(next() * 3)];
      const distance = kind === 'obstacle' ? 0.5 + next() * 3 : next() < 0.2 ? 3.1 + next() * 5 : null;
      const warning = distance !== null && distance <= 2.5 && next() < 0.5 ? WARNING : null;
      const report = kind === 'nopose' ? noPose : ok(distance, warning, floor);
      if (warning) warnedSinceClear = true;
      seen.push({ t, report });
      if (watch.observe(report, t) !== 'clear') continue;
      cleared++;
      assert.ok(warnedSinceClear, `seed ${seed}: "clear" with no warning since the last`);
      warnedSinceClear = false;
      // Every report of the last hold: ok, the floor in view, nothing within warn + margin, no gap.
      const stretch = seen.filter((s) => s.t >= t - CLEAR_HOLD_MS);
      assert.ok(stretch.length >= CLEAR_MIN_REPORTS, `seed ${seed}: too few reports`);
      for (let i = 0; i < stretch.length; i++) {
        const { report: r, t: at } = stretch[i];
        assert.equal(r.status, 'ok', `seed ${seed}`);
        assert.equal(floorView(r.pose, DIST.closeM, DIST.warnM + CLEAR_MARGIN_M), 'seen', `seed ${seed}: floor not in view at ${at}`);
        assert.ok(!r.warning && r.obstacles.every((o) => o.distance_m > DIST.warnM + CLEAR_MARGIN_M), `seed ${seed}: obstacle near at ${at}`);
        const before = seen[seen.indexOf(stretch[i]) - 1];
        if (before) assert.ok(at - before.t <= CLEAR_MAX_GAP_MS || i === 0, `seed ${seed}: a gap at ${at}`);
      }
    }
  }
  assert.ok(cleared > 20, `"clear" came up ${cleared} times`);
  console.log(`clear watch: ${RUNS} seeded runs of 300 reports; "clear" said and checked ${cleared} times`);
});
