/** "What's ahead?", frame pacing, keyboard shortcuts and the feedback settings. */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { describeAhead, obstaclePhrase, AHEAD_FRESH_MS } from '../js/ahead.js';
import { FramePacer, FAST_FRAME_MS, SLOW_FRAME_MS, SLOW_DOWN_AFTER_MS } from '../js/pace.js';
import { actionOfKey } from '../js/controls.js';
import { resolveSettings, engineConfig, DEFAULTS, PENDING_CORE } from '../js/settings.js';

const ok = (...obstacles) => ({ status: 'ok', obstacles, warning: null });

test("what's ahead: the nearest obstacles by direction, or why nothing can be said", () => {
  const report = ok({ distance_m: 1.9, bearing_deg: 2 }, { distance_m: 3.7, bearing_deg: -20 }, { distance_m: 0.6, bearing_deg: 15 }, { distance_m: 7.4, bearing_deg: 0 });
  assert.equal(
    describeAhead({ running: true, report, ageMs: 100 }),
    'Obstacle, 2 metres, ahead. Obstacle, 3.5 metres, left. Obstacle, under 1 metre, right. And 1 more.',
  );
  assert.equal(describeAhead({ running: true, report: ok(), ageMs: 100 }), 'Nothing detected in view.');
  assert.match(describeAhead({ running: true, report, ageMs: AHEAD_FRESH_MS + 1 }), /^No recent view/);
  assert.match(describeAhead({ running: true, report: null, ageMs: Infinity }), /^No recent view/);
  assert.match(describeAhead({ running: true, report: { status: 'no_pose', obstacles: [] }, ageMs: 10 }), /^Distances unavailable/);
  assert.match(describeAhead({ running: false, report, ageMs: 10 }), /not running/);
  assert.doesNotMatch(describeAhead({ running: true, report: ok(), ageMs: 0 }), /clear/i, 'never "clear"');
});

test("obstacle words round as the core's phrases do, and the core's own phrase wins", () => {
  const words = (distance_m, bearing_deg = 0) => obstaclePhrase({ distance_m, bearing_deg });
  assert.equal(words(0.74), 'Obstacle, under 1 metre, ahead');
  assert.equal(words(0.8), 'Obstacle, 1 metre, ahead');
  assert.equal(words(2.26), 'Obstacle, 2.5 metres, ahead');
  assert.equal(words(2.24, 11), 'Obstacle, 2 metres, right');
  assert.equal(words(6.4, -10.5), 'Obstacle, 6 metres, left');
  assert.equal(obstaclePhrase({ distance_m: 1.2, bearing_deg: 0, label: 'Person' }), 'Person, 1 metre, ahead', "the detector's class");
  assert.equal(obstaclePhrase({ distance_m: 2, bearing_deg: 0, phrase: "Obstacle, 2 metres, 12 o'clock" }), "Obstacle, 2 metres, 12 o'clock");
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

test('feedback settings: channel, tones, repeat 2–30 s; directions and units wait for the core', () => {
  const { settings, errors } = resolveSettings('?output=reader&tones=off&repeat=30');
  assert.deepEqual(errors, []);
  assert.equal(settings.output, 'reader');
  assert.equal(settings.tones, 'off');
  assert.equal(settings.repeat, 30);
  for (const bad of ['output=speaker', 'tones=maybe', 'repeat=1', 'repeat=31']) {
    const key = bad.split('=')[0];
    const resolved = resolveSettings(`?${bad}`);
    assert.equal(resolved.errors.length, 1, bad);
    assert.equal(resolved.settings[key], DEFAULTS[key], bad);
  }
  assert.equal(DEFAULTS.output, 'voice');
  assert.equal(DEFAULTS.repeat, 4);
  for (const key of PENDING_CORE) {
    const other = { directions: 'clock', units: 'feet' }[key];
    const resolved = resolveSettings(`?${key}=${other}`);
    assert.equal(resolved.settings[key], DEFAULTS[key], `${key} keeps its default until the core takes it`);
    assert.match(resolved.errors[0], /needs an engine update/);
  }
  const config = engineConfig(resolveSettings('?repeat=12').settings, 320, 240);
  assert.deepEqual(config.warn, { warn_distance_m: 2.5, close_distance_m: 1, repeat_interval_ms: 12000 }, 'nothing the core cannot take yet');
});
