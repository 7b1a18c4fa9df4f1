/**
 * Shared set-up of the browser tests: a static server over the repo root, Debian's Chromium
 * driven by playwright-core, speech captured by replacing `speechSynthesis.speak` with a
 * simulated voice, the live regions, sounds and reports recorded, orientation through CDP,
 * and fake-camera clips (still or moving) rendered by the sample's independent renderer.
 */
import { mkdirSync, writeFileSync, existsSync, readdirSync, unlinkSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { before, after } from 'node:test';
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
 * The set-up most test files share, as `before`/`after` hooks of the file: checks the build,
 * serves the repo root and, unless `browser` is false, launches one Chromium without a camera.
 * @returns {{server: object|null, browser: import('playwright-core').Browser|null}} filled in
 *   before the first test; a test may close the server and set it to null
 */
export function setUp({ browser = true } = {}) {
  const env = { server: null, browser: null };
  before(async () => {
    requireBuild();
    env.server = await serveRoot();
    if (browser) env.browser = await launch();
  });
  after(async () => {
    await env.browser?.close();
    await env.server?.close();
  });
  return env;
}

/**
 * Launches Chromium; with `clip`, a fake camera plays that `.y4m` (absolute path). Without
 * `fakeUi` the camera permission prompt is answered "deny", as by a user refusing it.
 * @param {{clip?: string, fakeUi?: boolean}} [options]
 */
export function launch({ clip, fakeUi = true } = {}) {
  const args = ['--autoplay-policy=no-user-gesture-required'];
  if (fakeUi) args.push('--use-fake-ui-for-media-stream');
  if (clip) args.push('--use-fake-device-for-media-stream', `--use-file-for-fake-video-capture=${clip}`);
  return chromium.launch({ executablePath: CHROMIUM, args });
}

/** The simulated voice's speed (ms a character): about a real voice's at rate 1.1. */
export const SPY_MS_PER_CHAR = 55;

/**
 * Runs in the page before its scripts and records what the user would hear and feel:
 * - `__spoken`: every `speechSynthesis.speak` (text, time). With `speech: 'spy'` a simulated
 *   voice takes `msPerChar` a character and fires `start`/`end` (headless Chromium has no
 *   voice), marking the utterances said to the end `whole`; `cancel()` cuts the one being
 *   said off with an `interrupted` error; and `__queuedBehind` counts
 *   utterances the page handed over while another was still being said; with
 *   `speech: 'native'` the browser's own (failing) speech is left to fail. Setting
 *   `window.__voiceStuck = true` (or `speech: 'stuck'`) makes the simulated voice accept
 *   utterances and never start, end or fail them, as Chrome on Android sometimes does.
 * - `__audioContexts`: every `AudioContext` the page made; `__persistCalls`: how often it
 *   asked for persistent storage.
 * - `__live`: every text written to the `aria-live` regions;
 * - `__tones`: every sound played (`sightline:tone`); `__reports`: every report (the last 600),
 *   `__firstReportMs` when the first came (`performance.now()`);
 * - `__streams`: the camera streams opened (to check they are released).
 * `motion: 'denied'` makes `DeviceOrientationEvent.requestPermission` refuse, as on iOS;
 * `wakeLock: 'refused'` makes the Screen Wake Lock request fail.
 */
function pageSpy({ speech = 'spy', motion = null, wakeLock = null, msPerChar }) {
  window.__spoken = [];
  window.__cancels = 0;
  window.__queuedBehind = 0;
  window.__reports = [];
  window.__tones = [];
  window.__live = [];
  window.__streams = [];
  window.__voiceStuck = speech === 'stuck';
  window.__audioContexts = [];
  window.__persistCalls = 0;
  const synth = window.speechSynthesis;
  const speak = synth.speak.bind(synth);
  if (speech === 'spy' || speech === 'stuck') {
    const waiting = [];
    let current = null;
    let timer = null;
    const next = () => {
      if (current || !waiting.length) return;
      current = waiting.shift();
      const utterance = current;
      utterance.dispatchEvent(new Event('start'));
      timer = setTimeout(() => {
        current = null;
        utterance.sightlineEntry.whole = true;
        utterance.dispatchEvent(new Event('end'));
        next();
      }, Math.max(300, utterance.text.length * msPerChar));
    };
    synth.speak = (utterance) => {
      utterance.sightlineEntry = { text: utterance.text, at_ms: performance.now(), whole: false };
      window.__spoken.push(utterance.sightlineEntry);
      if (window.__voiceStuck) return;
      if (current || waiting.length) window.__queuedBehind += 1;
      waiting.push(utterance);
      setTimeout(next, 0);
    };
    synth.cancel = () => {
      window.__cancels += 1;
      waiting.length = 0;
      clearTimeout(timer);
      const cut = current;
      current = null;
      if (cut) cut.dispatchEvent(Object.assign(new Event('error'), { error: 'interrupted' }));
    };
  } else {
    synth.speak = (utterance) => {
      window.__spoken.push({ text: utterance.text, at_ms: performance.now() });
      speak(utterance);
    };
  }
  const Context = window.AudioContext;
  window.AudioContext = class extends Context {
    constructor(...args) {
      super(...args);
      window.__audioContexts.push(this);
    }
  };
  if (navigator.storage?.persist) {
    const persist = navigator.storage.persist.bind(navigator.storage);
    navigator.storage.persist = () => {
      window.__persistCalls += 1;
      return persist();
    };
  }
  if (motion === 'denied') window.DeviceOrientationEvent.requestPermission = async () => 'denied';
  if (wakeLock === 'refused') navigator.wakeLock.request = () => Promise.reject(new DOMException('refused', 'NotAllowedError'));
  const getUserMedia = navigator.mediaDevices.getUserMedia.bind(navigator.mediaDevices);
  navigator.mediaDevices.getUserMedia = async (constraints) => {
    const stream = await getUserMedia(constraints);
    window.__streams.push(stream);
    return stream;
  };
  window.addEventListener('sightline:report', (event) => {
    window.__reports.push({ ...event.detail.report, arrived_ms: performance.now() });
    window.__firstReportMs ??= performance.now();
    if (window.__reports.length > 600) window.__reports.shift();
  });
  window.addEventListener('sightline:tone', (event) => {
    const { kind, interval_ms, pan, distance_m, at_ms } = event.detail;
    window.__tones.push({ kind, interval_ms, pan, distance_m, at_ms });
  });
  document.addEventListener('DOMContentLoaded', () => {
    for (const id of ['live-polite', 'live-assertive']) {
      const region = document.getElementById(id);
      new MutationObserver((mutations) => {
        for (const added of mutations.flatMap((m) => [...m.addedNodes])) {
          window.__live.push({ region: id, text: added.textContent, at_ms: performance.now() });
        }
      }).observe(region, { childList: true });
    }
  });
}

/**
 * A new context whose pages have the spies.
 * @param {import('playwright-core').Browser} browser
 * @param {object} [options] the context's options
 * @param {{speech?: 'spy'|'native'|'stuck', motion?: 'denied', wakeLock?: 'refused'}} [spy] see `pageSpy`
 */
export async function spiedContext(browser, options = {}, spy = {}) {
  const context = await browser.newContext(options);
  await context.addInitScript(pageSpy, { msPerChar: SPY_MS_PER_CHAR, ...spy });
  return context;
}

/** Everything the page has said so far. */
export const spoken = (page) => page.evaluate(() => window.__spoken.map((s) => s.text));

/** Everything said, with times (`{text, at_ms, whole}`, the page's clock). */
export const spokenTimed = (page) => page.evaluate(() => window.__spoken);

/** The reports seen so far (each with `arrived_ms`). */
export const reports = (page) => page.evaluate(() => window.__reports);

/** The sounds played so far (`{kind, interval_ms, pan, distance_m, at_ms}`). */
export const tones = (page) => page.evaluate(() => window.__tones);

/** The texts written to the aria-live regions so far (`{region, text, at_ms}`). */
export const live = (page) => page.evaluate(() => window.__live);

/** How often the page handed speech over while another utterance was still being said. */
export const queuedBehind = (page) => page.evaluate(() => window.__queuedBehind);

/**
 * Opens `url` in a new page of `context` and waits until the page is ready. The first-run
 * choice is made in the link (`output=voice`) unless the link chooses or `firstRun` is asked.
 * @returns {Promise<{page: import('playwright-core').Page, errors: string[]}>} and the page's errors
 */
export async function openPage(context, url, { firstRun = false } = {}) {
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (error) => errors.push(String(error)));
  page.on('console', (message) => message.type() === 'error' && errors.push(message.text()));
  const target = new URL(url);
  if (!firstRun && !target.searchParams.has('output')) target.searchParams.set('output', 'voice');
  await page.goto(target.href);
  await page.waitForFunction(() => /^(Ready|Bereit)\./.test(document.getElementById('state').textContent));
  return { page, errors };
}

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
  // A test that fails before it stops the timer must not keep its file running for ever (the
  // runner waits for every file): the timer does not hold the process open.
  timer.unref();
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

