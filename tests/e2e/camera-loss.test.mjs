/**
 * A dead camera is never silent and never reassuring: with a box 2 m ahead in the fake camera,
 * the camera's track is stopped, its frames blanked, frozen and muted in turn. Each time the
 * page says so at once and urgently, says nothing about the path (no warning from a stale
 * frame, never "Path clear."), brings the camera back where it can, and says when it works
 * again — after which the box is warned of again from fresh frames.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { setUp, launch, spiedContext, openPage, spokenTimed, reports, tones, holdOrientation, waitFor, writeClip, boxAt, parseWarning } from './helpers.mjs';

const CAMERA = { height_m: 1.4, pitch_deg: 35, hfov_deg: 65 };
const QUERY = `?height=${CAMERA.height_m}&hfov=${CAMERA.hfov_deg}`;
const SAY = {
  stopped: 'The camera stopped: there are no warnings now. Sightline will say when it works again.',
  black: 'The camera sees only black: there are no warnings now. Check that nothing covers it.',
  back: 'Camera working again: warnings are back.',
  clear: 'Path clear.',
  visible: 'Sightline running again.',
};

const env = setUp({ browser: false });

/** Prints what was said, relative to `zeroMs`. */
function print(name, said, zeroMs) {
  for (const { text, at_ms, whole } of said) console.log(`[${name}] ${((at_ms - zeroMs) / 1000).toFixed(2)} s: "${text}"${whole ? '' : ' (cut off)'}`);
}

/** Runs `body(page)` with the box 2 m ahead as the camera, orientation held, Sightline started and warning. */
async function walking(name, body) {
  const { path } = writeClip(name, () => ({ camera: CAMERA, box: boxAt(2, 0), wall_y_m: 10 }));
  const browser = await launch({ clip: path });
  try {
    const context = await spiedContext(browser, { serviceWorkers: 'block' });
    const { page, errors } = await openPage(context, env.server.url + QUERY);
    const release = await holdOrientation(page, { beta: 90 - CAMERA.pitch_deg });
    await page.click('#start');
    const warned = await waitFor(async () => (await spokenTimed(page)).some((s) => parseWarning(s.text)), 15000);
    assert.ok(warned, `no warning before the camera was touched; errors: ${errors.join(' | ')}`);
    await body(page);
    await release();
    await context.close();
  } finally {
    await browser.close();
  }
}

/** What was said since `fromMs` (the page's clock). */
const saidSince = async (page, fromMs) => (await spokenTimed(page)).filter((s) => s.at_ms >= fromMs);
/** Waits until `text` has been said since `fromMs`; returns its entry or null. */
const heardSince = (page, text, fromMs, timeoutMs) =>
  waitFor(async () => (await saidSince(page, fromMs)).find((s) => s.text === text), timeoutMs, 100);
const now = (page) => page.evaluate(() => performance.now());

/**
 * Asserts the loss (at `lostAt`, the page's clock) was said within `withinMs`, urgently (the
 * failure cue), that nothing about the path was said until fresh frames were analysed again
 * (the first report after it), and that the camera's return was said.
 * @returns {Promise<{told: object, backAt: number, back: object}>}
 */
async function assertLossTold(page, name, { stoppedText, lostAt, withinMs = 1500 }) {
  const told = await heardSince(page, stoppedText, lostAt, 5000);
  assert.ok(told, `[${name}] the loss is said: ${JSON.stringify(await saidSince(page, lostAt))}`);
  assert.ok(told.at_ms - lostAt <= withinMs, `[${name}] said ${Math.round(told.at_ms - lostAt)} ms after the loss: ${JSON.stringify(await saidSince(page, lostAt - 5000))}`);
  const failureTone = (await tones(page)).some((s) => s.kind === 'failure' && s.at_ms >= lostAt);
  assert.ok(failureTone, `[${name}] with the failure cue`);
  return told;
}

/** Asserts the camera came back (reports again, and said), and nothing about the path was said in between. */
async function assertBack(page, name, told) {
  const first = await waitFor(async () => (await reports(page)).find((r) => r.arrived_ms > told.at_ms), 12000, 100);
  assert.ok(first, `[${name}] fresh frames are analysed again`);
  const back = await heardSince(page, SAY.back, told.at_ms, 15000);
  assert.ok(back, `[${name}] the return is said: ${JSON.stringify(await saidSince(page, told.at_ms))}`);
  const between = (await saidSince(page, told.at_ms)).filter((s) => s.at_ms < first.arrived_ms);
  assert.ok(!between.some((s) => parseWarning(s.text) || s.text === SAY.clear), `[${name}] nothing about the path while stopped: ${JSON.stringify(between)}`);
  return { backAt: first.arrived_ms, back };
}

