/**
 * The known-width calibration in the app, with the fake camera: a sheet (A4) or a card drawn
 * as a light rectangle on a darker background, its pixel size `f · W / D` for a chosen focal
 * length `f`, is played as the camera. The test walks through the flow as a user would (choose
 * the object, enter the distance, tap Begin, listen) and checks what is said and what is stored:
 * the stored `focal_per_long_side` must be within 1 % of the one the frames were drawn with, the
 * engine must then run calibrated, and a check at another distance must say how far it measured.
 * The camera height from body height is checked against the core's chest fraction (0.72).
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import AxeBuilder from '@axe-core/playwright';
import { encodeY4m } from '../../web/sample/y4m.mjs';
import { setUp, launch, spiedContext, openPage, spoken, reports, waitFor, holdOrientation, OUT } from './helpers.mjs';
import { Steadiness, guidanceText, STEADY_FRAMES } from '../../web/js/calibrate.js';
import { setLanguage } from '../../web/js/words.js';

/** The fake camera's frame size (pixels) and the focal length the frames are drawn with. */
const W = 640;
const H = 480;
const FOCAL_PER_LONG_SIDE = 0.8;
const FOCAL_PX = FOCAL_PER_LONG_SIDE * Math.max(W, H);
/** The presets' sides (metres), as on paper. */
const A4 = { long_m: 0.297, short_m: 0.21 };
const CARD = { long_m: 0.0856, short_m: 0.05398 };

const env = setUp({ browser: false });

test('steadiness: a shot after a run of found frames whose widths agree within 2 %; anything else restarts the run', () => {
  const found = (width_px) => ({ outcome: 'found', width_px });
  const run = (analyses) => {
    const steadiness = new Steadiness();
    return analyses.map((a) => steadiness.observe(a));
  };
  const steady = Array.from({ length: STEADY_FRAMES }, () => found(150));
  assert.deepEqual(run(steady), [...Array(STEADY_FRAMES - 1).fill(false), true]);
  assert.deepEqual(run([...steady, ...steady]).filter(Boolean).length, 2, 'the run starts again after a shot');
  assert.ok(!run([found(150), found(150), { outcome: 'tilted' }, found(150)]).some(Boolean), 'broken by a tilted frame');
  assert.ok(!run([found(150), found(155), found(150), found(155)]).some(Boolean), 'widths 3 % apart: not steady');
  assert.equal(guidanceText({ outcome: 'cut_off_at_edge' }, 'card'), 'The card is cut off at the edge: centre it in the view.');
  assert.match(guidanceText({ outcome: 'not_found' }, 'sheet'), /^No sheet found/);
  setLanguage('de');
  assert.equal(guidanceText({ outcome: 'cut_off_at_edge' }, 'card'), 'Die Karte ist am Rand abgeschnitten: Rücken Sie das Objekt in die Bildmitte.');
  assert.match(guidanceText({ outcome: 'not_found' }, 'sheet'), /^Kein Blatt gefunden/);
  setLanguage('en');
});

/**
 * One RGBA frame: a rectangle `wPx × hPx` (long side horizontal) centred at `(cx, cy)`, drawn
 * with exact area coverage at its edges (grey 235 on grey 60).
 */
function rectangleFrame(wPx, hPx, cx = W / 2, cy = H / 2) {
  const rgba = new Uint8Array(W * H * 4);
  const [x0, x1, y0, y1] = [cx - wPx / 2, cx + wPx / 2, cy - hPx / 2, cy + hPx / 2];
  const cover = (p, lo, hi) => Math.max(0, Math.min(p + 1, hi) - Math.max(p, lo));
  for (let y = 0; y < H; y++) {
    const cyCover = cover(y, y0, y1);
    for (let x = 0; x < W; x++) {
      const v = 60 + 175 * cyCover * cover(x, x0, x1);
      const i = 4 * (y * W + x);
      rgba[i] = rgba[i + 1] = rgba[i + 2] = v;
      rgba[i + 3] = 255;
    }
  }
  return rgba;
}

/** Writes a still clip of `object` at `distance_m` (optionally shifted by `dx` px) and returns its path. */
function clipOf(name, object, distance_m, { dx = 0, aspect = 1 } = {}) {
  mkdirSync(OUT, { recursive: true });
  const wPx = (FOCAL_PX * object.long_m) / distance_m;
  const hPx = ((FOCAL_PX * object.short_m) / distance_m) * aspect;
  const frame = rectangleFrame(wPx, hPx, W / 2 + dx);
  const path = join(OUT, `${name}.y4m`);
  writeFileSync(path, encodeY4m(W, H, [frame, frame, frame], 30));
  return { path, wPx };
}

/** Opens the app with `clip` as the camera and the calibration screen open. */
async function openWithCamera(clip, init) {
  const browser = await launch({ clip });
  const context = await spiedContext(browser, { serviceWorkers: 'block' });
  if (init) await context.addInitScript(init.fn, init.arg);
  const { page, errors } = await openPage(context, env.server.url);
  await page.click('#calibration summary');
  return { browser, page, errors };
}

