/**
 * Shared set-up of the browser tests: a static server over the repo root, Debian's Chromium
 * driven by playwright-core, speech captured by replacing `speechSynthesis.speak`, reports
 * captured from the page's `sightline:report` events, orientation through CDP, and fake-camera
 * clips rendered by the sample's independent renderer.
 */
import { mkdirSync, writeFileSync, existsSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { startServer } from '../../web/tools/serve.mjs';
import { renderFrame, encodeY4m, truthOf, pixelCamera } from '../../web/sample/render.mjs';
import { encodePng } from '../../web/sample/png.mjs';

export const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
export const OUT = join(ROOT, 'tests/e2e/out');
export const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';

/** Fails early, with the fix, when `cargo xtask build` has not run. */
export function requireBuild() {
  for (const file of ['web/pkg/sightline_web_bg.wasm', 'web/pkg/precache.js', 'web/sample/walk/recording.json']) {
    if (!existsSync(join(ROOT, file))) throw new Error(`${file} is missing: run \`cargo xtask build\` first`);
  }
}

/** Serves the repo root on 127.0.0.1 at a free port. */
export function serveRoot() {
  return startServer({ root: ROOT, port: 0, host: '127.0.0.1' });
}

/**
 * Launches Chromium; with `clip`, a fake camera plays that `.y4m` (absolute path).
 * @param {{clip?: string}} [options]
 */
export function launch({ clip } = {}) {
  const args = ['--use-fake-ui-for-media-stream', '--autoplay-policy=no-user-gesture-required'];
  if (clip) args.push('--use-fake-device-for-media-stream', `--use-file-for-fake-video-capture=${clip}`);
  return chromium.launch({ executablePath: CHROMIUM, args });
}

/**
 * Runs in the page before its scripts: records every utterance (firing `start`/`end` as a
 * voice would; headless Chromium has none) and every report.
 */
function pageSpy() {
  window.__spoken = [];
  window.__cancels = 0;
  window.__reports = [];
  const synth = window.speechSynthesis;
  synth.speak = (utterance) => {
    window.__spoken.push({ text: utterance.text, at_ms: performance.now() });
    setTimeout(() => {
      utterance.dispatchEvent(new Event('start'));
      setTimeout(() => utterance.dispatchEvent(new Event('end')), 30);
    }, 0);
  };
  synth.cancel = () => {
    window.__cancels += 1;
  };
  window.addEventListener('sightline:report', (event) => {
    window.__reports.push(event.detail.report);
    if (window.__reports.length > 400) window.__reports.shift();
  });
}

/** A new context whose pages have the speech and report spies. */
export async function spiedContext(browser, options = {}) {
  const context = await browser.newContext(options);
  await context.addInitScript(pageSpy);
  return context;
}

/** Everything the page has said so far. */
export const spoken = (page) => page.evaluate(() => window.__spoken.map((s) => s.text));

/** The reports seen so far. */
export const reports = (page) => page.evaluate(() => window.__reports);

/**
 * Keeps the emulated device orientation fresh: Chromium fires `deviceorientation` only when
 * the reading changes, and the core treats samples older than 500 ms as stale, so the
 * heading (alpha, which does not affect distances) alternates between 0 and 1 degree.
 * @returns {Promise<() => Promise<void>>} stops it
 */
export async function holdOrientation(page, { beta, gamma = 0 }) {
  const cdp = await page.context().newCDPSession(page);
  let alpha = 0;
  const send = () => cdp.send('DeviceOrientation.setDeviceOrientationOverride', { alpha, beta, gamma }).catch(() => {});
  await send();
  const timer = setInterval(() => {
    alpha = alpha === 0 ? 1 : 0;
    send();
  }, 100);
  return async () => {
    clearInterval(timer);
    await cdp.detach().catch(() => {});
  };
}

/** Polls `probe` until it returns a truthy value or `timeoutMs` passes (then returns null). */
export async function waitFor(probe, timeoutMs, everyMs = 200) {
  const end = Date.now() + timeoutMs;
  for (;;) {
    const value = await probe();
    if (value) return value;
    if (Date.now() > end) return null;
    await new Promise((ok) => setTimeout(ok, everyMs));
  }
}

/** The distance (metres) and direction in a warning phrase, or null for other phrases. */
export function parseWarning(text) {
  const match = /^Obstacle, (under 1|[\d.]+) metres?, (left|ahead|right)/.exec(text);
  if (!match) return null;
  return { distance_m: match[1] === 'under 1' ? 0.5 : Number(match[1]), direction: match[2] };
}

/** The direction word the core uses for a bearing (±10° is ahead). */
export const directionOf = (bearingDeg) => (bearingDeg < -10 ? 'left' : bearingDeg > 10 ? 'right' : 'ahead');

/**
 * Renders a still scene as a `.y4m` clip (a few identical frames; Chromium loops it) and
 * returns its path and the truth. Beside it, the same scene at the working size as a
 * recording folder (`out/NAME/`), so a failure can be replayed natively with
 * `sightline replay tests/e2e/out/NAME`.
 */
export function writeClip(name, scene, width = 640, height = 480) {
  mkdirSync(OUT, { recursive: true });
  const rgba = renderFrame(scene, width, height, 2);
  const path = join(OUT, `${name}.y4m`);
  writeFileSync(path, encodeY4m(width, height, [rgba, rgba, rgba]));
  const truth = truthOf(scene);
  writeStillRecording(join(OUT, name), scene, truth);
  return { path, truth };
}

/** A 2 s recording of a still scene at 320 × 240 (10 fps, samples every 50 ms). */
function writeStillRecording(dir, scene, truth, width = 320, height = 240) {
  mkdirSync(dir, { recursive: true });
  writeFileSync(join(dir, 'frame_0000.png'), encodePng(width, height, renderFrame(scene, width, height, 2)));
  const { f } = pixelCamera(width, height, scene.camera.hfov_deg);
  const frames = [];
  const orientation = [];
  for (let t_ms = 0; t_ms < 2000; t_ms += 50) {
    if (t_ms % 100 === 0) frames.push({ t_ms, file: 'frame_0000.png' });
    orientation.push({
      t_ms,
      screen_angle_deg: 0,
      reading: { kind: 'euler', alpha_deg: 0, beta_deg: 90 - scene.camera.pitch_deg, gamma_deg: 0 },
    });
  }
  const recording = {
    format: 'sightline-recording',
    version: 1,
    description: `e2e still scene: ${JSON.stringify(scene)}`,
    config: {
      width_px: width,
      height_px: height,
      camera: { focal_per_long_side: f / Math.max(width, height), principal_point_rel: [0.5, 0.5], calibrated: true, focal_rel_sigma: 0.02 },
      camera_height_m: scene.camera.height_m,
      warn: { warn_distance_m: 5, close_distance_m: 1, repeat_interval_ms: 4000 },
    },
    frames,
    orientation,
    truth: frames.map(({ t_ms }) => ({ t_ms, ...truth })),
  };
  writeFileSync(join(dir, 'recording.json'), `${JSON.stringify(recording, null, 1)}\n`);
}

/** A box of the sample's size whose nearest footprint point is `distance_m` away at `bearing_deg`. */
export function boxAt(distance_m, bearing_deg) {
  const box = (r) => ({
    x_m: r * Math.sin((bearing_deg * Math.PI) / 180),
    y_near_m: r * Math.cos((bearing_deg * Math.PI) / 180) - 0.2,
    width_m: 0.6,
    depth_m: 0.4,
    height_m: 0.8,
  });
  // Bisection on the centre's range r: the truth grows with r.
  let lo = distance_m;
  let hi = distance_m + 1;
  for (let i = 0; i < 60; i++) {
    const mid = (lo + hi) / 2;
    const { distance_m: d } = truthOf({ camera: { x_m: 0, y_m: 0 }, box: box(mid) });
    if (d < distance_m) lo = mid;
    else hi = mid;
  }
  return box((lo + hi) / 2);
}
