/**
 * The other methods in the running app: the optical cue (a focus distance the camera track
 * reports reaches the engine), the AR anchor mode (not offered by headless Chromium, which has
 * no `immersive-ar`; offered, and speaking the core's camera → anchor distance, with a stubbed
 * WebXR), and the stereo pair (two rendered PNGs of a red square shifted by a known disparity).
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { writeFileSync, mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { setUp, launch, spiedContext, openPage, spoken, reports, holdOrientation, waitFor, writeClip, boxAt, OUT } from './helpers.mjs';
import AxeBuilder from '@axe-core/playwright';
import { encodePng } from '../../web/sample/png.mjs';

const env = setUp();

test('a focus distance reported by the camera track reaches the engine as the optical cue', async () => {
  const scene = { camera: { height_m: 1.4, pitch_deg: 35, hfov_deg: 65 }, box: boxAt(2.0, 0), wall_y_m: 10 };
  const { path } = writeClip('focus-box-2m', () => scene);
  const browser = await launch({ clip: path });
  try {
    const runWith = async (focus) => {
      const context = await spiedContext(browser, { serviceWorkers: 'block' });
      if (focus) {
        // A phone that reports its focus: 1.8 m now, in a range of 0.1–10 m by 1 cm.
        await context.addInitScript(() => {
          const settings = MediaStreamTrack.prototype.getSettings;
          MediaStreamTrack.prototype.getSettings = function () {
            return this.kind === 'video' ? { ...settings.call(this), focusDistance: 1.8 } : settings.call(this);
          };
          const capabilities = MediaStreamTrack.prototype.getCapabilities;
          MediaStreamTrack.prototype.getCapabilities = function () {
            return { ...capabilities.call(this), focusDistance: { min: 0.1, max: 10, step: 0.01 } };
          };
        });
      }
      const { page, errors } = await openPage(context, `${env.server.url}?hfov=65&warn=5`);
      const release = await holdOrientation(page, { beta: 55 });
      await page.click('#start');
      const enough = await waitFor(async () => (await reports(page)).length >= 5, 15000);
      assert.ok(enough, `reports: ${(await reports(page)).length}; errors: ${errors.join(' | ')}`);
      const all = await reports(page);
      const said = await spoken(page);
      await release();
      await context.close();
      return { all, said, errors };
    };
    const withFocus = await runWith(true);
    const optical = withFocus.all.map((r) => r.optical).filter(Boolean);
    console.log(`[focus] optical on ${optical.length}/${withFocus.all.length} reports: ${JSON.stringify(optical.at(-1))}`);
    assert.ok(optical.length >= 3, 'the focus reading reaches the engine with the frames');
    const last = optical.at(-1);
    assert.equal(last.distance_m, 1.8);
    // The phone lens's depth of field at 1.8 m: σ = d²/(H·√3) ≈ 0.63 m (H ≈ 2.97 m).
    assert.ok(last.sigma_m > 0.5 && last.sigma_m < 0.75, `σ ${last.sigma_m}`);
    assert.deepEqual(withFocus.errors, []);
    const without = await runWith(false);
    assert.ok(without.all.every((r) => r.optical === undefined), 'no focus reported: no optical cue');
    assert.ok(!without.said.some((text) => /focus|optical/i.test(text)), 'and nothing said about it');
  } finally {
    await browser.close();
  }
});

test('AR distance: headless Chromium has no immersive-ar, so the button says it is not supported', async () => {
  const context = await spiedContext(env.browser, { serviceWorkers: 'block' });
  const { page, errors } = await openPage(context, env.server.url);
  await page.waitForFunction(() => document.getElementById('ar-start').dataset.supported !== undefined);
  assert.equal(await page.getAttribute('#ar-start', 'data-supported'), 'false');
  assert.equal(await page.textContent('#ar-note'), 'AR distance is not supported on this phone.');
  await page.click('#methods summary');
  await page.click('#ar-start');
  const said = await waitFor(async () => (await spoken(page)).includes('AR distance is not supported on this phone.'), 3000);
  assert.ok(said, `said: ${JSON.stringify(await spoken(page))}`);
  assert.deepEqual(errors, []);
  await context.close();
});

/**
 * A stand-in for WebXR with `immersive-ar` and `hit-test`: the camera at `window.__xrCamera`
 * (1.4 m up, facing −z), a hit test that always finds the floor point 1 m right and 3 m ahead.
 */
