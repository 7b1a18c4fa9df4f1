/**
 * A scripted approach through the fake camera: a box stands 5 m ahead for 4 s, the walker
 * closes to 0.9 m over 8 s and stops for 2 s; then the clip loops (the box is back at 5 m).
 * With the default warning settings (warn 2.5 m, close 1 m, repeat 4 s) the page must say:
 * nothing while the box is far, warnings that only get closer as it approaches, a close one at
 * the end, and "Path clear." once after the loop puts the box out of reach again — with pulses
 * that start inside the warning distance, quicken as it closes, turn into the close tone
 * inside 1 m, and a camera frame rate that rises when something is near. Every warning's
 * distance — the engine's and the spoken words' — is checked against the box's true distance
 * when its frame was taken.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  setUp, launch, spiedContext, openPage, spokenTimed, reports, tones, live, queuedBehind,
  holdOrientation, waitFor, parseWarning, writeClip, boxAt, tiltAllowedM, spokenRange,
  recordGrabs, grabs,
} from './helpers.mjs';
import { pixelCamera } from '../../web/sample/render.mjs';

const CAMERA = { height_m: 1.4, pitch_deg: 35, hfov_deg: 65 };
const WARN_M = 2.5;
const CLOSE_M = 1.0;
const CLIP_MS = 14000;
const CLEAR = 'Path clear.';
const WIDTH = 320;
const HEIGHT = 240;
const FPS = 10;
/** The box's distance over the clip (m). */
const distanceAt = (t) => (t < 4000 ? 5 : t < 12000 ? 5 - (4.1 * (t - 4000)) / 8000 : 0.9);

const env = setUp({ browser: false });

/**
 * The box's true distance (metres) in the frame the report of `t_ms` was made from, and that
 * frame's time in the clip counted over its loops (`clip_ms`): the page stamps a frame with the
 * time it grabs it, and the grab logged then read the frame's number from its pixels. Null
 * when no grab was logged at that time.
 */
function truthRange(t_ms, grabbed) {
  const grab = grabbed.find((g) => Math.abs(g.at_ms - t_ms) < 5);
  if (!grab) return null;
  const d = distanceAt((grab.frame * 1000) / FPS);
  return { lo: d, hi: d, clip_ms: grab.loop * CLIP_MS + (grab.frame * 1000) / FPS };
}

/** The grabs in order, each with the number of times the clip had looped before it (`loop`). */
function withLoops(grabbed) {
  let loop = 0;
  return grabbed.map((g, i) => {
    if (i > 0 && g.frame < grabbed[i - 1].frame) loop++;
    return { ...g, loop };
  });
}

/** The median of numbers. */
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