/**
 * The distance (metres) and direction in a warning phrase, or null for other phrases. Reads
 * today's phrases ("Obstacle, 2.5 metres, left", "Person, 1 metre, ahead") and those the
 * requested core change will say ("Obstacle, about 2 and a half metres, 11 o'clock"). Answers
 * to "what's ahead?" end with a full stop and are not warnings.
 */
export function parseWarning(text) {
  const match = /^[A-Z][\w ]*, (?:about )?(under 1|[\d.]+)( and a half)? metres?, (left|ahead|right|(\d+) o'clock)$/.exec(text);
  if (!match) return null;
  const distance_m = match[1] === 'under 1' ? 0.5 : Number(match[1]) + (match[2] ? 0.5 : 0);
  return { distance_m, direction: match[4] ? directionOfHour(Number(match[4])) : match[3] };
}

/** The side of a clock-face direction: 12 is ahead, 10 and 11 left, 1 and 2 right. */
const directionOfHour = (hour) => (hour === 12 ? 'ahead' : hour >= 9 ? 'left' : 'right');

/** The direction word the core uses for a bearing (±10° is ahead). */
export const directionOf = (bearingDeg) => (bearingDeg < -10 ? 'left' : bearingDeg > 10 ? 'right' : 'ahead');

/**
 * Renders a clip of `sceneAt(t_ms)` as a `.y4m` (Chromium's fake camera loops it) and returns
 * its path, the truth at time 0 (`truth`) and at any time of the clip (`truthAt`). Beside it,
 * the same scenes at the working size as a recording folder (`out/NAME/`: 10 fps, orientation
 * samples every 50 ms, at least 2 s), so a failure can be replayed natively with
 * `sightline replay tests/e2e/out/NAME`.
 * @param {string} name
 * @param {(t_ms: number) => object} sceneAt the scene at a time (ms from the clip's start)
 * @param {{width?: number, height?: number, fps?: number, durationMs?: number, stamp?: boolean}} [clip]
 *   size, frame rate and length (default: a still, 640 × 480 at 30 fps). A clip has at least
 *   `MIN_CLIP_FRAMES` frames, each with its own sensor noise, so that a page grabbing a frame
 *   every few camera frames never grabs the same one twice in a row (11 is prime to them). With
 *   `stamp`, each frame carries its number (see `stampFrame`) for `recordGrabs` to read.
 */
export function writeClip(name, sceneAt, { width = 640, height = 480, fps = 30, durationMs = 100, stamp = false } = {}) {
  mkdirSync(OUT, { recursive: true });
  const scenes = [];
  for (let n = 0; n < MIN_CLIP_FRAMES || (n * 1000) / fps < durationMs; n++) scenes.push(sceneAt(Math.min((n * 1000) / fps, durationMs)));
  const truthAt = (t_ms) => truthOf(sceneAt(Math.min(t_ms, durationMs)));
  // A clip this test file already wrote, frame for frame (its noise is seeded), is not
  // rendered again: the approach of each latency run took 54 s to render.
  const key = JSON.stringify([width, height, fps, durationMs, stamp, scenes]);
  const written = writtenClips.get(key);
  if (written) return { path: written, truth: truthAt(0), truthAt };
  // Each distinct scene is rendered once per size (a still clip, or a clip at the working size).
  const rendered = new Map();
  const render = (scene, w, h) => {
    const sceneKey = `${w}x${h} ${JSON.stringify(scene)}`;
    if (!rendered.has(sceneKey)) rendered.set(sceneKey, renderFrame(scene, w, h, 2));
    return rendered.get(sceneKey);
  };
  const frames = scenes.map((scene, n) => {
    const frame = withSensorNoise(render(scene, width, height), n);
    if (stamp) stampFrame(frame, width, n);
    return frame;
  });
  const path = join(OUT, `${name}.y4m`);
  writeFileSync(path, encodeY4m(width, height, frames, fps));
  writeRecording(join(OUT, name), sceneAt, Math.max(durationMs, 2000), render);
  writtenClips.set(key, path);
  return { path, truth: truthAt(0), truthAt };
}

/** The clips this process wrote, by what is in them (see `writeClip`): their paths. */
const writtenClips = new Map();

/**
 * Where a stamped frame carries its number: `STAMP.bits` blocks of `STAMP.px` × `STAMP.px`
 * pixels along the top left edge, bit 0 first, light for 1 and dark for 0 (8-pixel blocks
 * survive the camera's 4:2:0 chroma and its noise). With the tilted camera of the tests this
 * corner is floor several metres away, beyond every warning distance.
 */
const STAMP = { bits: 10, px: 8, light: 230, dark: 25 };

/**
 * Paints frame number `n` into an RGBA frame `width` pixels wide (see `STAMP`). Chromium's
 * fake camera reads a clip's frames one after another on a timer that falls behind on a busy
 * machine, so the media time of a frame does not say which frame of the clip it is: its
 * number does.
 */
export function stampFrame(rgba, width, n) {
  for (let bit = 0; bit < STAMP.bits; bit++) {
    const value = (n >> bit) & 1 ? STAMP.light : STAMP.dark;
    for (let y = 0; y < STAMP.px; y++) {
      for (let x = bit * STAMP.px; x < (bit + 1) * STAMP.px; x++) {
        const i = 4 * (y * width + x);
        rgba[i] = rgba[i + 1] = rgba[i + 2] = value;
      }
    }
  }
}

/** Fewest frames in a clip (see `writeClip`). */
const MIN_CLIP_FRAMES = 11;

/**
 * A copy of an RGBA frame with a camera sensor's noise (±2 grey levels, different in every
 * frame `n`): a live camera's frames never repeat exactly, and the page counts frames that do
 * as a frozen camera. Seeded, so that a clip is rendered the same every time.
 */
export function withSensorNoise(rgba, n) {
  const noisy = new Uint8ClampedArray(rgba);
  let state = (n + 1) * 0x9e3779b1;
  for (let i = 0; i < noisy.length; i += 4) {
    state = (Math.imul(state, 1664525) + 1013904223) >>> 0;
    const noise = (state >>> 29) - 4; // −4 … 3, centred near 0 after the camera's scaling
    noisy[i] += noise >> 1;
    noisy[i + 1] += noise >> 1;
    noisy[i + 2] += noise >> 1;
  }
  return noisy;
}

/**
 * A recording of `sceneAt` over `durationMs` at 320 × 240 (10 fps, samples every 50 ms);
 * `render(scene, width, height)` gives the RGBA frames.
 */
function writeRecording(dir, sceneAt, durationMs, render, width = 320, height = 240) {
  mkdirSync(dir, { recursive: true });
  for (const name of readdirSync(dir)) if (/^frame_\d+\.png$/.test(name)) unlinkSync(join(dir, name));
  const { camera } = sceneAt(0);
  const { f } = pixelCamera(width, height, camera.hfov_deg);
  const files = new Map(); // scene JSON → its PNG: a still has one frame file
  const frames = [];
  const truth = [];
  const orientation = [];
  for (let t_ms = 0; t_ms < durationMs; t_ms += 50) {
    const scene = sceneAt(t_ms);
    if (t_ms % 100 === 0) {
      const key = JSON.stringify(scene);
      if (!files.has(key)) {
        const file = `frame_${String(files.size).padStart(4, '0')}.png`;
        writeFileSync(join(dir, file), encodePng(width, height, render(scene, width, height)));
        files.set(key, file);
      }
      frames.push({ t_ms, file: files.get(key) });
      truth.push({ t_ms, ...truthOf(scene) });
    }
    orientation.push({
      t_ms,
      screen_angle_deg: 0,
      reading: { kind: 'euler', alpha_deg: 0, beta_deg: 90 - scene.camera.pitch_deg, gamma_deg: 0 },
    });
  }
  const recording = {
    format: 'sightline-recording',
    version: 1,
    description: `e2e scene at t = 0: ${JSON.stringify(sceneAt(0))}`,
    config: {
      width_px: width,
      height_px: height,
      camera: { focal_per_long_side: f / Math.max(width, height), principal_point_rel: [0.5, 0.5], calibrated: true, focal_rel_sigma: 0.02 },
      camera_height_m: camera.height_m,
      warn: { warn_distance_m: 5, close_distance_m: 1, repeat_interval_ms: 4000 },
    },
    frames,
    orientation,
    truth,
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

/** SD of a detected foot point's row (pixels): the engine's `FOOT_ROW_SIGMA_PX`. */
export const FOOT_ROW_SIGMA_PX = 1.5;

/**
 * The largest error (metres) the tilt method's error model allows a distance measured when the
 * truth is `distance_m`: `k·σ_d`, with `σ_d = (d² + h²)/h · σ_a` (`∂d/∂a = h·sec²a` for
 * `d = h·tan a`) and `σ_a` from the foot row's SD over the focal length and the SD of the
 * pitch error the scene feeds the engine.
 * @param {number} distance_m
 * @param {{height_m: number, focal_px: number, pitchErrorDeg?: number, rowSigmaPx?: number, k?: number}} model
 */
export function tiltAllowedM(distance_m, { height_m, focal_px, pitchErrorDeg = 0, rowSigmaPx = FOOT_ROW_SIGMA_PX, k = 3 }) {
  const sigmaA = Math.hypot((pitchErrorDeg * Math.PI) / 180, rowSigmaPx / focal_px);
  return (k * (distance_m * distance_m + height_m * height_m) * sigmaA) / height_m;
}

/**
 * The distances (metres) a spoken warning's words stand for: "under 1 metre" is 0–1, "about
 * 2 and a half metres" 2.25–2.75 (halves up to 5 m), "about 6 metres" 5.5–6.5.
 * @returns {{lo: number, hi: number}|null} null for a phrase that is not a warning
 */
export function spokenRange(text) {
  const match = /, (?:about )?(under 1|[\d.]+)( and a half)? metres?, /.exec(text);
  if (!match) return null;
  if (match[1] === 'under 1') return { lo: 0, hi: 1 };
  const value = Number(match[1]) + (match[2] ? 0.5 : 0);
  const half = value <= 5 ? 0.25 : 0.5;
  return { lo: value - half, hi: value + half };
}

/**
 * Records which camera frame each grab took: every `createImageBitmap` of a `<video>` is
 * logged in `window.__grabs` as `{at_ms, frame}` — when it was called (`performance.now()`)
 * and the number stamped in the frame the video held then (see `stampFrame`; the clip's
 * frames are numbered from 0 and the clip loops), read from the video itself in the same task,
 * so from the very frame the grab takes.
 * @param {import('playwright-core').BrowserContext} context
 */
export async function recordGrabs(context) {
  await context.addInitScript((stamp) => {
    window.__grabs = [];
    const strip = new OffscreenCanvas(stamp.bits * stamp.px, stamp.px);
    const pen = strip.getContext('2d', { willReadFrequently: true });
    const frameNumber = (video) => {
      pen.drawImage(video, 0, 0, strip.width, strip.height, 0, 0, strip.width, strip.height);
      const { data } = pen.getImageData(0, 0, strip.width, strip.height);
      let n = 0;
      for (let bit = 0; bit < stamp.bits; bit++) {
        const centre = 4 * ((stamp.px >> 1) * strip.width + bit * stamp.px + (stamp.px >> 1));
        if (data[centre] > (stamp.light + stamp.dark) / 2) n |= 1 << bit;
      }
      return n;
    };
    const original = window.createImageBitmap.bind(window);
    window.createImageBitmap = (source, ...rest) => {
      if (source instanceof HTMLVideoElement) {
        window.__grabs.push({ at_ms: performance.now(), frame: frameNumber(source) });
        if (window.__grabs.length > 2000) window.__grabs.shift();
      }
      return original(source, ...rest);
    };
  }, STAMP);
}

/** The grabs `recordGrabs` saw (`{at_ms, frame}`). */
export const grabs = (page) => page.evaluate(() => window.__grabs ?? []);
