/**
 * A slow phone: the sample recording under CDP CPU throttling ×6. Sightline runs on, the
 * watchdog never gives up, warnings are still spoken, and the gaps between reports are printed.
 * CDP slows only the page's main thread: Chromium refuses `Emulation.setCPUThrottlingRate` in a
 * worker ("Operation is only supported for pages, not workers"), so the engine and the learned
 * detector run at full speed here. What is slowed is the page: the frame grabs and copies, the
 * messages, the feedback and the speech. The test asks each worker anyway and prints how many
 * accepted, so that a Chromium that starts to allow it shows. `THROTTLE_SECONDS` (default 20; the run is 60) sets how
 * long.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { setUp, spiedContext, openPage, spoken, reports, waitFor, parseWarning } from './helpers.mjs';

const SECONDS = Number(process.env.THROTTLE_SECONDS ?? 20);
const RATE = 6;
const GAVE_UP = 'Obstacle detection failed and has stopped: there are no warnings now. Tap Start to try again.';
const STALLED = 'Obstacle detection stopped. Restarting.';

const env = setUp();

/**
 * Throttles the page's main thread through CDP, and asks every worker it starts to be
 * throttled too (workers are attached to as they appear; see the top of the file).
 * @returns {Promise<{workers: () => number, throttled: () => number}>} how many workers were
 *   asked, and how many accepted
 */
async function throttle(page) {
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Emulation.setCPUThrottlingRate', { rate: RATE });
  let workers = 0;
  let throttled = 0;
  const THROTTLE_ID = 1;
  cdp.on('Target.receivedMessageFromTarget', ({ message }) => {
    const reply = JSON.parse(message);
    if (reply.id === THROTTLE_ID && !reply.error) throttled += 1;
  });
  cdp.on('Target.attachedToTarget', async ({ sessionId, targetInfo }) => {
    if (targetInfo.type !== 'worker') return;
    const message = (id, method, params) => JSON.stringify({ id, method, params });
    await cdp.send('Target.sendMessageToTarget', { sessionId, message: message(THROTTLE_ID, 'Emulation.setCPUThrottlingRate', { rate: RATE }) }).catch(() => {});
    await cdp.send('Target.sendMessageToTarget', { sessionId, message: message(2, 'Runtime.runIfWaitingForDebugger', {}) }).catch(() => {});
    workers += 1;
  });
  await cdp.send('Target.setAutoAttach', { autoAttach: true, waitForDebuggerOnStart: true, flatten: false }).catch(() => {});
  return { workers: () => workers, throttled: () => throttled };
}

/** The q-quantile of sorted numbers. */
const quantile = (sorted, q) => sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))];

test(`CPU throttled ×${RATE} for ${SECONDS} s: the watchdog never gives up, and the report gaps are measured`, async () => {
  const context = await spiedContext(env.browser, { serviceWorkers: 'block' });
  try {
    const { page } = await openPage(context, `${env.server.url}?source=sample`);
    const throttled = await throttle(page);
    await page.click('#start');
    assert.ok(await waitFor(async () => (await reports(page)).length > 0, 30000), 'reports come');
    const startMs = await page.evaluate(() => performance.now());
    const arrivals = [];
    const end = Date.now() + SECONDS * 1000;
    while (Date.now() < end) {
      await page.waitForTimeout(2000);
      // The page keeps the last 600 reports: collect as they come.
      for (const r of await reports(page)) if (r.arrived_ms >= startMs && !arrivals.includes(r.arrived_ms)) arrivals.push(r.arrived_ms);
    }
    arrivals.sort((a, b) => a - b);
    const gaps = arrivals.slice(1).map((t, i) => t - arrivals[i]).sort((a, b) => a - b);
    const said = await spoken(page);
    const restarts = said.filter((t) => t === STALLED || t.startsWith('Obstacle detection stopped after')).length;
    console.log(
      `[throttled ×${RATE}] ${SECONDS} s, main thread throttled, ${throttled.throttled()} of ${throttled.workers()} workers: ${arrivals.length} reports; gaps (ms) ` +
        `median ${Math.round(quantile(gaps, 0.5))}, p90 ${Math.round(quantile(gaps, 0.9))}, p99 ${Math.round(quantile(gaps, 0.99))}, max ${Math.round(gaps.at(-1))}; ` +
        `${restarts} restarts; ${said.filter((t) => parseWarning(t)).length} warnings spoken`,
    );
    for (const text of new Set(said)) console.log(`[throttled ×${RATE}] spoken (${said.filter((t) => t === text).length}×): "${text}"`);
    assert.ok(!said.includes(GAVE_UP), 'the watchdog never gave up');
    assert.equal(await page.textContent('#start'), 'Stop', 'still running');
    assert.ok(said.some((t) => parseWarning(t)), 'warnings are still spoken');
  } finally {
    await context.close();
  }
});
