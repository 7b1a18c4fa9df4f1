/** "What's ahead?", frame pacing, keyboard shortcuts and the feedback and wording settings. */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { describeAhead, AHEAD_FRESH_MS } from '../js/ahead.js';
import { DetectorLink, LATE_IN_A_ROW } from '../js/detector-link.js';
import { FramePacer, FAST_FRAME_MS, SLOW_FRAME_MS, SLOW_DOWN_AFTER_MS, DETECTIONS_STALE_MS } from '../js/pace.js';
import { actionOfKey } from '../js/controls.js';
import { resolveSettings, engineConfig, withWording, DEFAULTS } from '../js/settings.js';

const ok = (...obstacles) => ({ status: 'ok', obstacles, warning: null });

test("what's ahead: the obstacles in the core's words, most urgent first, or why nothing can be said", () => {
  const at = (phrase, distance_m) => ({ distance_m, bearing_deg: 0, phrase });
  const report = ok(
    at('Obstacle, about 2 metres, ahead', 1.9),
    at('Person, about 3 and a half metres, left', 3.7),
    at('Obstacle, under 1 metre, right', 0.6),
    at('Table, about 7 metres, ahead', 7.4),
  );
  assert.equal(
    describeAhead({ running: true, report, ageMs: 100 }),
    'Obstacle, about 2 metres, ahead. Person, about 3 and a half metres, left. Obstacle, under 1 metre, right. And 1 more.',
  );
  assert.equal(describeAhead({ running: true, report: ok(), ageMs: 100 }), 'Nothing detected in view.');
  assert.match(describeAhead({ running: true, report, ageMs: AHEAD_FRESH_MS + 1 }), /^No recent view/);
  assert.match(describeAhead({ running: true, report: null, ageMs: Infinity }), /^No recent view/);
  assert.match(describeAhead({ running: true, report: { status: 'no_pose', obstacles: [] }, ageMs: 10 }), /^Distances unavailable/);
  assert.match(describeAhead({ running: false, report, ageMs: 10 }), /not running/);
  assert.doesNotMatch(describeAhead({ running: true, report: ok(), ageMs: 0 }), /clear/i, 'never "clear"');
});

test('frame pacing: slow with nothing near, fast at once when something is, slow again after a while', () => {
  const pacer = new FramePacer({ warnM: 2.5 });
  assert.equal(pacer.periodMs(0), SLOW_FRAME_MS);
  pacer.observe(ok({ distance_m: 5, bearing_deg: 0 }), 100);
  assert.equal(pacer.periodMs(100), SLOW_FRAME_MS, '5 m is beyond 1.5 × 2.5 m');
  pacer.observe(ok({ distance_m: 3.6, bearing_deg: 0 }), 200);
  assert.equal(pacer.periodMs(200), FAST_FRAME_MS);
  pacer.observe(ok(), 300);
  assert.equal(pacer.periodMs(200 + SLOW_DOWN_AFTER_MS - 1), FAST_FRAME_MS);
  assert.equal(pacer.periodMs(200 + SLOW_DOWN_AFTER_MS), SLOW_FRAME_MS);
  pacer.observe(ok({ distance_m: 6, bearing_deg: 0 }, { distance_m: 3, bearing_deg: 30 }), 3000);
  assert.equal(pacer.periodMs(3000), FAST_FRAME_MS, 'the nearest counts, not only the most urgent (first)');
  pacer.observe({ status: 'no_pose', obstacles: [{ distance_m: 1, bearing_deg: 0 }] }, 5000 + SLOW_DOWN_AFTER_MS);
  assert.equal(pacer.periodMs(5000 + SLOW_DOWN_AFTER_MS), SLOW_FRAME_MS, 'no pose: nothing is measured as near');
  assert.ok(SLOW_FRAME_MS < 1000 / 2, 'even slow, reports come well inside the 1 s watchdog');
});

test('detector budget: while nothing is near or pending, its answers never lapse and no more; else as fast as it runs', () => {
  const pacer = new FramePacer({ warnM: 2.5 });
  assert.equal(pacer.detectorPeriodMs(0, 0), DETECTIONS_STALE_MS);
  assert.equal(pacer.detectorPeriodMs(0, 200), DETECTIONS_STALE_MS - 400, 'the next answer is in before the last lapses');
  assert.equal(pacer.detectorPeriodMs(0, DETECTIONS_STALE_MS / 2), 0, 'a slow detector runs back to back');
  assert.equal(pacer.detectorPeriodMs(0, 100, 3), (DETECTIONS_STALE_MS - 600) / 3, 'a round of 3 frames as one frame of the whole plan');
  assert.ok(pacer.calm(0), 'calm turns of the tiles');
  pacer.observe(ok({ distance_m: 3, bearing_deg: 0 }), 100);
  assert.equal(pacer.detectorPeriodMs(100, 200), 0, 'something within 1.5 × the warning distance');
  assert.ok(!pacer.calm(100), 'every tile in turn');
  assert.equal(pacer.detectorPeriodMs(100 + SLOW_DOWN_AFTER_MS, 200), DETECTIONS_STALE_MS - 400, 'calm again');
  pacer.observe({ ...ok({ distance_m: 12, bearing_deg: 0 }), pending: 1 }, 5000);
  assert.equal(pacer.detectorPeriodMs(5000, 200), 0, 'a track pending confirmation: as fast as it runs');
  assert.ok(!pacer.calm(5000));
  assert.equal(pacer.periodMs(5000), SLOW_FRAME_MS, 'the camera stays slow for it');
  pacer.observe({ ...ok({ distance_m: 12, bearing_deg: 0 }), pending: 0 }, 5200);
  assert.equal(pacer.detectorPeriodMs(5200, 200), DETECTIONS_STALE_MS - 400, 'confirmed: calm at once');
  assert.ok(pacer.calm(5200));
});