function fakeXr() {
  window.__xrCamera = { x: 0, y: 1.4, z: 0 };
  const rigid = (position) => ({ position: { ...position, w: 1 }, orientation: { x: 0, y: 0, z: 0, w: 1 } });
  class FakeSession extends EventTarget {
    constructor() {
      super();
      this.ended = false;
      window.__xrSession = this;
    }
    updateRenderState() {}
    async requestReferenceSpace(type) {
      return { type };
    }
    async requestHitTestSource() {
      return { cancel() {} };
    }
    requestAnimationFrame(callback) {
      // `__xrSurface: false` finds no plane; `__xrDepth` (metres) is the depth-sensing reading.
      const surface = window.__xrSurface !== false;
      const depth = window.__xrDepth;
      // A 90° square view, near 0.1 m, far 100 m (column-major, as XRView.projectionMatrix).
      const projectionMatrix = new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -100.1 / 99.9, -1, 0, 0, -20 / 99.9, 0]);
      const frame = {
        getViewerPose: () => ({
          transform: rigid(window.__xrCamera),
          views: [{ transform: rigid(window.__xrCamera), projectionMatrix }],
        }),
        getHitTestResults: () => (surface ? [{ getPose: () => ({ transform: rigid({ x: 1, y: 0, z: -3 }) }) }] : []),
        getDepthInformation: () => {
          if (depth === undefined) throw new DOMException('depth-sensing not granted', 'NotSupportedError');
          return { getDepthInMeters: () => depth };
        },
      };
      return setTimeout(() => {
        if (this.ended) return;
        window.__xrFrames = (window.__xrFrames ?? 0) + 1;
        callback(performance.now(), frame);
      }, 16);
    }
    async end() {
      this.ended = true;
      this.dispatchEvent(new Event('end'));
    }
  }
  Object.defineProperty(navigator, 'xr', {
    configurable: true,
    value: {
      isSessionSupported: async (mode) => mode === 'immersive-ar',
      requestSession: async (mode, options) => {
        if (window.__xrRefuse) throw new DOMException('hit-test is not available', 'NotSupportedError');
        window.__xrOptions = { mode, ...options, domOverlay: options.domOverlay ? 'given' : undefined };
        return new FakeSession();
      },
    },
  });
  window.XRWebGLLayer = class {
    constructor() {
      this.framebuffer = null;
    }
  };
}