/** The stored settings object (`{schema, values}`). */
const storeOf = (page) => page.evaluate(() => JSON.parse(localStorage.getItem('sightline.settings')));

/** Waits until something said matches `pattern` and returns it, or fails with what was said. */
async function heard(page, pattern, timeoutMs, errors) {
  const text = await waitFor(async () => (await spoken(page)).find((t) => pattern.test(t)), timeoutMs);
  assert.ok(text, `nothing said matched ${pattern}; said: ${JSON.stringify(await spoken(page))}; errors: ${errors.join(' | ')}`);
  return text;
}

/** The stored calibration of the first test, for the check (a new browser has a new profile). */
let storedAfterCalibration = null;

test('known width: an A4 sheet at 1 m is found, five shots are taken, and the stored focal length is the drawn one (±1 %)', async () => {
  const { path, wPx } = clipOf('calib-a4-1m', A4, 1.0);
  const { browser, page, errors } = await openWithCamera(path);
  try {
    await page.selectOption('#calib-object', 'a4');
    await page.fill('#calib-distance', '1');
    await page.click('#calib-begin');
    await heard(page, /^Found the sheet\. Hold still\.$/, 15000, errors);
    const done = await heard(page, /^Calibrated from \d shots/, 30000, errors);
    console.log(`[calibration] said: ${JSON.stringify(await spoken(page))}`);
    const store = await storeOf(page);
    assert.equal(store.schema, 2);
    const calibration = store.values.calibration;
    const error = calibration.focal_per_long_side / FOCAL_PER_LONG_SIDE - 1;
    console.log(
      `[calibration] drawn: focal_per_long_side ${FOCAL_PER_LONG_SIDE} (${FOCAL_PX} px, sheet ${wPx.toFixed(1)} px wide); ` +
        `stored: ${calibration.focal_per_long_side.toFixed(4)} (${calibration.focal_px.toFixed(1)} px at ${calibration.width_px}×${calibration.height_px}), ` +
        `σ ${(calibration.focal_rel_sigma * 100).toFixed(2)} %, ${calibration.shots} shots; error ${(error * 100).toFixed(2)} %`,
    );
    assert.ok(Math.abs(error) < 0.01, `stored focal ${calibration.focal_per_long_side} vs drawn ${FOCAL_PER_LONG_SIDE}`);
    assert.ok(calibration.focal_rel_sigma > 0 && calibration.focal_rel_sigma < 0.05, `sigma ${calibration.focal_rel_sigma}`);
    assert.equal(calibration.shots, 5);
    assert.equal(calibration.object, 'a4');
    assert.match(done, /Saved: it applies when you next tap Start/);
    assert.equal(await page.evaluate(() => document.querySelector('#camera').srcObject), null, 'the camera is released');
    storedAfterCalibration = JSON.stringify(store);

    // The engine now runs with it: calibrated, and no "default camera" note.
    await page.click('#start');
    const report = await waitFor(async () => (await reports(page))[0], 10000);
    assert.ok(report, `no report; said: ${JSON.stringify(await spoken(page))}`);
    assert.equal(report.camera_calibrated, true);
    await page.waitForTimeout(1000);
    assert.ok(!(await spoken(page)).some((t) => t.startsWith('Distances use a default camera')));
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('known width: a check at 1.5 m says "Checked: … measured, 1.50 metres expected" and passes', async () => {
  assert.ok(storedAfterCalibration, 'the calibration test ran first');
  const { path } = clipOf('calib-a4-1.5m', A4, 1.5);
  const init = { fn: (text) => localStorage.setItem('sightline.settings', text), arg: storedAfterCalibration };
  const { browser, page, errors } = await openWithCamera(path, init);
  try {
    await page.selectOption('#calib-object', 'a4');
    await page.fill('#calib-check-distance', '1.5');
    await page.click('#calib-check');
    const text = await heard(page, /^Checked: /, 20000, errors);
    console.log(`[check] said: "${text}"`);
    const [, measured, expected] = /^Checked: ([\d.]+) metres measured, ([\d.]+) metres expected\. Within 5 percent/.exec(text) ?? [];
    assert.equal(expected, '1.50', text);
    assert.ok(Math.abs(Number(measured) - 1.5) < 0.05, text);
    const { checked } = (await storeOf(page)).values.calibration;
    assert.equal(checked.passed, true);
    assert.equal(checked.expected_m, 1.5);
  } finally {
    await browser.close();
  }
});

test('known width: guidance says too small, cut off and tilted, and takes no shot (calibrating stops a walk first)', async () => {
  const cases = [
    { name: 'calib-card-small', object: CARD, distance_m: 1.0, kind: 'id1_card', pattern: /^The card is too small in the view: move it closer/ },
    { name: 'calib-a4-cut', object: A4, distance_m: 0.5, dx: -260, kind: 'a4', pattern: /^The sheet is cut off at the edge: centre it/ },
    { name: 'calib-a4-square', object: A4, distance_m: 1.0, aspect: A4.long_m / A4.short_m, kind: 'a4', pattern: /^The sheet is tilted: hold it flat/ },
  ];
  for (const [n, { name, object, distance_m, dx, aspect, kind, pattern }] of cases.entries()) {
    const { path } = clipOf(name, object, distance_m, { dx, aspect });
    const { browser, page, errors } = await openWithCamera(path);
    try {
      if (n === 0) {
        await page.click('#start');
        assert.ok(await waitFor(async () => (await reports(page)).length > 0, 10000), 'walking');
      }
      await page.selectOption('#calib-object', kind);
      await page.fill('#calib-distance', String(distance_m));
      await page.click('#calib-begin');
      const text = await heard(page, pattern, 15000, errors);
      console.log(`[${name}] said: "${text}"`);
      if (n === 0) {
        assert.equal(await page.textContent('#start'), 'Start', 'the walk was stopped for the calibration');
        assert.ok((await spoken(page)).includes('Sightline stopped.'));
      }
      await page.waitForTimeout(1500);
      const said = await spoken(page);
      assert.ok(!said.some((t) => /^Shot \d|^Calibrated/.test(t)), `no shot: ${JSON.stringify(said)}`);
      await page.click('#calib-begin'); // stop
      assert.equal((await storeOf(page))?.values?.calibration, undefined);
    } finally {
      await browser.close();
    }
  }
});

test('camera height from body height: 1.75 m at the chest gives 1.26 m (0.72 × 1.75), stored; the screen has no axe violations', async () => {
  const { path } = clipOf('calib-height', A4, 1.0);
  const { browser, page, errors } = await openWithCamera(path);
  try {
    const { violations } = await new AxeBuilder({ page }).include('#calibration').analyze();
    assert.deepEqual(violations.map((v) => `${v.id}: ${v.nodes.map((n) => n.target.join(' ')).join(', ')}`), [], 'axe on the calibration screen');
    for (const id of ['calib-begin', 'calib-check', 'height-save', 'height-body-save']) {
      const box = await page.locator(`#${id}`).boundingBox();
      assert.ok(box.height >= 64, `${id} is a big button: ${box.height} px`);
    }
    await page.fill('#height-body', '1.75');
    await page.selectOption('#height-hold', 'chest');
    await page.click('#height-body-save');
    const text = await heard(page, /^Camera height saved: 1\.26 metres, from your body height/, 5000, errors);
    console.log(`[height] said: "${text}"`);
    const { values } = await storeOf(page);
    assert.ok(Math.abs(values.height - 0.72 * 1.75) < 1e-9, `height ${values.height}`);
    assert.equal(values.camera_height.source, 'body_height');
    assert.equal(await page.inputValue('#height-entered'), '1.26', 'the height field shows it');
    await page.fill('#height-entered', '3');
    await page.click('#height-save');
    await heard(page, /^Enter the camera height, 0\.2 to 2\.5 metres/, 3000, errors);
    assert.ok(Math.abs((await storeOf(page)).values.height - 1.26) < 1e-9, 'an out-of-range height is not saved');
    await page.fill('#height-entered', '1.3');
    await page.click('#height-save');
    await heard(page, /^Camera height saved: 1\.30 metres, give or take 2 centimetres/, 5000, errors);
    assert.equal((await storeOf(page)).values.camera_height.source, 'entered');
    // In German: the words, the decimal comma and the length alike (the core's tables).
    await page.goto(`${env.server.url}?language=de`);
    await page.click('#calibration summary');
    await page.fill('#height-entered', '1.3');
    await page.click('#height-save');
    await heard(page, /^Kamerahöhe gespeichert: 1,30 Meter, plus minus 2 Zentimeter\. Sie gilt/, 5000, errors);
  } finally {
    await browser.close();
  }
});

test('camera height from floor aims: marks 2 m away at 35° down and 1 m away at 54.5° down give 1.40 m (h = d · tan α)', async () => {
  const { path } = clipOf('calib-aims', A4, 1.0);
  const { browser, page, errors } = await openWithCamera(path);
  try {
    const aims = [
      { distance_m: 2, pitch_deg: 35 },
      { distance_m: 1, pitch_deg: 54.46 },
    ];
    for (const [n, { distance_m, pitch_deg }] of aims.entries()) {
      const release = await holdOrientation(page, { beta: 90 - pitch_deg });
      await page.fill('#height-mark', String(distance_m));
      await page.click('#height-aim');
      await heard(page, new RegExp(`^Aim ${n + 1} recorded`), 6000, errors);
      await release();
    }
    await page.click('#height-aims-save');
    const text = await heard(page, /^Camera height saved: /, 5000, errors);
    console.log(`[aims] said: "${text}"`);
    const { values } = await storeOf(page);
    const expected = 2 * Math.tan((35 * Math.PI) / 180);
    console.log(`[aims] stored ${values.height.toFixed(3)} m (σ ${values.camera_height.sigma_m.toFixed(3)} m), expected ${expected.toFixed(3)} m`);
    assert.ok(Math.abs(values.height - expected) < 0.02, `height ${values.height}`);
    assert.equal(values.camera_height.source, 'floor_aims');
    assert.match(text, /^Camera height saved: 1\.(39|40|41) metres, from 2 floor aims/);
  } finally {
    await browser.close();
  }
});
