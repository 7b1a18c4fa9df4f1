#!/usr/bin/env node
/**
 * A slower phone's first name (issue 14): how long after a pedestrian comes into view the app
 * first calls it "Person", on this machine slowed `--factor` (4) times.
 *
 * CDP's CPU throttling slows only a page's main thread: Chromium refuses it in a worker
 * (tests/e2e/throttle.test.mjs), and the engine and the learned detector run in workers. So
 * here the page's main thread is throttled by CDP, and every worker thread of Chromium's
 * processes (`DedicatedWorker`) is held to 1/factor of one core by a cgroup of its own (CFS
 * quota: 10 ms periods), which slows a thread that would run flat out `factor` times, as a
 * slower core would. Needs root and the cgroup v1 `cpu` controller at /sys/fs/cgroup/cpu; it
 * says so and stops otherwise. Other threads (the compositor, the camera, V8's compilers) run
 * at full speed.
 *
 * The scene: a clip of two KITTI frames (development data, never shipped), each cut 4:3 as
 * `eval kitti --through app` cuts them: 000014 (nothing labelled within 59 m) for 8 s, then
 * 000070 (a pedestrian 6.5 m ahead, its nearest face; KITTI's level camera sees no floor
 * nearer than 6.9 m, so none nearer is in view) for 6 s, looping. Frames carry their number
 * (`stampFrame`), so each report is known to be of which. For each time the pedestrian comes
 * into view after the detector is ready, it prints the time from the first grab of its frame
 * to the first report naming a Person at its bearing (`null`: not within its 6 s), unless the
 * last report before it already had one there (a name kept from its last time in view, on
 * what the track matched meanwhile: counted as `carried`, not timed); and how long after it
 * went out of view a Person was still reported at its bearing (`kept_ms`: any Person sharing
 * any of its columns; the empty street has none).
 *
 * Run after `cargo xtask build`: `node scripts/slow-detector.mjs [--factor 4] [--seconds 60]`
 * (`--factor 1`: no slowing, for comparison). Prints one JSON line. A measurement, not a test.
 */
import { existsSync, mkdirSync, readdirSync, readFileSync, rmdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { descendants } from './processes.mjs';
import { requireBuild, serveRoot, launch, spiedContext, openPage, holdOrientation, reports, waitFor, withSensorNoise, stampFrame, recordGrabs, grabs, OUT } from '../tests/e2e/helpers.mjs';
import { KITTI, labels, cropRect, cropPixels, imageSize, columnOverlap } from '../tests/e2e/kitti-frames.mjs';
import { encodeY4m } from '../web/sample/render.mjs';

const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? Number(process.argv[i + 1]) : fallback;
};
const FACTOR = arg('factor', 4);
const SECONDS = arg('seconds', 84);
/** The clip: the empty street, then the pedestrian (frame, ms), at `FPS`. */
const EMPTY = { frame: '000014', ms: 8000 };
const PEDESTRIAN = { frame: '000070', ms: 6000 };
const FPS = 10;
/** KITTI's camera height (m). */
const HEIGHT_M = 1.65;
/** The working frame's width (pixels), to put the label's box where the reports' boxes are. */
const WORKING_W = 320;
const CGROUP = '/sys/fs/cgroup/cpu';
const PERIOD_US = 10000;

/** The worker threads of Chromium's processes: `{pid, tid}`. */
function workerThreads() {
  const threads = [];
  for (const { pid } of descendants()) {
    try {
      for (const tid of readdirSync(`/proc/${pid}/task`)) {
        const name = readFileSync(`/proc/${pid}/task/${tid}/comm`, 'utf8').trim();
        if (name.startsWith('DedicatedWorker')) threads.push({ pid, tid: Number(tid) });
      }
    } catch {
      // It ended meanwhile.
    }
  }
  return threads;
}