test('AR distance with WebXR: offered, the anchor placed on a tap, its distance spoken from the core', async () => {
  const context = await spiedContext(env.browser, { serviceWorkers: 'block' });
  await context.addInitScript(fakeXr);
  const { page, errors } = await openPage(context, env.server.url);
  await page.waitForFunction(() => document.getElementById('ar-start').dataset.supported === 'true');
  assert.match(await page.textContent('#ar-note'), /tap the screen to place the anchor/);
  await page.click('#methods summary');
  await page.click('#ar-start');
  // The page asks for frames once its session is set up: then a tap can place the anchor.
  await page.waitForFunction(() => window.__xrFrames > 2);
  const options = await page.evaluate(() => window.__xrOptions);
  assert.equal(options.mode, 'immersive-ar');
  assert.deepEqual(options.requiredFeatures, ['hit-test']);
  assert.ok(options.optionalFeatures.includes('depth-sensing'));
  await page.evaluate(() => window.__xrSession.dispatchEvent(new Event('select')));
  // √(1² + 1.4² + 3²) = 3.46 m; σ = √(0.02² + (0.02·3.46)²) = 7 cm.
  const first = 'Anchor placed, 3.5 metres, give or take 7 centimetres.';
  // (The simulated voice takes 55 ms a character and says one thing at a time.)
  const placed = await waitFor(async () => (await spoken(page)).includes(first), 10000);
  assert.ok(placed, `said: ${JSON.stringify(await spoken(page))}; status: ${await page.textContent("#ar-status")}; errors: ${errors.join(" | ")}`);
  // The walker steps 1.5 m closer: said again within the calm rate (3 s), not every frame.
  await page.evaluate(() => (window.__xrCamera = { x: 0, y: 1.4, z: -1.5 }));
  const closer = 'Anchor, 2.3 metres, give or take 5 centimetres.';
  const again = await waitFor(async () => (await spoken(page)).includes(closer), 8000);
  assert.ok(again, `said: ${JSON.stringify(await spoken(page))}`);
  const distances = (await spoken(page)).filter((text) => text.startsWith('Anchor'));
  assert.equal(distances.length, 2, `calm: ${JSON.stringify(distances)}`);
  assert.match(await page.textContent('#ar-status'), /2\.3 metres.*along the floor, 34° right/);
  await page.click('#ar-start');
  assert.ok(await waitFor(async () => (await spoken(page)).includes('AR distance ended.'), 5000));
  assert.deepEqual(errors, []);
  await context.close();
});

test('AR distance where immersive-ar exists but hit-test is refused: said not supported, nothing left open', async () => {
  const context = await spiedContext(env.browser, { serviceWorkers: 'block' });
  await context.addInitScript(fakeXr);
  await context.addInitScript(() => (window.__xrRefuse = true));
  const { page, errors } = await openPage(context, env.server.url);
  await page.waitForFunction(() => document.getElementById('ar-start').dataset.supported === 'true');
  await page.click('#methods summary');
  await page.click('#ar-start');
  const said = await waitFor(async () => (await spoken(page)).includes('AR distance is not supported on this phone.'), 8000);
  assert.ok(said, `said: ${JSON.stringify(await spoken(page))}`);
  assert.equal(await page.textContent('#ar-start'), 'AR distance');
  assert.equal(await page.isHidden('#ar-overlay'), true);
  // The refusal is logged for a helper (console.error), and is the only page error.
  assert.ok(errors.every((e) => /Sightline AR: NotSupportedError/.test(e)), errors.join(' | '));
  await context.close();
});

test('AR distance without a detected surface: said so on a tap, then anchored by depth sensing', async () => {
  const context = await spiedContext(env.browser, { serviceWorkers: 'block' });
  await context.addInitScript(fakeXr);
  await context.addInitScript(() => (window.__xrSurface = false));
  const { page, errors } = await openPage(context, `${env.server.url}?source=sample`);
  await page.waitForFunction(() => document.getElementById('ar-start').dataset.supported === 'true');
  // The obstacle warnings are running: AR distance takes the camera, so it stops them, and says so.
  await page.click('#start');
  await page.waitForFunction(() => document.body.dataset.state === 'running');
  await page.click('#methods summary');
  await page.click('#ar-start');
  await page.waitForFunction(() => window.__xrFrames > 2);
  assert.equal(await page.evaluate(() => document.body.dataset.state), 'idle');
  assert.ok((await spoken(page)).includes('Obstacle warnings stopped while AR distance runs. AR distance started. Aim at the floor where the object stands, then tap the screen.'));
  await page.evaluate(() => window.__xrSession.dispatchEvent(new Event('select')));
  const none = 'No surface found there yet. Move the phone slowly from side to side, then tap again.';
  assert.ok(await waitFor(async () => (await spoken(page)).includes(none), 10000), `said: ${JSON.stringify(await spoken(page))}`);
  // Depth sensing reports 2 m at the image centre: the anchor is 2 m straight ahead, with
  // depth's error (2 cm and 1 cm·(d/1 m)²: 4 cm at 2 m).
  await page.evaluate(() => (window.__xrDepth = 2));
  await page.waitForTimeout(100);
  await page.evaluate(() => window.__xrSession.dispatchEvent(new Event('select')));
  const placed = 'Anchor placed, 2 metres, give or take 4 centimetres.';
  assert.ok(await waitFor(async () => (await spoken(page)).includes(placed), 10000), `said: ${JSON.stringify(await spoken(page))}`);
  assert.match(await page.textContent('#ar-status'), /2\.00 metres along the floor, straight ahead/);
  // Start again: the AR session ends (its "ended" cut off by "Starting"), the warnings run.
  await page.click('#start');
  await page.waitForFunction(() => window.__xrSession.ended);
  assert.equal(await page.textContent('#ar-start'), 'AR distance');
  await page.waitForFunction(() => document.body.dataset.state === 'running');
  assert.deepEqual(errors, []);
  await context.close();
});

