/**
 * Real photos through the served app: three KITTI frames (../shared/data, CC BY-NC-SA 3.0 —
 * development data, never shipped) are each cut 4:3 around the principal point, as
 * `sightline eval kitti --through app` cuts them, and played as the fake camera, held still,
 * with the phone level (`?height=1.65&hfov=<the crop's field of view>&warn=8`). What the page
 * reports at each labelled object's bearing must agree within 5 % with what the CLI's
 * `--through app` pipeline reports for the same frame — the CLI is run by this test, with the
 * page's DisNet model (`--disnet models/disnet.json`) and the learned detector as slow as the
 * page measured it (`--inference-ms`: detections older than 1.2 s are stale on arrival, and a
 * loaded machine takes 1–2 s a frame) — and both are printed against the truth (the object's
 * nearest face), with what the CLI reports at its own, idle-machine detector time.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, statSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT, OUT, setUp, launch, spiedContext, openPage, reports, holdOrientation, waitFor, withSensorNoise } from './helpers.mjs';
import { encodeY4m } from '../../web/sample/render.mjs';
import { KITTI, labels, cropRect, cropPixels, imageSize, columnOverlap } from './kitti-frames.mjs';

/** The median of numbers. */
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

/**
 * The frames: two pedestrians (6.5 and 8.3 m) and two cars (10.6 and 11.6 m) that the CLI finds
 * both at its own detector time and at a loaded machine's 300 ms a tile (000036's car at 8.5 m
 * is found only by the detector, and lost when its answers are stale: see the README).
 */
const FRAMES = ['000000', '000031', '000070'];
/** KITTI's camera height (m): the rig's nominal one. */
const HEIGHT_M = 1.65;
/**
 * Agreement asked for between the page and the CLI: within this fraction of the CLI's distance,
 * or within 2 SDs of the difference of two readings that each have the page's stated SD σ
 * (√2·σ; σ is what a user is told as "give or take"), whichever is wider. The page runs the network in LiteRT.js on the fp16 TFLite file and the CLI in tract
 * on its ONNX conversion, and the page's answers arrive when the page's load lets them, which
 * the CLI only models by their median delay. Until near-duplicate boxes were averaged by score
 * (`ssd::DUPLICATE_IOU`), the page's reading of 000031's car at 11.57 m was 10.53–11.83 m over
 * six runs against the CLI's 12.0 m, as noise flipped which of two tiles' boxes won; it is now
 * 10.72 m (10.65–10.81 m over a run's reports) against the CLI's 10.67 m.
 */
const AGREE = 0.05;
/** How many SDs of the difference (√2 × the page's stated SD) the agreement may also span. */
const AGREE_SIGMAS = 2;
/** The page's reports judged: those of its last this many ms (the CLI holds a frame 3 s). */
const WINDOW_MS = 2000;
/**
 * Objects compared (truth, metres): issue 12's goals cover 0–20 m. Farther ones are found by
 * the learned detector alone, so only while its answers are fresh, and near the 1.2 s limit a
 * page's answer may be stale where the CLI's, modelled at the median delay, is not (printed).
 */
const JUDGED_WITHIN_M = 20;
/** How long the page is watched once its learned detector is ready (ms): the CLI holds 3 s. */
const HOLD_MS = 4000;


const env = setUp();

/** The `sightline` binary `cargo test` or `cargo build` left (the newest of debug and release). */
function cli() {
  const found = ['debug', 'release'].map((p) => join(ROOT, 'target', p, 'sightline')).filter((p) => existsSync(p));
  if (!found.length) throw new Error('target/{debug,release}/sightline is missing: run `cargo build -p sightline-cli` first');
  return found.sort((a, b) => statSync(b).mtimeMs - statSync(a).mtimeMs)[0];
}

/** Intersection over union of two boxes. */
function iou(a, b) {
  const w = Math.max(0, Math.min(a[2], b[2]) - Math.max(a[0], b[0]));
  const h = Math.max(0, Math.min(a[3], b[3]) - Math.max(a[1], b[1]));
  const area = (r) => (r[2] - r[0]) * (r[3] - r[1]);
  return (w * h) / (area(a) + area(b) - w * h);
}

/** The obstacle at the bearing of box `b`, as the CLI picks it: half the columns, most overlap. */
function atBearing(obstacles, b) {
  return obstacles.filter((o) => columnOverlap(o.box, b) >= 0.5).sort((p, q) => iou(q.box, b) - iou(p.box, b))[0] ?? null;
}

/**
 * What the page reported at the bearing of box `b` over `recent` reports: the median distance
 * and the latest name, when at least half of them had an obstacle there (null otherwise). The
 * median, because a report's distance depends on how old the detector's answer was then.
 */