test('an approach is heard as closer and closer warnings, quickening pulses, then "Path clear." once', async () => {
  const { path } = writeClip('approach', (t) => ({ camera: CAMERA, box: boxAt(distanceAt(t), 0), wall_y_m: 10 }), {
    stamp: true,
    width: WIDTH,
    height: HEIGHT,
    fps: FPS,
    durationMs: CLIP_MS,
  });
  const browser = await launch({ clip: path });
  const context = await spiedContext(browser, { serviceWorkers: 'block' });
  await recordGrabs(context);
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
    const grabbed = withLoops(await grabs(page));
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

    // 1b. Every warning against the truth when its frame was taken (its number is stamped in
    //     it). Tolerance for a tilt estimate: tilt's error model at 3 σ (the foot row's 1.5 px
    //     over f = 251 px; the emulated pitch is exact). A fused estimate adds the box's size
    //     through a class prior, whose error that model does not describe: it is judged within
    //     3 σ of the uncertainty the core states for it (never less than tilt's). The spoken
    //     words, rounded to half metres, must stand for a distance in that range too.
    const model = { height_m: CAMERA.height_m, focal_px: pixelCamera(WIDTH, HEIGHT, CAMERA.hfov_deg).f };
    const warned = all.filter((r) => r.warning);
    const wrong = [];
    for (const r of warned) {
      const truth = truthRange(r.t_ms, grabbed);
      assert.ok(truth, `the frame of the report at ${r.t_ms} ms was logged`);
      const { phrase, distance_m: d, method } = r.warning;
      const track = r.obstacles.find((o) => Math.abs(o.distance_m - d) < 1e-6);
      assert.ok(track, `the warning "${phrase}" at ${r.t_ms} ms is one of its report's obstacles`);
      const stated = method === 'tilt' ? 0 : 3 * track.sigma_m;
      const allowed = Math.max(tiltAllowedM(truth.hi, model), stated);
      const span = `${truth.lo.toFixed(2)}–${truth.hi.toFixed(2)} m (± ${allowed.toFixed(2)} m)`;
      const sigma = ` σ ${track.sigma_m.toFixed(3)} m`;
      console.log(`[approach] ${at(r.t_ms)} "${phrase}": ${d.toFixed(2)} m (${method}${sigma}), truth ${span}`);
      // After the loop's jump (0.9 → 5 m between two frames, as with the pulses below) a repeat
      // of the lost track's warning while it coasts is printed, not judged.
      if (truth.clip_ms >= CLIP_MS) {
        console.log(`[approach] ${at(r.t_ms)} the clip had looped: the lost track coasting, not judged`);
        continue;
      }
      const words = spokenRange(phrase);
      if (d < truth.lo - allowed || d > truth.hi + allowed) wrong.push(`"${phrase}" at ${d.toFixed(2)} m: the box was ${span} away`);
      if (words.lo > truth.hi + allowed || words.hi < truth.lo - allowed) wrong.push(`"${phrase}" does not say ${span}`);
    }
    assert.deepEqual(wrong, [], 'every warning is the box\'s distance when its frame was taken');
    assert.ok(warned.length >= pass.length, 'every spoken warning was a report\'s warning');

    // 2. "Path clear." once, only after the pass, at least the hold time after the last warning.
    assert.equal(said.filter((s) => s.text === CLEAR).length, 1, 'said once');
    assert.ok(said[clearAt].at_ms - pass.at(-1).at_ms >= 3000, 'after a clear stretch of 3 s');

    // 3. One voice: the page never queued speech behind speech, and the live regions stay empty.
    assert.equal(behind, 0, 'the page hands the voice one utterance at a time');
    assert.deepEqual(written, [], 'the screen-reader channel is not used with the app voice');

    // 4. The pulses: only within reach, quickening on the way in, the close tone inside 1 m —
    //    of the engine's distance, and of the truth of the frame behind each pulse (the latest
    //    report before it), within the error model.
    const firstPass = pulses.filter((p) => p.at_ms < said[clearAt].at_ms);
    assert.ok(firstPass.every((p) => p.distance_m <= WARN_M + 0.25), 'no pulses for a far box');
    const truthOfPulse = (p) => {
      const r = all.filter((x) => x.arrived_ms <= p.at_ms).at(-1);
      const truth = r && truthRange(r.t_ms, grabbed);
      return truth && { ...truth, allowed: tiltAllowedM(truth.hi, model) };
    };
    // Only the approach is judged: when the clip loops, the box jumps from 0.9 m back to 5 m
    // between two frames — no walk does that — and the tracker keeps the lost track for its
    // coast time, so the close tone goes on for a while (printed, not judged).
    const judged = firstPass.map((p) => ({ p, truth: truthOfPulse(p) }));
    const afterLoop = judged.filter(({ truth }) => truth && truth.clip_ms >= CLIP_MS);
    if (afterLoop.length) console.log(`[approach] ${afterLoop.length} pulses after the clip looped (box 0.9 → 5 m), the last ${((afterLoop.at(-1).p.at_ms - afterLoop[0].p.at_ms) / 1000).toFixed(1)} s after the first: the lost track coasting`);
    const farPulses = judged.filter(({ truth }) => !truth || (truth.clip_ms < CLIP_MS && truth.lo - truth.allowed > WARN_M + 0.25));
    const pulseLine = ({ p, truth }) => `${at(p.at_ms)} ${p.kind} ${p.distance_m.toFixed(2)} m, truth ${truth ? `${truth.lo.toFixed(2)}–${truth.hi.toFixed(2)} m` : 'unknown'}`;
    assert.deepEqual(farPulses.map(pulseLine), [], 'no pulse while the box is truly beyond the warning distance');
    assert.ok(firstPass[0].at_ms >= pass[0].at_ms - 1000, 'pulses start as the first warning is due');
    const distanceTones = firstPass.filter((p) => p.kind === 'pulse');
    const early = median(distanceTones.slice(0, 3).map((p) => p.interval_ms));
    const late = median(distanceTones.slice(-3).map((p) => p.interval_ms));
    console.log(`[approach] pulse interval ${early} ms early → ${late} ms late; ${firstPass.filter((p) => p.kind === 'close').length} close tones`);
    assert.ok(late < early * 0.7, `the pulses quicken: ${early} → ${late} ms`);
    const closeTones = firstPass.filter((p) => p.kind === 'close');
    assert.ok(closeTones.length >= 5, 'the close tone repeats inside the close distance');
    assert.ok(closeTones.every((p) => p.distance_m <= CLOSE_M), 'the close tone only inside 1 m');
    const farClose = closeTones.filter((p) => {
      const truth = truthOfPulse(p);
      return !truth || (truth.clip_ms < CLIP_MS && truth.lo - truth.allowed > CLOSE_M);
    });
    assert.deepEqual(farClose.map((p) => p.at_ms), [], 'the close tone only while the box is truly inside 1 m');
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