test('the camera track stopped mid-walk: said at once, no stale warning, never "clear"; reopened, then warned again', async () => {
  await walking('camera-loss-stop', async (page) => {
    const zero = await now(page);
    const lostAt = await page.evaluate(() => {
      window.__streams.at(-1).getVideoTracks()[0].stop();
      return performance.now();
    });
    const told = await assertLossTold(page, 'track stopped', { stoppedText: SAY.stopped, lostAt });
    const { backAt, back } = await assertBack(page, 'track stopped', told);
    const again = await waitFor(async () => (await saidSince(page, backAt)).find((s) => parseWarning(s.text)), 8000, 100);
    await page.waitForTimeout(3000);
    const said = await saidSince(page, zero - 15000);
    print('track stopped', said, lostAt);
    assert.ok(!said.some((s) => s.text === SAY.clear), 'never "Path clear." (the box is still there)');
    assert.ok(again, 'the box is warned of again from fresh frames');
    console.log(
      `[track stopped] told after ${Math.round(told.at_ms - lostAt)} ms; fresh frames analysed again after ${Math.round(backAt - lostAt)} ms; ` +
        `"back" said after ${Math.round(back.at_ms - lostAt)} ms; warned again after ${Math.round(again.at_ms - lostAt)} ms`,
    );
  });
});

test('black, frozen and muted frames: each said at once, each recovery said, never "clear"', async () => {
  await walking('camera-loss-kinds', async (page) => {
    const zero = await now(page);
    // 1. Black: the track disabled (a privacy shutter, a covered lens).
    let lostAt = await page.evaluate(() => {
      window.__streams.at(-1).getVideoTracks()[0].enabled = false;
      return performance.now();
    });
    let told = await assertLossTold(page, 'black', { stoppedText: SAY.black, lostAt });
    await page.evaluate(() => {
      window.__streams.at(-1).getVideoTracks()[0].enabled = true;
    });
    await assertBack(page, 'black', told);
    // 2. Frozen: the video shows a still picture (a stream that stopped delivering frames).
    await page.waitForTimeout(2000);
    lostAt = await page.evaluate(() => {
      const canvas = Object.assign(document.createElement('canvas'), { width: 320, height: 240 });
      canvas.getContext('2d').fillRect(0, 0, 160, 120);
      document.getElementById('camera').srcObject = canvas.captureStream(0);
      return performance.now();
    });
    told = await assertLossTold(page, 'frozen', { stoppedText: SAY.stopped, lostAt });
    await assertBack(page, 'frozen (opened again)', told);
    // 3. Muted: the system took the camera (a phone call).
    await page.waitForTimeout(2000);
    lostAt = await page.evaluate(() => {
      const track = window.__streams.at(-1).getVideoTracks()[0];
      Object.defineProperty(track, 'muted', { configurable: true, get: () => true });
      track.dispatchEvent(new Event('mute'));
      return performance.now();
    });
    told = await assertLossTold(page, 'muted', { stoppedText: SAY.stopped, lostAt });
    await page.evaluate(() => {
      const track = window.__streams.at(-1).getVideoTracks()[0];
      Object.defineProperty(track, 'muted', { configurable: true, get: () => false });
      track.dispatchEvent(new Event('unmute'));
    });
    await assertBack(page, 'muted', told);
    const said = await saidSince(page, zero - 15000);
    print('black, frozen, muted', said, zero);
    assert.ok(!said.some((s) => s.text === SAY.clear), 'never "Path clear."');
  });
});

test('the page back after being hidden: the paused video plays again, no false camera alarm', async () => {
  await walking('camera-loss-hidden', async (page) => {
    const visibility = (state) =>
      page.evaluate((value) => {
        Object.defineProperty(document, 'visibilityState', { configurable: true, get: () => value });
        document.dispatchEvent(new Event('visibilitychange'));
        return performance.now();
      }, state);
    await visibility('hidden');
    await page.evaluate(() => document.getElementById('camera').pause()); // as iOS does
    await page.waitForTimeout(2500);
    const shownAt = await visibility('visible');
    assert.ok(await heardSince(page, SAY.visible, shownAt, 8000), 'said: running again');
    const playing = await waitFor(() => page.evaluate(() => !document.getElementById('camera').paused), 3000, 100);
    await page.waitForTimeout(2500);
    const said = await saidSince(page, shownAt);
    print('hidden', said, shownAt);
    assert.ok(playing, 'the video plays again');
    assert.ok(!said.some((s) => s.text === SAY.stopped || s.text === SAY.black), 'no camera alarm');
  });
});
