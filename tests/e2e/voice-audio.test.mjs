/**
 * A stuck voice and paused sound are noticed. Chrome on Android can accept an utterance and
 * never start, end or fail it: the page tries once more, then hands over to the live regions
 * and the pulses, saying so there with the failure cue, and the obstacle reaches the user in
 * words within 2 s. With the tones as the only channel, a sound the phone paused (an
 * `AudioContext` suspended, as iOS does after a call) is said, and brought back by a tap.
 * All on the sample recording.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { setUp, spiedContext, openPage, spokenTimed, reports, tones, live, waitFor, parseWarning } from './helpers.mjs';

const SAY = {
  speechFailed: "The app's voice is not working. Warnings now come as tones and vibration, and as text for a screen reader.",
  tonesPaused: 'The phone paused the sound, so there are no tones now. Tap the screen to bring them back.',
  tonesBack: 'Tones working again.',
};

const env = setUp();

async function inPage(query, body, spy = {}) {
  const context = await spiedContext(env.browser, { serviceWorkers: 'block' }, spy);
  try {
    const { page } = await openPage(context, `${env.server.url}${query}`);
    await body(page);
  } finally {
    await context.close();
  }
}

/** Prints what was said and written, relative to `zeroMs`. */
async function print(name, page, zeroMs) {
  const lines = [
    ...(await spokenTimed(page)).map((s) => ({ at: s.at_ms, line: `spoken "${s.text}"` })),
    ...(await live(page)).map((l) => ({ at: l.at_ms, line: `${l.region} "${l.text}"` })),
  ].sort((a, b) => a.at - b.at);
  for (const { at, line } of lines) console.log(`[${name}] ${((at - zeroMs) / 1000).toFixed(2)} s: ${line}`);
}

/**
 * True once the reports after `fromMs` hold a stretch of at least `holdMs` in which every report
 * is `ok` and holds no obstacle within `reachM` (the sample's warning distance, 2.5 m, plus the
 * 0.5 m the page keeps as a margin).
 */
function outOfReachSince(all, fromMs, reachM = 3, holdMs = 1000) {
  let since = null;
  for (const r of all.filter((r) => r.arrived_ms > fromMs)) {
    const clear = r.status === 'ok' && !r.obstacles.some((o) => o.distance_m <= reachM);
    since = clear ? (since ?? r.arrived_ms) : null;
    if (since !== null && r.arrived_ms - since >= holdMs) return true;
  }
  return false;
}

/** The first report holding an obstacle within the sample's warning distance (2.5 m), after `fromMs`. */
const firstObstacleReport = async (page, fromMs) =>
  (await reports(page)).find((r) => r.arrived_ms >= fromMs && r.obstacles.some((o) => o.distance_m <= 2.5));

test('a voice stuck from the start: the obstacle is written for the screen reader within 2 s, the hand-over said and toned', async () => {
  await inPage(
    '?source=sample',
    async (page) => {
      await page.click('#start');
      const zero = await page.evaluate(() => performance.now());
      const written = await waitFor(async () => (await live(page)).find((l) => parseWarning(l.text)), 25000, 100);
      const first = await firstObstacleReport(page, 0);
      await print('stuck from the start', page, zero);
      assert.ok(written && first, 'the obstacle is put into words');
      const regions = await live(page);
      assert.equal(regions.find((l) => l.region === 'live-assertive')?.text, SAY.speechFailed, 'the hand-over, urgently');
      assert.ok((await tones(page)).some((s) => s.kind === 'failure'), 'with the failure cue');
      const tries = (await spokenTimed(page)).filter((s) => s.text === 'Starting Sightline.').length;
      assert.equal(tries, 2, 'the voice was given a second try');
      console.log(`[stuck from the start] the obstacle in words ${Math.round(written.at_ms - first.arrived_ms)} ms after the first report holding it`);
      assert.ok(written.at_ms - first.arrived_ms <= 2000);
    },
    { speech: 'stuck' },
  );
});

test('a voice that gets stuck mid-walk, on a warning: the warning is written within 2 s of its report', async () => {
  await inPage('?source=sample', async (page) => {
    await page.click('#start');
    // Run until the voice has said a warning and the box has then gone out of reach (the sample
    // loops), then make the voice stuck: the next warning is the one that gets stuck. Out of
    // reach is read from the reports, not from "Path clear.": on a loaded machine the page
    // rightly withholds "clear" when reports come more than 1 s apart.
    const warned = await waitFor(async () => (await spokenTimed(page)).find((s) => parseWarning(s.text) && s.whole), 25000);
    assert.ok(warned, 'a warning spoken');
    assert.ok(await waitFor(async () => outOfReachSince(await reports(page), warned.at_ms), 30000, 100), 'the box went out of reach');
    const stuckAt = await page.evaluate(() => {
      window.__voiceStuck = true;
      return performance.now();
    });
    const written = await waitFor(async () => (await live(page)).find((l) => l.at_ms > stuckAt && parseWarning(l.text)), 25000, 100);
    const first = await firstObstacleReport(page, stuckAt);
    await print('stuck mid-walk', page, stuckAt);
    assert.ok(written && first, 'the warning is put into words');
    console.log(`[stuck mid-walk] the obstacle in words ${Math.round(written.at_ms - first.arrived_ms)} ms after the first report holding it`);
    assert.ok(written.at_ms - first.arrived_ms <= 2000);
    assert.ok((await live(page)).some((l) => l.region === 'live-assertive' && l.text === SAY.speechFailed));
  });
});

test('tones only, and the phone pauses the sound: said; a tap brings the tones back, and that is said', async () => {
  await inPage('?output=tones&source=sample', async (page) => {
    await page.click('#start');
    assert.ok(await waitFor(async () => (await tones(page)).some((s) => s.kind === 'pulse' || s.kind === 'close'), 25000), 'pulses');
    const pausedAt = await page.evaluate(async () => {
      await window.__audioContexts[0].suspend();
      return performance.now();
    });
    const told = await waitFor(async () => (await spokenTimed(page)).find((s) => s.at_ms > pausedAt && s.text === SAY.tonesPaused), 3000, 100);
    await page.mouse.click(5, 5);
    // Said after the pause's message ends (it is a failure; this is a note).
    const back = await waitFor(async () => (await spokenTimed(page)).find((s) => s.at_ms > pausedAt && s.text === SAY.tonesBack), 9000, 100);
    const running = await page.evaluate(() => window.__audioContexts[0].state);
    await print('sound paused', page, pausedAt);
    assert.ok(told, 'the pause is said');
    assert.ok(told.at_ms - pausedAt <= 1500, `${Math.round(told.at_ms - pausedAt)} ms after`);
    assert.equal(running, 'running', 'a tap resumed it');
    assert.ok(back, 'and that is said');
  });
});
