/**
 * A scripted approach through the fake camera: a box stands 5 m ahead for 4 s, the walker
 * closes to 0.9 m over 8 s and stops for 2 s; then the clip loops (the box is back at 5 m).
 * With the default warning settings (warn 2.5 m, close 1 m, repeat 4 s) the page must say:
 * nothing while the box is far, warnings that only get closer as it approaches, a close one at
 * the end, and "Path clear." once after the loop puts the box out of reach again — with pulses
 * that start inside the warning distance, quicken as it closes, turn into the close tone
 * inside 1 m, and a camera frame rate that rises when something is near.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  setUp, launch, spiedContext, openPage, spokenTimed, reports, tones, live, queuedBehind,
  holdOrientation, waitFor, parseWarning, writeClip, boxAt,
} from './helpers.mjs';

const CAMERA = { height_m: 1.4, pitch_deg: 35, hfov_deg: 65 };
const WARN_M = 2.5;
const CLOSE_M = 1.0;
const CLIP_MS = 14000;
const CLEAR = 'Path clear.';

/** The box's distance over the clip (m). */
const distanceAt = (t) => (t < 4000 ? 5 : t < 12000 ? 5 - (4.1 * (t - 4000)) / 8000 : 0.9);

const env = setUp({ browser: false });

/** The median of numbers. */
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