/** A grey `w × h` PNG with a red square of `side` px centred at column `cx`, on the middle row. */
function squarePng(name, w, h, cx, side) {
  const rgba = new Uint8Array(w * h * 4);
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      const i = (y * w + x) * 4;
      const inside = Math.abs(x + 0.5 - cx) <= side / 2 && Math.abs(y + 0.5 - h / 2) <= side / 2;
      rgba.set(inside ? [200, 30, 40, 255] : [110, 115, 120, 255], i);
    }
  }
  mkdirSync(OUT, { recursive: true });
  const path = join(OUT, `${name}.png`);
  writeFileSync(path, encodePng(w, h, rgba));
  return path;
}

test('stereo pair: a red square shifted by 40 px at a 10 cm baseline is said to be 2 m away', async () => {
  // f = 2.5 × 320 px = 800 px; Z = B·f/d = 0.1 · 800 / 40 = 2 m.
  const left = squarePng('stereo-left', 320, 240, 180, 30);
  const right = squarePng('stereo-right', 320, 240, 140, 30);
  const context = await spiedContext(env.browser, { serviceWorkers: 'block' });
  const { page, errors } = await openPage(context, `${env.server.url}?focal=2.5`);
  await page.click('#methods summary');
  const { violations } = await new AxeBuilder({ page }).include('#methods').analyze();
  assert.deepEqual(violations.map((v) => `${v.id}: ${v.nodes.map((n) => n.target).join(', ')}`), [], 'axe, the section open');
  const measure = async (l, r, baseline = '0.1') => {
    await page.setInputFiles('#stereo-left', l);
    await page.setInputFiles('#stereo-right', r);
    await page.fill('#stereo-baseline', baseline);
    await page.selectOption('#stereo-colour', 'red');
    const before = (await spoken(page)).length;
    await page.click('#stereo-measure');
    const said = await waitFor(async () => {
      const now = await spoken(page);
      return now.length > before + 1 && now.at(-1);
    }, 5000);
    return said;
  };
  const said = await measure(left, right);
  console.log(`[stereo] said: "${said}"`);
  // σ: disparity 0.3 px → 1.5 cm; focal 2 % and baseline 2 mm of 10 cm → 4 cm each: 6 cm.
  assert.equal(said, 'The red object is 2 metres, give or take 6 centimetres away.');
  const distance = Number(await page.getAttribute('#stereo-result', 'data-distance-m'));
  assert.ok(Math.abs(distance - 2) < 0.02, `${distance}`);
  assert.equal(await page.getAttribute('#stereo-result', 'data-way'), 'points', "seed 003's matched points");
  assert.match(await measure(right, left), /may be swapped/, 'swapped pictures are named, not measured');
  // In the user's units: 2 m is 6.6 feet.
  await page.goto(`${env.server.url}?focal=2.5&units=feet&output=voice`);
  await page.waitForFunction(() => /^(Ready|Bereit)\./.test(document.getElementById('state').textContent));
  await page.click('#methods summary');
  assert.equal(await measure(left, right), 'The red object is 6.6 feet, give or take 2 inches away.');
  assert.match(await measure(left, right, '0'), /^Enter the distance between the two pictures/);
  // In German, words and lengths alike (the core's tables).
  await page.goto(`${env.server.url}?focal=2.5&language=de&output=voice`);
  await page.waitForFunction(() => /^(Ready|Bereit)\./.test(document.getElementById('state').textContent));
  await page.click('#methods summary');
  assert.equal(await measure(left, right), 'Das Objekt in Rot ist 2 Meter, plus minus 6 Zentimeter entfernt.');
  assert.match(await measure(right, left), /vielleicht vertauscht/);
  assert.deepEqual(errors, []);
  await context.close();
});

