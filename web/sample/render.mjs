#!/usr/bin/env node
/**
 * Renders Sightline's bundled sample recording: a synthetic walk towards a box on a tiled
 * floor, as the app's recording format (`recording.json` + PNG frames at the working size).
 *
 *     node web/sample/render.mjs OUT_DIR
 *
 * The walk: camera 1.4 m above the floor, pitched 35° down (with a gentle ±0.6° walking bob),
 * 65° field of view across the long side; the box's front face starts 5 m ahead and the walker
 * stops 0.9 m from it after 12 s; frames at 10 fps, orientation samples every 50 ms.
 * `truth` holds, per frame, the horizontal distance to the box's nearest footprint point and
 * the bearing of its centre. The frame renderer is exported for tests (`renderFrame`).
 */
import { mkdirSync, writeFileSync, readdirSync, unlinkSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { encodePng } from './png.mjs';
import { renderFrame, truthOf, pixelCamera } from './scene.mjs';

export { renderFrame, truthOf, pixelCamera } from './scene.mjs';
export { encodeY4m } from './y4m.mjs';

/** The walk's fixed parameters. */
export const WALK = {
  width_px: 320,
  height_px: 240,
  camera_height_m: 1.4,
  pitch_deg: 35,
  bob_deg: 0.6,
  hfov_deg: 65,
  fps: 10,
  duration_ms: 12000,
  sample_interval_ms: 50,
  box: { x_m: 0, y_near_m: 5.0, width_m: 0.6, depth_m: 0.4, height_m: 0.8 },
  end_distance_m: 0.9,
  wall_y_m: 10,
};

/** Camera pitch at time t (degrees): the walk's bob, one cycle per ~1.1 s. */
export function pitchAt(tMs, walk = WALK) {
  return walk.pitch_deg + walk.bob_deg * Math.sin((2 * Math.PI * tMs) / 1100);
}

/** The scene at time t: the walker advances at constant speed towards the box. */
export function sceneAt(tMs, walk = WALK) {
  const travel_m = walk.box.y_near_m - walk.end_distance_m;
  const lastFrameMs = walk.duration_ms - 1000 / walk.fps;
  return {
    camera: {
      height_m: walk.camera_height_m,
      pitch_deg: pitchAt(tMs, walk),
      hfov_deg: walk.hfov_deg,
      x_m: 0,
      y_m: (travel_m * Math.min(tMs, lastFrameMs)) / lastFrameMs,
    },
    box: walk.box,
    wall_y_m: walk.wall_y_m,
  };
}

/** The engine configuration that describes how the frames were made. */
export function walkConfig(walk = WALK) {
  const { f } = pixelCamera(walk.width_px, walk.height_px, walk.hfov_deg);
  return {
    width_px: walk.width_px,
    height_px: walk.height_px,
    camera: {
      focal_per_long_side: f / Math.max(walk.width_px, walk.height_px),
      principal_point_rel: [0.5, 0.5],
      calibrated: true,
      focal_rel_sigma: 0.02,
    },
    camera_height_m: walk.camera_height_m,
    warn: { warn_distance_m: 2.5, close_distance_m: 1.0, repeat_interval_ms: 4000 },
  };
}

/** Writes the recording into `dir` (frames replaced, stale frames removed). */
export function writeWalk(dir, walk = WALK) {
  mkdirSync(dir, { recursive: true });
  for (const name of readdirSync(dir)) {
    if (/^frame_\d+\.png$/.test(name)) unlinkSync(join(dir, name));
  }
  const frames = [];
  const truth = [];
  const frameMs = 1000 / walk.fps;
  for (let n = 0; n * frameMs < walk.duration_ms; n++) {
    const t_ms = n * frameMs;
    const scene = sceneAt(t_ms, walk);
    const file = `frame_${String(n).padStart(4, '0')}.png`;
    writeFileSync(join(dir, file), encodePng(walk.width_px, walk.height_px, renderFrame(scene, walk.width_px, walk.height_px)));
    frames.push({ t_ms, file });
    const { distance_m, bearing_deg } = truthOf(scene);
    truth.push({ t_ms, distance_m: round(distance_m, 4), bearing_deg: round(bearing_deg, 3) });
  }
  const orientation = [];
  for (let t_ms = 0; t_ms < walk.duration_ms; t_ms += walk.sample_interval_ms) {
    orientation.push({
      t_ms,
      screen_angle_deg: 0,
      reading: { kind: 'euler', alpha_deg: 0, beta_deg: round(90 - pitchAt(t_ms, walk), 4), gamma_deg: 0 },
    });
  }
  const recording = {
    format: 'sightline-recording',
    version: 1,
    description:
      'Synthetic walk (web/sample/render.mjs): camera 1.4 m high, 35° down, 65° FOV; a 0.6 × 0.4 × 0.8 m box from 5 m to 0.9 m ahead on a tiled floor.',
    config: walkConfig(walk),
    frames,
    orientation,
    truth,
  };
  writeFileSync(join(dir, 'recording.json'), `${JSON.stringify(recording, null, 1)}\n`);
  return recording;
}

/** Rounds to `digits` decimals. */
function round(x, digits) {
  const k = 10 ** digits;
  return Math.round(x * k) / k;
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  const dir = process.argv[2];
  if (!dir) {
    console.error('usage: node web/sample/render.mjs OUT_DIR');
    process.exit(2);
  }
  const started = Date.now();
  const recording = writeWalk(dir);
  console.error(`rendered ${recording.frames.length} frames into ${dir} in ${Date.now() - started} ms`);
}
