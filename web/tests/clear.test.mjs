/** "Path clear": once after a warning, only after a real clear stretch; never without a pose or frames. */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { ClearWatch, CLEAR_HOLD_MS, CLEAR_MARGIN_M } from '../js/clear.js';

const WARNING = { phrase: 'Obstacle, 2 metres, ahead' };
const ok = (distance_m = null, warning = null) => ({ status: 'ok', obstacles: distance_m === null ? [] : [{ distance_m }], warning });
const noPose = { status: 'no_pose', obstacles: [], warning: null };

/** Feeds `report(t)` every `stepMs` from `fromMs` to `toMs`; returns the times "clear" was due. */
function feed(watch, fromMs, toMs, report, stepMs = 100) {
  const said = [];
  for (let t = fromMs; t < toMs; t += stepMs) if (watch.observe(report(t), t)) said.push(t);
  return said;
}

test('said once, after the path has been clear for the hold time after a warning', () => {
  const w = new ClearWatch({ warnM: 2.5 });
  assert.deepEqual(feed(w, 0, 5000, () => ok()), [], 'no warning before: nothing to clear');
  assert.equal(w.observe(ok(2, WARNING), 5000), false);
  feed(w, 5100, 6000, () => ok(2));
  const said = feed(w, 6000, 20000, () => ok());
  assert.deepEqual(said, [6000 + CLEAR_HOLD_MS], 'once, after the hold');
});

test('an obstacle at the edge of the warning distance keeps the path from being clear', () => {
  const w = new ClearWatch({ warnM: 2.5 });
  w.observe(ok(2, WARNING), 0);
  assert.deepEqual(feed(w, 100, 10000, () => ok(2.5 + CLEAR_MARGIN_M)), []);
  // The most urgent obstacle comes first in a report; a nearer one behind it counts as well.
  const both = { status: 'ok', obstacles: [{ distance_m: 6 }, { distance_m: 2 }], warning: null };
  assert.deepEqual(feed(w, 10000, 15000, () => both), []);
  assert.deepEqual(feed(w, 15000, 20000, () => ok(2.5 + CLEAR_MARGIN_M + 0.1)), [15000 + CLEAR_HOLD_MS], 'far obstacles do not');
});

test('never while the pose is missing: a no-pose report restarts the wait', () => {
  const w = new ClearWatch({ warnM: 2.5 });
  w.observe(ok(2, WARNING), 0);
  assert.deepEqual(feed(w, 100, 10000, () => noPose), []);
  // Clear stretches broken by no-pose reports every 2 s never reach the hold.
  assert.deepEqual(feed(w, 10000, 20000, (t) => (t % 2000 === 0 ? noPose : ok())), []);
});

test('never across a gap in the reports (frames stopped, page hidden, engine restarting)', () => {
  const w = new ClearWatch({ warnM: 2.5 });
  w.observe(ok(2, WARNING), 0);
  assert.deepEqual(feed(w, 100, 2500, () => ok()), []);
  // Frames stop for 2 s: the stretch starts again from the next report.
  assert.deepEqual(feed(w, 4500, 7400, () => ok()), []);
  assert.deepEqual(feed(w, 7400, 8000, () => ok()), [4500 + CLEAR_HOLD_MS]);
  const v = new ClearWatch({ warnM: 2.5 });
  v.observe(ok(2, WARNING), 0);
  feed(v, 100, 2900, () => ok());
  v.interrupt();
  assert.deepEqual(feed(v, 3000, 5900, () => ok()), [], 'interrupt() restarts the stretch');
});

test('slow reports must still be enough of them', () => {
  const w = new ClearWatch({ warnM: 2.5, holdMs: 1000, minReports: 5 });
  w.observe(ok(2, WARNING), 0);
  assert.deepEqual(feed(w, 900, 4000, () => ok(), 900), [], '4 reports 900 ms apart (each within the gap limit) are too few');
  assert.deepEqual(feed(w, 4500, 5000, () => ok(), 900), [4500]);
});

test('a new warning makes a new "clear" due later', () => {
  const w = new ClearWatch({ warnM: 2.5 });
  w.observe(ok(2, WARNING), 0);
  assert.equal(feed(w, 100, 5000, () => ok()).length, 1);
  w.observe(ok(1.5, WARNING), 5000);
  assert.equal(feed(w, 5100, 10000, () => ok()).length, 1);
});
