/**
 * Failure is audible: each way Sightline can fail is said aloud (or, when the voice is what
 * failed, written for the screen reader and toned) in plain words with what still works, and
 * the page never goes silent while it looks as if it were running.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  setUp, launch, spiedContext, openPage, spoken, reports, tones, live, waitFor, writeClip, boxAt, parseWarning,
} from './helpers.mjs';
import { MESSAGES } from '../../web/js/messages.js';

const CAMERA = { height_m: 1.4, pitch_deg: 35, hfov_deg: 65 };
const SAY = {
  denied: 'Camera permission refused. Sightline cannot warn of obstacles without the camera. Allow the camera for this page, then tap Start.',
  noPose: "No orientation from the phone's motion sensors, so Sightline cannot measure distances and will not warn. It will say when they work again.",
  motionDenied: 'Motion permission refused, so Sightline cannot measure distances and will not warn. Allow motion access for this site, then tap Start again.',
  crashed: 'Obstacle detection stopped after an error. Restarting.',
  stalled: 'Obstacle detection stopped. Restarting.',
  gaveUp: 'Obstacle detection failed and has stopped: there are no warnings now. Tap Start to try again.',
  speechFailed: "The app's voice is not working. Warnings now come as tones and vibration, and as text for a screen reader.",
  hidden: 'Sightline paused: no warnings while the screen is off or another app is in front.',
  visible: 'Sightline running again.',
  noWakeLock: 'This phone may turn the screen off, and that pauses Sightline: set a longer screen timeout.',
  stopped: 'Sightline stopped.',
  detectorOut: 'The object detector could not run on this phone: warnings still come, but will not name objects or find far ones.',
};

const env = setUp();
/** The fake camera's clip for the runs that need one: a box 2 m ahead (rendered once). */
let still = null;
const stillClip = () => (still ??= writeClip('failure-box-2m', () => ({ camera: CAMERA, box: boxAt(2, 0), wall_y_m: 10 })).path);

/** Prints what was said (and written for the screen reader) in a run. */
async function print(name, page) {
  for (const text of await spoken(page)) console.log(`[${name}] spoken: "${text}"`);
  for (const { region, text } of await live(page)) console.log(`[${name}] ${region}: "${text}"`);
}

/** Waits until `text` has been said (true) or `timeoutMs` passes (false). */
const heard = (page, text, timeoutMs) => waitFor(async () => (await spoken(page)).includes(text), timeoutMs, 100);

/** Runs `body(page)` in a fresh spied context of `on` (a browser), opened at `query`. */
async function inPage(on, query, body, spy = {}) {
  const context = await spiedContext(on, { serviceWorkers: 'block' }, spy);
  try {
    const { page } = await openPage(context, `${env.server.url}${query}`);
    await body(page);
  } finally {
    await context.close();
  }
}

test('camera permission refused: said, with what to do; back to the start screen', async () => {
  const refusing = await launch({ clip: stillClip(), fakeUi: false });
  try {
    await inPage(refusing, '?height=1.4', async (page) => {
      await page.click('#start');
      const said = await heard(page, SAY.denied, 10000);
      await print('camera denied', page);
      assert.ok(said, 'the refusal is spoken');
      assert.equal(await page.textContent('#start'), 'Start');
      assert.ok((await tones(page)).some((s) => s.kind === 'failure'), 'and toned');
    });
  } finally {
    await refusing.close();
  }
});

test('no orientation (a desktop): said once after a grace period; no warning and no "clear"', async () => {
  const camera = await launch({ clip: stillClip() });
  try {
    await inPage(camera, '?height=1.4&hfov=65', async (page) => {
      await page.click('#start');
      const said = await heard(page, SAY.noPose, 8000);
      await page.waitForTimeout(3000);
      await print('no orientation', page);
      assert.ok(said, 'the missing sensors are spoken');
      const all = await spoken(page);
      assert.equal(all.filter((t) => t === SAY.noPose).length, 1, 'once');
      assert.ok(!all.some((t) => parseWarning(t) || t === 'Path clear.'), 'no distances, and never "clear"');
      assert.ok((await reports(page)).every((r) => r.status === 'no_pose'));
    });
  } finally {
    await camera.close();
  }
});