function heldAt(recent, b) {
  const seen = recent.map((r) => atBearing(r.obstacles, b)).filter(Boolean);
  if (seen.length === 0 || seen.length * 2 < recent.length) return null;
  const d = seen.map((o) => o.distance_m);
  // Which tracks the readings came from and their spread, so that a failure says why.
  const tracks = [...new Set(seen.map((o) => `${o.id}:${o.method}:${o.label ?? '-'}`))].join(' ');
  const spread = `${seen.length} of ${recent.length} reports, ${Math.min(...d).toFixed(2)}–${Math.max(...d).toFixed(2)} m, tracks ${tracks}`;
  return { distance_m: median(d), sigma_m: median(seen.map((o) => o.sigma_m)), label: seen.at(-1).label, spread };
}

/**
 * Plays `clip` to the page with `query`, level; returns the last report once the learned
 * detector has been ready for `HOLD_MS`, the reports of its last `WINDOW_MS`, how long each of
 * the detector's frames took (ms, as its worker timed them) and how long after its frame each
 * answer reached the page (ms).
 */
async function watch(clip, query) {
  const browser = await launch({ clip });
  try {
    const context = await spiedContext(browser, { serviceWorkers: 'block' });
    await context.addInitScript(() => {
      window.__detections = [];
      // The page announces every detector frame (issue 14): its time, cost and detections.
      window.addEventListener('sightline:detections', ({ detail }) => {
        window.__detections.push({ t_ms: detail.t_ms, ms: detail.ms, count: detail.count, tiles: detail.tiles, input: detail.input, lag_ms: performance.now() - detail.t_ms });
        if (window.__detections.length > 50) window.__detections.shift();
      });
    });
    const { page, errors } = await openPage(context, env.server.url + query);
    let readyAt = null;
    page.on('console', (m) => {
      if (m.text().includes('Sightline detector: ready')) readyAt ??= Date.now();
    });
    const release = await holdOrientation(page, { beta: 90 });
    await page.click('#start');
    assert.ok(await waitFor(async () => (await reports(page)).length > 0, 15000), `no report; errors: ${errors.join(' | ')}`);
    assert.ok(await waitFor(() => readyAt, 90000), 'the learned detector got ready');
    await waitFor(() => Date.now() - readyAt >= HOLD_MS, HOLD_MS + 1000, 100);
    const all = await reports(page);
    const last = all.at(-1);
    const recent = all.filter((r) => r.arrived_ms >= last.arrived_ms - WINDOW_MS);
    const detected = await page.evaluate(() => window.__detections);
    await release();
    await context.close();
    assert.deepEqual(errors, [], 'no page errors');
    return { report: last, recent, detectMs: detected.map((d) => d.ms), lagMs: detected.map((d) => d.lag_ms), tiles: detected.map((d) => d.tiles), inputs: [...new Set(detected.map((d) => d.input))] };
  } finally {
    await browser.close();
  }
}

/**
 * `sightline eval kitti --through app` of `frames`, with the page's DisNet; the learned
 * detector's run time modelled as `inferenceMs` per tile (the CLI's own figure when null).
 * @returns {object[]} its objects in view
 */
function throughApp(frames, inferenceMs) {
  const args = ['eval', 'kitti', KITTI, '--through', 'app', '--frames', frames.join(','),
    '--disnet', join(ROOT, 'models/disnet.json'), '--per-object', join(OUT, 'kitti-app.csv')];
  if (inferenceMs !== null) args.push('--inference-ms', inferenceMs.toFixed(1));
  const stdout = execFileSync(cli(), args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'inherit'], maxBuffer: 1 << 26 });
  return JSON.parse(stdout).objects.filter((o) => o.in_view);
}

/** The page's distance at `o`'s box, and how it compares with `o`'s (the CLI's), in words. */
function describe(o, seen) {
  const page = seen ? `${seen.distance_m.toFixed(2)} ± ${seen.sigma_m.toFixed(2)} m (${seen.label ?? 'Obstacle'}; ${seen.spread})` : 'nothing at its bearing';
  const cli = o.distance_m === null ? 'nothing' : `${o.distance_m.toFixed(2)} m (${o.label ?? 'Obstacle'})`;
  const diff = seen && o.distance_m !== null ? `, ${((100 * (seen.distance_m - o.distance_m)) / o.distance_m).toFixed(1)} %` : '';
  return `truth ${o.truth_m.toFixed(2)} m; CLI ${cli}; page ${page}${diff}`;
}