/** Holds threads to 1/FACTOR of a core, each in a cgroup of its own; `release()` undoes it. */
function threadHolder() {
  const held = new Map();
  return {
    hold() {
      for (const { tid } of workerThreads()) {
        if (held.has(tid)) continue;
        const dir = join(CGROUP, `sightline-slow-${tid}`);
        mkdirSync(dir, { recursive: true });
        writeFileSync(join(dir, 'cpu.cfs_period_us'), String(PERIOD_US));
        writeFileSync(join(dir, 'cpu.cfs_quota_us'), String(Math.round(PERIOD_US / FACTOR)));
        writeFileSync(join(dir, 'tasks'), String(tid));
        held.set(tid, dir);
      }
      return held.size;
    },
    release() {
      for (const [tid, dir] of held) {
        try {
          writeFileSync(join(CGROUP, 'tasks'), String(tid));
        } catch {
          // The thread ended.
        }
        try {
          rmdirSync(dir);
        } catch {
          // Still in use a moment; the kernel frees it when empty.
        }
      }
      held.clear();
    },
  };
}

/** The clip's frames: the two views, the same size, `FPS` a second; and the crop's geometry. */
async function clip(browser) {
  const [row] = labels([PEDESTRIAN.frame]);
  const file = (frame) => join(KITTI, labels([frame])[0].image);
  const size = await imageSize(browser, file(PEDESTRIAN.frame));
  const rect = cropRect(size.width, size.height, Number(row.cx_px), Number(row.cy_px));
  const [emptyRow] = labels([EMPTY.frame]);
  const emptySize = await imageSize(browser, file(EMPTY.frame));
  const emptyRect = cropRect(emptySize.width, emptySize.height, Number(emptyRow.cx_px), Number(emptyRow.cy_px));
  const views = {
    empty: await cropPixels(browser, file(EMPTY.frame), emptyRect, rect),
    pedestrian: await cropPixels(browser, file(PEDESTRIAN.frame), rect),
  };
  const frames = [];
  const count = (ms) => Math.round((ms * FPS) / 1000);
  for (let n = 0; n < count(EMPTY.ms) + count(PEDESTRIAN.ms); n++) {
    const frame = withSensorNoise(n < count(EMPTY.ms) ? views.empty : views.pedestrian, n);
    stampFrame(frame, rect.w, n);
    frames.push(frame);
  }
  mkdirSync(OUT, { recursive: true });
  const path = join(OUT, 'slow-detector.y4m');
  writeFileSync(path, encodeY4m(rect.w, rect.h, frames, FPS));
  const scale = WORKING_W / rect.w;
  const box = [Number(row.x1) - rect.x, Number(row.y1) - rect.y, Number(row.x2) - rect.x, Number(row.y2) - rect.y].map((v) => v * scale);
  const hfov = (2 * Math.atan(rect.w / 2 / Number(row.fx_px)) * 180) / Math.PI;
  return { path, box, hfov, firstPedestrianFrame: count(EMPTY.ms) };
}

/**
 * True when report `r` has a Person at the bearing of `box`: at least `share` of the narrower
 * box's columns shared (half, for a name given to the pedestrian; any, for a name kept after
 * it has gone, when no Person is there to be named).
 */
const personAt = (r, box, share = 0.5) => r.obstacles.some((o) => o.label === 'Person' && columnOverlap(o.box, box) >= share);
/** Least column share for a name kept after the pedestrian has gone: any. */
const ANY_COLUMN = Number.MIN_VALUE;

/**
 * Each time the pedestrian came into view after `readyMs`: the time from the first grab of its
 * frames to the first report naming a Person at its bearing (ms; null when none did before it
 * went out of view; 'carried' when the report before already had one); and each time it went
 * out of view, how long a Person was still reported there (ms after the first grab without it).
 */