test('an approach is heard as closer and closer warnings, quickening pulses, then "Path clear." once', async () => {
  const { path } = writeClip('approach', (t) => ({ camera: CAMERA, box: boxAt(distanceAt(t), 0), wall_y_m: 10 }), {
    width: 320,
    height: 240,
    fps: 10,
    durationMs: CLIP_MS,
  });
  const browser = await launch({ clip: path });
  const context = await spiedContext(browser, { serviceWorkers: 'block' });
  try {
    const { page, errors } = await openPage(context, `${env.server.url}?height=${CAMERA.height_m}&hfov=${CAMERA.hfov_deg}`);
    const release = await holdOrientation(page, { beta: 90 - CAMERA.pitch_deg });
    await page.click('#start');
    const clickMs = await page.evaluate(() => performance.now());
    assert.ok(await waitFor(async () => (await reports(page)).length > 0, 10000), `no report; errors: ${errors.join(' | ')}`);
    // One pass, the loop back to 5 m and the clear stretch after it.
    await waitFor(async () => (await spokenTimed(page)).some((s) => s.text === CLEAR), CLIP_MS + 10000, 500);
    await page.waitForTimeout(1000);
    const said = await spokenTimed(page);
    const all = await reports(page);
    const sounds = await tones(page);
    const written = await live(page);
    const behind = await queuedBehind(page);
    await release();

    // What was heard, in order, with times from the tap.
    const at = (ms) => `${((ms - clickMs) / 1000).toFixed(1)} s`;
    for (const { text, at_ms } of said) console.log(`[approach] ${at(at_ms)} spoken: "${text}"`);
    const pulses = sounds.filter((s) => s.kind === 'pulse' || s.kind === 'close');
    for (let i = 0; i < pulses.length; i += Math.max(1, Math.floor(pulses.length / 16))) {
      const p = pulses[i];
      console.log(`[approach] ${at(p.at_ms)} tone: ${p.kind}, ${p.distance_m.toFixed(2)} m, every ${p.interval_ms} ms, pan ${p.pan.toFixed(2)}`);
    }

    // 1. The warnings of the first pass only get closer, start within the warning distance,
    //    end urgent, all ahead; nothing is said about the box while it is far.
    const clearAt = said.findIndex((s) => s.text === CLEAR);
    assert.ok(clearAt >= 0, `"${CLEAR}" was never said: ${JSON.stringify(said.map((s) => s.text))}`);
    const pass = said.slice(0, clearAt).map((s) => ({ ...s, ...parseWarning(s.text) })).filter((s) => s.direction);
    assert.ok(pass.length >= 3, `at least three warnings on the way in: ${JSON.stringify(pass)}`);
    assert.ok(pass[0].distance_m <= WARN_M, `the first warning is within ${WARN_M} m: "${pass[0].text}"`);
    for (let i = 1; i < pass.length; i++) {
      assert.ok(pass[i].distance_m <= pass[i - 1].distance_m, `"${pass[i].text}" after "${pass[i - 1].text}": never farther on the way in`);
    }
    assert.ok(pass.at(-1).distance_m <= CLOSE_M, `the last warning is a close one: "${pass.at(-1).text}"`);
    assert.ok(pass.every((w) => w.direction === 'ahead'), 'all ahead');
    // The detector calls the view-filling box a "Laptop" when near (score up to 0.71): a name
    // is spoken only when the box's size fits it, so the box is a "Box" or an "Obstacle".
    const misnamed = said.filter((s) => parseWarning(s.text)?.direction && !/^(Obstacle|Box),/.test(s.text));
    assert.deepEqual(misnamed.map((s) => s.text), [], 'no wrong class name');
    const warnedFar = all.filter((r) => r.warning && r.warning.distance_m > WARN_M);
    assert.deepEqual(warnedFar, [], 'no warning beyond the warning distance');

    // 2. "Path clear." once, only after the pass, at least the hold time after the last warning.
    assert.equal(said.filter((s) => s.text === CLEAR).length, 1, 'said once');
    assert.ok(said[clearAt].at_ms - pass.at(-1).at_ms >= 3000, 'after a clear stretch of 3 s');

    // 3. One voice: the page never queued speech behind speech, and the live regions stay empty.
    assert.equal(behind, 0, 'the page hands the voice one utterance at a time');
    assert.deepEqual(written, [], 'the screen-reader channel is not used with the app voice');

    // 4. The pulses: only within reach, quickening on the way in, the close tone inside 1 m.
    const firstPass = pulses.filter((p) => p.at_ms < said[clearAt].at_ms);
    assert.ok(firstPass.every((p) => p.distance_m <= WARN_M + 0.25), 'no pulses for a far box');
    assert.ok(firstPass[0].at_ms >= pass[0].at_ms - 1000, 'pulses start as the first warning is due');
    const distanceTones = firstPass.filter((p) => p.kind === 'pulse');
    const early = median(distanceTones.slice(0, 3).map((p) => p.interval_ms));
    const late = median(distanceTones.slice(-3).map((p) => p.interval_ms));
    console.log(`[approach] pulse interval ${early} ms early → ${late} ms late; ${firstPass.filter((p) => p.kind === 'close').length} close tones`);
    assert.ok(late < early * 0.7, `the pulses quicken: ${early} → ${late} ms`);
    const closeTones = firstPass.filter((p) => p.kind === 'close');
    assert.ok(closeTones.length >= 5, 'the close tone repeats inside the close distance');
    assert.ok(closeTones.every((p) => p.distance_m <= CLOSE_M), 'the close tone only inside 1 m');
    assert.ok(closeTones[0].at_ms > distanceTones[0].at_ms, 'after the distance pulses');
    assert.ok(firstPass.every((p) => Math.abs(p.pan) < 0.34), 'centred: the box is ahead');

    // 5. The frame rate follows what is near.
    const interval = (rs) => median(rs.slice(1).map((r, i) => r.arrived_ms - rs[i].arrived_ms));
    const nearestOf = (r) => r.obstacles[0]?.distance_m ?? Infinity;
    const firstNear = all.findIndex((r) => nearestOf(r) <= WARN_M);
    const farRun = all.slice(0, firstNear).filter((r) => nearestOf(r) > 4);
    const nearRun = all.slice(firstNear).filter((r, i, rs) => i < 40 && nearestOf(r) <= WARN_M);
    const farMs = interval(farRun);
    const nearMs = interval(nearRun);
    console.log(`[approach] report interval ${farMs.toFixed(0)} ms with the box far (${farRun.length} reports), ${nearMs.toFixed(0)} ms near (${nearRun.length})`);
    assert.ok(farRun.length >= 5 && nearRun.length >= 5, 'reports in both phases');
    assert.ok(farMs > 1.5 * nearMs, 'fewer frames while nothing is near');
    assert.deepEqual(errors, [], 'no page errors');
  } finally {
    await context.close();
    await browser.close();
  }
});