/** Holds the emulated orientation at `state.alpha` (heading) and beta 90, nudged by 0.1° to keep events coming. */
async function steadyOrientation(page, state) {
  const cdp = await page.context().newCDPSession(page);
  let nudge = 0;
  const send = () =>
    cdp.send('DeviceOrientation.setDeviceOrientationOverride', { alpha: state.alpha + nudge, beta: 90, gamma: 0 }).catch(() => {});
  await send();
  const timer = setInterval(() => {
    nudge = nudge === 0 ? 0.1 : 0;
    send();
  }, 100);
  timer.unref(); // a failed test must not keep its file running
  return async () => {
    clearInterval(timer);
    await cdp.detach().catch(() => {});
  };
}

test('two shots with one phone: guided by speech, a turn between the shots is caught', async () => {
  const scene = { camera: { height_m: 1.4, pitch_deg: 0, hfov_deg: 65 }, box: boxAt(2.0, 0), wall_y_m: 10 };
  const { path } = writeClip('two-shot', () => scene);
  const browser = await launch({ clip: path });
  try {
    const context = await spiedContext(browser, { serviceWorkers: 'block' });
    const { page, errors } = await openPage(context, `${env.server.url}?hfov=65`);
    const heading = { alpha: 30 };
    const release = await steadyOrientation(page, heading);
    await page.click('#methods summary');
    await page.fill('#stereo-baseline', '0.1');
    const saidMatching = (pattern, ms = 8000) => waitFor(async () => (await spoken(page)).find((t) => pattern.test(t)), ms);
    await page.click('#twoshot-second');
    assert.ok(await saidMatching(/^Take the first picture first\.$/), 'the second shot needs a first one');
    await page.click('#twoshot-first');
    const guide = await saidMatching(/^First picture taken\./);
    assert.equal(guide, 'First picture taken. Slide the phone 10 centimetres straight to the right, keep it facing the same way, then tap Take the second picture.');
    // Turned by 8° while sliding: refused, and the first picture is kept for another try.
    heading.alpha = 38;
    await page.waitForTimeout(300);
    await page.click('#twoshot-second');
    assert.ok(await saidMatching(/^The phone turned\./), `said: ${JSON.stringify(await spoken(page))}`);
    assert.equal(await page.getAttribute('#stereo-result', 'data-two-shot'), 'rotated_too_much');
    // Turned back: steady, so the pair is measured (the fake camera did not move: no shift).
    heading.alpha = 30;
    await page.waitForTimeout(300);
    await page.click('#twoshot-second');
    const measured = await saidMatching(/^Second picture taken\./);
    assert.ok(measured, `said: ${JSON.stringify(await spoken(page))}`);
    console.log(`[two-shot] said: "${measured}"`);
    assert.equal(await page.getAttribute('#stereo-result', 'data-two-shot'), 'steady');
    await release();
    assert.deepEqual(errors, []);
    await context.close();
  } finally {
    await browser.close();
  }
});