function timings(grabbed, all, readyMs, { box, firstPedestrianFrame }) {
  const inView = (frame) => frame >= firstPedestrianFrame;
  const switches = (into) => grabbed.filter((g, i) => i > 0 && inView(g.frame) === into && inView(grabbed[i - 1].frame) !== into && g.at_ms >= readyMs);
  const next = (entry, into) => grabbed.find((g) => g.at_ms > entry.at_ms && inView(g.frame) !== into)?.at_ms ?? Infinity;
  const firstName = switches(true).map((entry) => {
    const before = all.filter((r) => r.t_ms < entry.at_ms).at(-1);
    if (before && personAt(before, box)) return 'carried';
    const leaves = next(entry, true);
    const named = all.find((r) => r.t_ms >= entry.at_ms && r.t_ms < leaves && personAt(r, box));
    return named ? Math.round(named.arrived_ms - entry.at_ms) : null;
  });
  const kept = switches(false).map((exit) => {
    const back = next(exit, false);
    const last = all.filter((r) => r.t_ms >= exit.at_ms && r.t_ms < back && personAt(r, box, ANY_COLUMN)).at(-1);
    return last ? Math.round(last.arrived_ms - exit.at_ms) : 0;
  });
  return { firstName, kept };
}

requireBuild();
if (!existsSync(join(KITTI, 'kitti_objects_gt.csv'))) throw new Error(`the shared data is missing: expected ${KITTI}`);
if (FACTOR > 1 && !existsSync(join(CGROUP, 'tasks'))) throw new Error(`no cgroup v1 cpu controller at ${CGROUP}: cannot slow the workers (run as root on Linux)`);
const server = await serveRoot();
const holder = threadHolder();
let browser = await launch();
const scene = await clip(browser);
await browser.close();
browser = await launch({ clip: scene.path });
try {
  const context = await spiedContext(browser, { serviceWorkers: 'block' });
  await recordGrabs(context);
  await context.addInitScript(() => {
    window.__detections = [];
    window.addEventListener('sightline:detections', ({ detail }) => window.__detections.push({ at_ms: performance.now(), ...detail }));
  });
  let readyMs = null;
  const { page } = await openPage(context, `${server.url}?height=${HEIGHT_M}&hfov=${scene.hfov.toFixed(3)}&warn=8`);
  page.on('console', (m) => {
    if (m.text().includes('Sightline detector: ready')) readyMs ??= true;
  });
  if (FACTOR > 1) {
    const cdp = await context.newCDPSession(page);
    await cdp.send('Emulation.setCPUThrottlingRate', { rate: FACTOR });
  }
  const release = await holdOrientation(page, { beta: 90 });
  const holding = setInterval(() => FACTOR > 1 && holder.hold(), 250);
  await page.click('#start');
  if (!(await waitFor(() => readyMs, 180000))) throw new Error('the learned detector never got ready');
  readyMs = await page.evaluate(() => performance.now());
  await page.waitForTimeout(SECONDS * 1000);
  clearInterval(holding);
  const held = FACTOR > 1 ? holder.hold() : 0;
  const all = await reports(page);
  const grabbed = await grabs(page);
  await release();
  const { firstName, kept } = timings(grabbed, all, readyMs, scene);
  if (process.env.SLOW_DETECTOR_DUMP) {
    const detections = await page.evaluate(() => window.__detections);
    writeFileSync(process.env.SLOW_DETECTOR_DUMP, JSON.stringify({ all, grabbed, readyMs, scene, detections }));
  }
  const named = firstName.filter((t) => typeof t === 'number').sort((a, b) => a - b);
  console.log(
    JSON.stringify({
      factor: FACTOR,
      worker_threads_held: held,
      seconds: SECONDS,
      pedestrian: `${PEDESTRIAN.frame} at 6.49 m`,
      comes_into_view: firstName.length,
      carried: firstName.filter((t) => t === 'carried').length,
      named: named.length,
      first_name_ms: firstName,
      median_first_name_ms: named.length ? named[Math.floor(named.length / 2)] : null,
      kept_ms: kept,
    }),
  );
} finally {
  holder.release();
  await browser.close();
  await server.close();
}