test('the detector link takes a frame only when idle and the budget allows', async () => {
  const link = new DetectorLink({ width_px: 320, height_px: 240 }, { detections() {} });
  let grabbed = 0;
  const grab = async (width, height) => {
    grabbed += 1;
    assert.deepEqual([width, height], [640, 480], 'the detector frame size');
    return { close() {} };
  };
  link.state = 'ready';
  const posted = [];
  link.worker = { postMessage: (message) => posted.push(message) };
  const period = 800;
  await link.offer(grab, 0, period, true);
  assert.equal(grabbed, 1, 'the first frame');
  assert.equal(posted[0].calm, true, 'the calm turns of the tiles');
  await link.offer(grab, 10, 0);
  assert.equal(grabbed, 1, 'busy: not taken');
  link.busy = false;
  await link.offer(grab, period - 1, period);
  assert.equal(grabbed, 1, 'calm: too soon after the last');
  await link.offer(grab, period - 1, 0);
  assert.equal(grabbed, 2, 'something near: at once');
  assert.equal(posted[1].calm, false, 'every tile in turn');
});

test('the detector link tells "slow" once, after answers in a row too late to be used; one in time resets the count', () => {
  const states = [];
  const link = new DetectorLink({ width_px: 320, height_px: 240 }, { detections() {} }, (s) => states.push(s));
  let t = 0;
  const answer = (lateMs) => {
    t += 1000;
    link.arrived(t, t + lateMs);
  };
  for (let i = 1; i < LATE_IN_A_ROW; i += 1) answer(DETECTIONS_STALE_MS + 1);
  answer(DETECTIONS_STALE_MS);
  assert.deepEqual(states, [], 'one in time (at the limit) breaks the run');
  for (let i = 1; i < LATE_IN_A_ROW; i += 1) answer(2 * DETECTIONS_STALE_MS);
  assert.deepEqual(states, [], 'one short of the run');
  answer(2 * DETECTIONS_STALE_MS);
  assert.deepEqual(states, ['slow']);
  for (let i = 0; i < 3 * LATE_IN_A_ROW; i += 1) answer(2 * DETECTIONS_STALE_MS);
  assert.deepEqual(states, ['slow'], 'told once');
});

test('shortcuts: single keys without modifiers, never while typing in a field', () => {
  const key = (k, extra = {}) => actionOfKey({ key: k, target: { tagName: 'BUTTON' }, ...extra });
  assert.equal(key('s'), 'toggle');
  assert.equal(key('S'), 'toggle');
  assert.equal(key('r'), 'repeat');
  assert.equal(key('a'), 'ahead');
  assert.equal(key('Escape'), 'hush');
  assert.equal(key('q'), 'hush');
  assert.equal(key('x'), null);
  assert.equal(key(' '), null, 'Space clicks the focused button by itself');
  assert.equal(key('s', { ctrlKey: true }), null);
  assert.equal(key('a', { metaKey: true }), null);
  assert.equal(key('r', { repeat: true }), null);
  assert.equal(key('s', { target: { tagName: 'INPUT' } }), null);
  assert.equal(key('s', { target: { tagName: 'SELECT' } }), null);
  assert.equal(key('s', { defaultPrevented: true }), null);
});

test('feedback and wording settings: channel, tones, repeat 2–30 s, directions, units, step', () => {
  const { settings, errors } = resolveSettings('?output=reader&tones=off&repeat=30&directions=clock&units=steps&step=0.8');
  assert.deepEqual(errors, []);
  assert.deepEqual(
    [settings.output, settings.tones, settings.repeat, settings.directions, settings.units, settings.step],
    ['reader', 'off', 30, 'clock', 'steps', 0.8],
  );
  for (const bad of ['output=speaker', 'tones=maybe', 'repeat=1', 'repeat=31', 'directions=compass', 'units=yards', 'step=2']) {
    const key = bad.split('=')[0];
    const resolved = resolveSettings(`?${bad}`);
    assert.equal(resolved.errors.length, 1, bad);
    assert.equal(resolved.settings[key], DEFAULTS[key], bad);
  }
  assert.equal(DEFAULTS.output, 'voice');
  assert.equal(DEFAULTS.repeat, 4);
  const config = engineConfig(resolveSettings('?repeat=12&units=feet&directions=clock').settings, 320, 240);
  assert.deepEqual(config.warn, {
    warn_distance_m: 2.5,
    close_distance_m: 1,
    repeat_interval_ms: 12000,
    directions: 'clock',
    units: 'feet',
    step_length_m: 0.7,
  });
  const recording = { width_px: 320, height_px: 240, warn: { warn_distance_m: 2.5, close_distance_m: 1, repeat_interval_ms: 4000 } };
  assert.deepEqual(withWording(recording, resolveSettings('?units=steps&step=0.6').settings).warn, {
    warn_distance_m: 2.5,
    close_distance_m: 1,
    repeat_interval_ms: 4000,
    directions: 'sides',
    units: 'steps',
    step_length_m: 0.6,
  }, "the sample is heard in the user's wording");
});