test('motion permission refused (iOS): said at start', async () => {
  const camera = await launch({ clip: stillClip() });
  try {
    await inPage(
      camera,
      '?height=1.4&hfov=65',
      async (page) => {
        await page.click('#start');
        const said = await heard(page, SAY.motionDenied, 8000);
        await page.waitForTimeout(2500);
        await print('motion denied', page);
        assert.ok(said);
        assert.ok(!(await spoken(page)).includes(SAY.noPose), 'not said twice in other words');
      },
      { motion: 'denied' },
    );
  } finally {
    await camera.close();
  }
});

test('the engine throwing mid-run: said, rebuilt, and reports come back', async () => {
  await inPage(env.browser, '?source=sample', async (page) => {
    await page.click('#start');
    assert.ok(await waitFor(async () => (await reports(page)).length > 3, 15000), 'running');
    // Poison the running worker: its next frame carries a time that is not a number, and the
    // core throws InvalidTime. The rebuilt worker is a fresh one, without the poison.
    const worker = page.workers().find((w) => w.url().endsWith('/worker.js'));
    await worker.evaluate(() => {
      const handle = self.onmessage;
      self.onmessage = (event) => handle(event.data.type === 'frame' ? { data: { ...event.data, t_ms: Number.NaN } } : event);
    });
    const said = await heard(page, SAY.crashed, 5000);
    const before = (await reports(page)).length;
    const back = await waitFor(async () => (await reports(page)).length > before + 3, 10000);
    await print('engine crash', page);
    assert.ok(said, 'the crash is spoken');
    assert.ok(back, 'the rebuilt engine reports again');
    assert.ok((await page.textContent('#state')).includes(MESSAGES.en['error.InvalidTime']), 'the detail is shown, in words, not spoken');
    assert.equal(await page.textContent('#start'), 'Stop', 'still running');
  });
});

test('an engine that cannot load is spoken, restarted, then given up on', async () => {
  const context = await spiedContext(env.browser, { serviceWorkers: 'block' });
  await context.route('**/sightline_web_bg.wasm', (route) => route.abort());
  const { page } = await openPage(context, `${env.server.url}?source=sample`);
  await page.click('#start');
  const gaveUp = await heard(page, SAY.gaveUp, 20000);
  await print('cannot load', page);
  assert.ok((await spoken(page)).includes(SAY.crashed));
  assert.ok(gaveUp, 'gives up after repeated failures');
  assert.equal(await page.textContent('#start'), 'Start', 'back to the start screen');
  await context.close();
});

test('reports that stop for over a second are spoken and the engine rebuilt', async () => {
  await inPage(env.browser, '?source=sample', async (page) => {
    await page.click('#start');
    assert.ok(await waitFor(async () => (await reports(page)).length > 0, 15000), 'running');
    // Freeze the sample's frames: the recording's PNGs stop decoding, so no frame reaches the engine.
    await page.evaluate(() => {
      window.createImageBitmap = () => new Promise(() => {});
    });
    const stalled = await heard(page, SAY.stalled, 5000);
    await print('watchdog', page);
    assert.ok(stalled, 'the stall is spoken');
  });
});

test('no voice: the failure goes to the screen reader and is toned; then everything does', async () => {
  // Headless Chromium has no voices: its speechSynthesis fails every utterance, as a phone
  // without a speech engine does.
  await inPage(
    env.browser,
    '?source=sample',
    async (page) => {
      await page.click('#start');
      const written = await waitFor(async () => (await live(page)).some((l) => parseWarning(l.text)), 20000);
      await print('no voice', page);
      const regions = await live(page);
      assert.equal(regions.find((l) => l.region === 'live-assertive')?.text, SAY.speechFailed, 'the failure, urgently');
      assert.ok(regions.some((l) => l.text === 'Starting Sightline.'), 'what the voice could not say is written');
      assert.ok(written, 'warnings are written for the screen reader');
      assert.equal((await spoken(page)).length, 1, 'the voice was tried once');
      const sounds = await tones(page);
      assert.equal(sounds[0].kind, 'failure', 'the failure is toned');
      assert.ok(sounds.some((s) => s.kind === 'pulse' || s.kind === 'close'), 'tones take over');
    },
    { speech: 'native' },
  );
});

