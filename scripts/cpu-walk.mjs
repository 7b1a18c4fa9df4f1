#!/usr/bin/env node
/**
 * What a walk costs (issue 14): the CPU time of every Chromium process over `--seconds` (20) of
 * a running session, in cores, with the learned detector loaded, for two held scenes of the
 * sample's camera (1.4 m high, pitched 35° down or `--pitch`, the default warning distance of 2.5 m): a box
 * 8 m ahead (nothing near: the calm budget) and a box 2 m ahead (something near: the detector
 * as fast as it runs). Also counts the detector frames and the reports in the window.
 *
 * (No throttled figure here: CDP's CPU throttling does not reach workers, see
 * tests/e2e/throttle.test.mjs; scripts/slow-detector.mjs slows them with cgroups instead.)
 *
 * Run after `cargo xtask build`: `node scripts/cpu-walk.mjs [--seconds 20] [--pitch 35]`.
 * Prints one JSON line per measurement. A measurement, not a test: the machine's load changes it.
 */
import { descendants } from './processes.mjs';
import { requireBuild, serveRoot, launch, spiedContext, openPage, holdOrientation, writeClip, boxAt, waitFor } from '../tests/e2e/helpers.mjs';

const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? Number(process.argv[i + 1]) : fallback;
};
const SECONDS = arg('seconds', 20);
/** The sample's camera; `--pitch` (degrees down) changes its tilt: near level, the horizon is in the frame and the detector adds its horizon tiles (6 network runs a frame instead of 2). */
const CAMERA = { height_m: 1.4, pitch_deg: arg('pitch', 35), hfov_deg: 65 };
/** Clock ticks a second of /proc's CPU times (Linux's USER_HZ). */
const TICKS_PER_S = 100;

/** CPU time (s) of every process under this one (Chromium and its helpers). */
function childrenCpuS() {
  return descendants().reduce((sum, p) => sum + p.ticks, 0) / TICKS_PER_S;
}

/**
 * Starts a session on a held scene with a box `distance_m` ahead and waits for the learned
 * detector; resolves to the page and a function that ends it all.
 */
async function session(name, distance_m, server) {
  const scene = { camera: CAMERA, box: boxAt(distance_m, 0), wall_y_m: 12 };
  const { path } = writeClip(`cpu-${name.replace(/ /g, '-')}`, () => scene);
  const browser = await launch({ clip: path });
  const context = await spiedContext(browser, { serviceWorkers: 'block' });
  await context.addInitScript(() => {
    window.__detectorFrames = [];
    window.addEventListener('sightline:detections', ({ detail }) => window.__detectorFrames.push(detail.ms));
  });
  const { page } = await openPage(context, `${server.url}?height=${CAMERA.height_m}&hfov=${CAMERA.hfov_deg}`);
  let ready = false;
  page.on('console', (m) => (ready ||= m.text().includes('Sightline detector: ready')));
  const release = await holdOrientation(page, { beta: 90 - CAMERA.pitch_deg });
  await page.click('#start');
  if (!(await waitFor(() => ready, 90000))) throw new Error(`[${name}] the learned detector never got ready`);
  const end = async () => {
    await release();
    await browser.close();
  };
  return { page, end };
}

async function measure(name, distance_m, server) {
  const { page, end } = await session(name, distance_m, server);
  try {
    await page.waitForTimeout(3000);
    const counts = () => page.evaluate(() => ({ frames: window.__detectorFrames.length, reports: window.__reports.length }));
    const before = { cpu: childrenCpuS(), at: performance.now(), ...(await counts()) };
    await page.waitForTimeout(SECONDS * 1000);
    const after = { cpu: childrenCpuS(), at: performance.now(), ...(await counts()) };
    const times = await page.evaluate((n) => window.__detectorFrames.slice(-n), after.frames - before.frames);
    const wallS = (after.at - before.at) / 1000;
    const sorted = [...times].sort((a, b) => a - b);
    return {
      scene: name,
      pitch_deg: CAMERA.pitch_deg,
      box_m: distance_m,
      seconds: Number(wallS.toFixed(1)),
      cores: Number(((after.cpu - before.cpu) / wallS).toFixed(2)),
      detector_frames_per_s: Number(((after.frames - before.frames) / wallS).toFixed(2)),
      detector_frame_ms_median: sorted.length ? Math.round(sorted[Math.floor(sorted.length / 2)]) : null,
      reports_per_s: Number(((after.reports - before.reports) / wallS).toFixed(1)),
    };
  } finally {
    await end();
  }
}

requireBuild();
const server = await serveRoot();
try {
  for (const [name, d] of [['nothing near', 8], ['box near', 2]]) console.log(JSON.stringify(await measure(name, d, server)));
} finally {
  await server.close();
}