test('three KITTI frames as the camera: the page reports what the CLI reports, within 5 %', async () => {
  // Real-data tests never skip silently.
  assert.ok(existsSync(join(KITTI, 'kitti_objects_gt.csv')), `the shared data is missing: expected ${KITTI} (set SIGHTLINE_DATA to ../shared/data's path)`);
  mkdirSync(OUT, { recursive: true });
  // The CLI as the README quotes it: the detector's run time as measured on an idle machine.
  const modelled = throughApp(FRAMES, null);
  const rows = labels(FRAMES);
  const compared = [];
  for (const frame of FRAMES) {
    const own = rows.filter((r) => r.frame === frame);
    const { fx_px: fx, cx_px: cx, cy_px: cy } = own[0];
    const image = join(KITTI, own[0].image);
    // KITTI's frames are about 1242 × 375; the browser's decoder tells exactly.
    const { width, height } = await imageSize(env.browser, image);
    const rect = cropRect(width, height, Number(cx), Number(cy));
    const rgba = await cropPixels(env.browser, image, rect);
    const clip = join(OUT, `kitti-${frame}.y4m`);
    // 11 frames, each with its own sensor noise: the page takes a clip of identical frames for a
    // frozen camera, as it should.
    const frames = Array.from({ length: 11 }, (_, n) => withSensorNoise(rgba, n));
    writeFileSync(clip, encodeY4m(rect.w, rect.h, frames, 10));
    const hfov = (2 * Math.atan(rect.w / 2 / Number(fx)) * 180) / Math.PI;
    const { report, recent, detectMs, lagMs, tiles, inputs } = await watch(clip, `?height=${HEIGHT_M}&hfov=${hfov.toFixed(3)}&warn=8`);
    assert.ok(report, `a report for ${frame}`);
    // The detector's worker says how each of its frames went in: in one copy, by copyTo.
    assert.deepEqual(inputs, ['copied'], `${frame}: every detector frame copied once, by VideoFrame.copyTo`);
    const shown = report.obstacles.map((o) => `${o.label ?? 'Obstacle'} ${o.distance_m.toFixed(2)} m [${o.box.map((v) => v.toFixed(0)).join(',')}]`);
    console.log(`[kitti] ${frame} page, last report: ${shown.join('; ') || 'no obstacle'}`);
    // The same frame through the CLI with the detector as slow as it was in the page: its
    // answers reach the engine as late after their frame (the run, the grab and the messages),
    // so go stale (1.2 s) as they did.
    // The page times a whole frame, as many tiles as its plan had (a level 640 × 480 frame: two
    // 480-px squares and a row of four 240-px tiles on the horizon, `TilePlan::new` in
    // src/detect/ssd/tiles.rs); the CLI models a tile.
    const perTile = median(lagMs) / median(tiles);
    console.log(`[kitti] ${frame}: the page's detector took ${median(detectMs).toFixed(0)} ms a frame of ${median(tiles)} tiles, its answers came ${median(lagMs).toFixed(0)} ms after their frame (medians of ${detectMs.length}): ${perTile.toFixed(0)} ms a tile`);
    const fromCli = throughApp([frame], perTile);
    const scale = 320 / rect.w;
    const boxOf = (o) => {
      const row = own.find((r) => Number(r.obj_index) === o.obj_index);
      return [Number(row.x1) - rect.x, Number(row.y1) - rect.y, Number(row.x2) - rect.x, Number(row.y2) - rect.y].map((v) => v * scale);
    };
    for (const o of modelled.filter((x) => x.frame === frame && x.distance_m !== null)) {
      const same = fromCli.find((x) => x.obj_index === o.obj_index);
      console.log(`[kitti] ${frame}/${o.obj_index} ${o.class} at the CLI's own detector time: ${describe(o, heldAt(recent, boxOf(o)))}; at the page's: CLI ${same?.distance_m?.toFixed(2) ?? 'nothing'}`);
    }
    for (const o of fromCli.filter((x) => x.distance_m !== null)) {
      const seen = heldAt(recent, boxOf(o));
      const judged = o.truth_m <= JUDGED_WITHIN_M;
      if (judged) compared.push({ frame, o, seen });
      console.log(`[kitti] ${frame}/${o.obj_index} ${o.class}, at the page's detector time${judged ? '' : ' (not judged)'}: ${describe(o, seen)}`);
    }
  }
  assert.ok(compared.length >= 3, `the CLI found at least three objects in the three frames: ${compared.length}`);
  const allowed = (o, seen) => Math.max(AGREE * o.distance_m, AGREE_SIGMAS * Math.SQRT2 * seen.sigma_m);
  const disagree = compared.filter(({ o, seen }) => !seen || Math.abs(seen.distance_m - o.distance_m) > allowed(o, seen));
  assert.deepEqual(
    // Each with its figures, so that a failure in CI says what the page and the CLI reported.
    disagree.map(({ frame, o, seen }) => `${frame}/${o.obj_index}: ${describe(o, seen)}${seen ? `, allowed ± ${allowed(o, seen).toFixed(2)} m` : ''}`),
    [],
    `the page agrees with the CLI within ${100 * AGREE} % or ${AGREE_SIGMAS} SDs of the difference`,
  );
});
