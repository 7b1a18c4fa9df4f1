/**
 * The page's pure logic, in Node (no browser): settings from links, working size, engine
 * configuration, orientation samples, the recording player's timeline, the watchdog, and the
 * sample renderer's PNG/Y4M encoders and geometry. (The feedback's unit tests are in web/tests/.)
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { inflateSync } from 'node:zlib';
import { resolveSettings, workingSize, engineConfig, DEFAULTS } from '../../web/js/settings.js';
import { sampleFromEvent } from '../../web/js/orientation.js';
import { RecordingPlayer } from '../../web/js/sample.js';
import { Watchdog } from '../../web/js/watchdog.js';
import { classifyCameraError } from '../../web/js/camera.js';
import { crc32, encodePng } from '../../web/sample/png.mjs';
import { i420FromRgba, encodeY4m } from '../../web/sample/y4m.mjs';
import { renderFrame, truthOf, pixelCamera } from '../../web/sample/scene.mjs';
import { parseWarning, boxAt } from './helpers.mjs';

test('link settings override stored ones and are validated', () => {
  const { settings, errors, fromQuery } = resolveSettings('?height=1.2&hfov=70&warn=4&close=0.8&repeat=6&source=sample', { height: 1.6, warn: 3 });
  assert.deepEqual(
    { ...settings },
    { ...DEFAULTS, height: 1.2, hfov: 70, warn: 4, close: 0.8, repeat: 6, source: 'sample' },
  );
  assert.deepEqual(errors, []);
  assert.deepEqual(fromQuery.sort(), ['close', 'height', 'hfov', 'repeat', 'source', 'warn']);
  assert.equal(resolveSettings('', { height: 1.6 }).settings.height, 1.6);
});

test('bad link values are dropped with a reason, the rest still apply', () => {
  for (const query of ['height=0', 'height=abc', 'height=', 'height=NaN', 'height=Infinity', 'hfov=200', 'warn=9', 'repeat=0.1', 'source=cloud']) {
    const { settings, errors } = resolveSettings(`?${query}&close=0.5`);
    assert.equal(errors.length, 1, query);
    assert.equal(settings.close, 0.5, query);
    const key = query.split('=')[0];
    assert.equal(settings[key], DEFAULTS[key], query);
  }
  const tangled = resolveSettings('?warn=1&close=2&hfov=60&focal=0.8');
  assert.equal(tangled.settings.close, 1);
  assert.equal(tangled.settings.hfov, null);
  assert.equal(tangled.errors.length, 2);
});

test('working size keeps the aspect with the long side at 320 px', () => {
  assert.deepEqual(workingSize(640, 480), { width: 320, height: 240 });
  assert.deepEqual(workingSize(1280, 720), { width: 320, height: 180 });
  assert.deepEqual(workingSize(480, 640), { width: 240, height: 320 });
  assert.deepEqual(workingSize(1920, 1080), { width: 320, height: 180 });
  assert.deepEqual(workingSize(200, 150), { width: 200, height: 150 }, 'never upscaled');
});

test('engine configuration: a field of view or focal length goes to the core as stated_focal', () => {
  const { settings } = resolveSettings('?height=1.3&hfov=90&warn=5&repeat=3');
  const config = engineConfig(settings, 320, 240);
  assert.equal(config.width_px, 320);
  assert.equal(config.camera_height_m, 1.3);
  assert.deepEqual(config.stated_focal, { hfov_deg: 90 }, 'the core turns it into a focal length');
  assert.equal(config.camera, undefined);
  assert.deepEqual(config.warn, {
    warn_distance_m: 5,
    close_distance_m: 1,
    repeat_interval_ms: 3000,
    directions: 'sides',
    units: 'metres',
    step_length_m: 0.7,
  });
  const plain = engineConfig(resolveSettings('').settings, 320, 240);
  assert.equal(plain.camera, undefined, 'no camera given: the core default (uncalibrated) applies');
  assert.equal(plain.stated_focal, undefined);
  assert.deepEqual(engineConfig(resolveSettings('?focal=0.9').settings, 320, 240).stated_focal, { focal_per_long_side: 0.9 });
});

test('orientation events: all-null dropped, others become euler samples', () => {
  assert.equal(sampleFromEvent({ alpha: null, beta: null, gamma: null }, 0, 5), null);
  assert.equal(sampleFromEvent({}, 0, 5), null);
  assert.deepEqual(sampleFromEvent({ alpha: null, beta: 60, gamma: 1 }, 90, 12.5), {
    t_ms: 12.5,
    screen_angle_deg: 90,
    reading: { kind: 'euler', alpha_deg: null, beta_deg: 60, gamma_deg: 1 },
  });
});

test('camera errors: no device plays the sample, refusal does not', () => {
  assert.equal(classifyCameraError({ name: 'NotFoundError' }), 'no-camera');
  assert.equal(classifyCameraError({ name: 'OverconstrainedError' }), 'no-camera');
  assert.equal(classifyCameraError({ name: 'NoMediaDevices' }), 'no-camera');
  assert.equal(classifyCameraError({ name: 'NotAllowedError' }), 'denied');
  assert.equal(classifyCameraError({ name: 'NotReadableError' }), 'other');
});

test('recording player: samples in order, newest due frame, loops shifted forward', () => {
  const recording = {
    frames: [0, 100, 200].map((t_ms, i) => ({ t_ms, file: `f${i}.png` })),
    orientation: [0, 50, 100, 150, 200, 250].map((t_ms) => ({ t_ms, reading: { kind: 'euler' } })),
  };
  const player = new RecordingPlayer(recording);
  assert.equal(player.periodMs, 300);
  let step = player.advance(0);
  assert.deepEqual(step.samples.map((s) => s.t_ms), [0]);
  assert.equal(step.frame.index, 0);
  step = player.advance(210); // frame 1 is skipped: frame 2 is the newest due
  assert.deepEqual(step.samples.map((s) => s.t_ms), [50, 100, 150, 200]);
  assert.deepEqual(step.frame, { index: 2, file: 'f2.png', t_ms: 200 });
  assert.equal(player.advance(220).frame, null, 'nothing new');
  step = player.advance(420);
  assert.deepEqual(step.samples.map((s) => s.t_ms), [250, 300, 350, 400]);
  assert.deepEqual(step.frame, { index: 1, file: 'f1.png', t_ms: 400 });
  assert.equal(player.recordingTime(400), 100);
  // Time only moves forward across loops.
  let last = -1;
  for (let t = 420; t < 3000; t += 37) {
    for (const s of player.advance(t).samples) {
      assert.ok(s.t_ms > last);
      last = s.t_ms;
    }
  }
  assert.throws(() => new RecordingPlayer({ frames: [] }));
});

test('watchdog: stalls after a second without reports (longer on a slow phone or while starting), gives up after restarts that bring nothing back', () => {
  const dog = new Watchdog({ stallMs: 1000, startupMs: 10000, maxRestarts: 3 });
  assert.equal(dog.stalled(5000), false, 'not armed');
  dog.arm(0, { starting: true });
  assert.equal(dog.stalled(9000), false, 'an engine starting may take a while');
  for (let t = 9000; t <= 10000; t += 100) dog.report(t);
  assert.equal(dog.stalled(11000), false);
  assert.equal(dog.stalled(11001), true, 'a second without a report');
  assert.equal(dog.stalled(11600, true), false, 'a frame being processed: the engine is busy, not dead');
  assert.equal(dog.late(11600), true, 'but late: the page says the phone is slow');
  assert.equal(dog.stalled(13001, true), true, 'busy for 3 s: stopped');
  assert.deepEqual([1, 2, 3].map((k) => dog.restart(12000 + k * 1000)), ['restart', 'restart', 'restart']);
  assert.equal(dog.restart(16000), 'give-up', 'restarts in a row with no report between');
  dog.disarm();
  assert.equal(dog.stalled(1e9), false);
  // A slow phone: reports every 1.5 s. The limit follows the median gap; restarts that each
  // bring reports back are never given up on.
  const slow = new Watchdog();
  slow.arm(0);
  let t = 0;
  for (let k = 0; k < 12; k++) slow.report((t += 1500));
  assert.equal(slow.limitMs(), 6000);
  assert.equal(slow.limitMs(true), 6000);
  assert.equal(slow.stalled(t + 5000), false);
  assert.equal(slow.slow, true, 'and it is said to be slow');
  for (let k = 0; k < 10; k++) {
    assert.equal(slow.restart((t += 7000)), 'restart');
    slow.report((t += 3000));
  }
});

test('phrases parse as the e2e tests read them', () => {
  assert.deepEqual(parseWarning('Obstacle, 2.5 metres, ahead'), { distance_m: 2.5, direction: 'ahead' });
  assert.deepEqual(parseWarning('Obstacle, 1 metre, left'), { distance_m: 1, direction: 'left' });
  assert.equal(parseWarning('Starting Sightline.'), null);
  assert.deepEqual(parseWarning('Person, 1 metre, right'), { distance_m: 1, direction: 'right' });
  assert.equal(parseWarning('Obstacle, 2 metres, ahead.'), null, "an answer to \"what's ahead?\"");
  assert.deepEqual(parseWarning('Obstacle, about 2 and a half metres, 11 o\'clock'), { distance_m: 2.5, direction: 'left' });
  assert.deepEqual(parseWarning('Obstacle, under 1 metre, 12 o\'clock'), { distance_m: 0.5, direction: 'ahead' });
  assert.deepEqual(parseWarning('Obstacle, about 3 metres, 2 o\'clock'), { distance_m: 3, direction: 'right' });
});

test('PNG: CRC-32 check value, and the image round-trips through inflate + Up filter', () => {
  assert.equal(crc32(Buffer.from('123456789')), 0xcbf43926);
  const rgba = new Uint8Array(3 * 2 * 4).map((_, i) => (i * 37) % 256);
  const png = encodePng(3, 2, rgba);
  assert.deepEqual([...png.subarray(1, 4)], [0x50, 0x4e, 0x47]);
  const idatAt = png.indexOf('IDAT');
  const raw = inflateSync(png.subarray(idatAt + 4, idatAt + 4 + png.readUInt32BE(idatAt - 4)));
  const rows = [raw.subarray(1, 10), raw.subarray(11, 20)];
  assert.deepEqual([raw[0], raw[10]], [0, 2]);
  for (let x = 0; x < 3; x++) {
    for (let c = 0; c < 3; c++) {
      assert.equal(rows[0][x * 3 + c], rgba[x * 4 + c]);
      assert.equal((rows[0][x * 3 + c] + rows[1][x * 3 + c]) & 255, rgba[12 + x * 4 + c]);
    }
  }
});

test('Y4M: header, frame markers and BT.601 limited-range planes', () => {
  const white = new Uint8Array(4 * 2 * 4).fill(255);
  const planes = i420FromRgba(4, 2, white);
  assert.equal(planes.length, 8 + 2 + 2);
  assert.deepEqual([...planes.subarray(0, 8)], Array(8).fill(235));
  assert.deepEqual([...planes.subarray(8)], [128, 128, 128, 128]);
  const clip = encodeY4m(4, 2, [white, white]);
  const header = 'YUV4MPEG2 W4 H2 F30:1 Ip A1:1 C420jpeg\n';
  assert.equal(clip.subarray(0, header.length).toString('latin1'), header);
  assert.equal(clip.length, header.length + 2 * (6 + 12));
});

test('renderer: the box foot lands on the row the pinhole model predicts', () => {
  // Camera 1.4 m high, 35° down, 65° FOV; box front face 2 m ahead: its foot is 34.99° below
  // the horizontal, i.e. on the optical axis's row (the image centre).
  const scene = { camera: { height_m: 1.4, pitch_deg: Math.atan(1.4 / 2) * (180 / Math.PI), hfov_deg: 65 }, box: boxAt(2, 0), wall_y_m: 10 };
  const rgba = renderFrame(scene, 64, 48, 2);
  const luma = (x, y) => rgba[(y * 64 + x) * 4 + 1];
  // Centre column: box (dark) just above the centre row, floor (light) just below.
  assert.ok(luma(32, 22) < 80, `box above the foot: ${luma(32, 22)}`);
  assert.ok(luma(32, 25) > 85, `floor below the foot: ${luma(32, 25)}`);
  assert.equal(truthOf(scene).distance_m, 2);
  const { f } = pixelCamera(320, 240, 90);
  assert.ok(Math.abs(f - 160) < 1e-9);
  const left = truthOf({ camera: {}, box: boxAt(4, -14) });
  assert.ok(Math.abs(left.distance_m - 4) < 1e-9 && Math.abs(left.bearing_deg + 14) < 1e-9);
});