test('the page hidden: said, processing paused (no alarms), resumed when visible', async () => {
  await inPage(env.browser, '?source=sample', async (page) => {
    await page.click('#start');
    assert.ok(await waitFor(async () => (await reports(page)).length > 3, 15000), 'running');
    const visibility = (state) =>
      page.evaluate((value) => {
        Object.defineProperty(document, 'visibilityState', { configurable: true, get: () => value });
        document.dispatchEvent(new Event('visibilitychange'));
      }, state);
    await visibility('hidden');
    const paused = await heard(page, SAY.hidden, 3000);
    await page.waitForTimeout(500);
    const whileHidden = (await reports(page)).length;
    await page.waitForTimeout(2500);
    assert.ok((await reports(page)).length <= whileHidden + 1, 'no frames processed while hidden');
    await visibility('visible');
    const resumed = await heard(page, SAY.visible, 8000);
    const back = await waitFor(async () => (await reports(page)).length > whileHidden + 3, 5000);
    await print('hidden', page);
    assert.ok(paused, 'the pause is spoken');
    assert.ok(resumed && back, 'resumed');
    assert.ok(!(await spoken(page)).includes(SAY.stalled), 'no watchdog alarm while hidden');
  });
});

test('a learned detector that cannot load: said once, and the warnings go on without it', async () => {
  const context = await spiedContext(env.browser, { serviceWorkers: 'block' });
  try {
    await context.route('**/sightline_web_ssd_bg.wasm', (route) => route.abort());
    const { page } = await openPage(context, `${env.server.url}?source=sample`);
    await page.click('#start');
    const said = await heard(page, SAY.detectorOut, 20000);
    const warned = await waitFor(async () => (await spoken(page)).some((t) => parseWarning(t)), 20000, 100);
    await print('no detector', page);
    assert.ok(said, 'the loss of the detector is spoken');
    assert.ok(warned, 'warnings are still spoken');
    assert.equal((await spoken(page)).filter((t) => t === SAY.detectorOut).length, 1, 'once');
  } finally {
    await context.close();
  }
});

test('the screen wake lock refused: said once, and Sightline runs on', async () => {
  await inPage(
    env.browser,
    '?source=sample',
    async (page) => {
      await page.click('#start');
      const said = await heard(page, SAY.noWakeLock, 8000);
      await print('no wake lock', page);
      assert.ok(said);
      assert.ok(await waitFor(async () => (await reports(page)).length > 0, 15000), 'runs on');
      assert.equal((await spoken(page)).filter((t) => t === SAY.noWakeLock).length, 1, 'once');
    },
    { wakeLock: 'refused' },
  );
});

test('Stop releases the camera and says so', async () => {
  const camera = await launch({ clip: stillClip() });
  try {
    await inPage(camera, '?height=1.4&hfov=65', async (page) => {
      await page.click('#start');
      assert.ok(await waitFor(async () => (await reports(page)).length > 0, 10000), 'running');
      await page.click('#start');
      const said = await heard(page, SAY.stopped, 3000);
      const released = await page.evaluate(() => ({
        tracks: window.__streams.flatMap((s) => s.getTracks()).map((t) => t.readyState),
        video: document.getElementById('camera').srcObject,
      }));
      assert.ok(said);
      assert.ok(released.tracks.length > 0 && released.tracks.every((state) => state === 'ended'), JSON.stringify(released));
      assert.equal(released.video, null);
    });
  } finally {
    await camera.close();
  }
});
