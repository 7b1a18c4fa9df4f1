/**
 * An independent pinhole renderer for synthetic test scenes, derived from first principles
 * (it shares no code with the Rust core, so a bug in one cannot hide the same bug in the other).
 *
 * World frame: x to the right, y straight ahead (the walking direction), z up; metres.
 * The camera stands at (x_m, y_m, height_m), looks along +y tilted down by `pitch_deg`, with
 * square pixels, the principal point at the image centre and the field of view `hfov_deg`
 * measured across the image's longer side. Image rows go down, columns go right; pixel (i, j)
 * covers [i, i+1) × [j, j+1), sampled `supersample`² times.
 *
 * The scene: a flat floor z = 0 of irregular beige/grey tiles, a wall across the room at
 * y = wall_y_m, and one box obstacle standing on the floor.
 */

const DEG = Math.PI / 180;

/** A 32-bit integer hash of up to three integers (deterministic texture noise). */
function hash3(a, b, c) {
  let h = Math.imul(a | 0, 0x27d4eb2d) ^ Math.imul(b | 0, 0x165667b1) ^ Math.imul(c | 0, 0x9e3779b1);
  h = Math.imul(h ^ (h >>> 15), 0x85ebca6b);
  h = Math.imul(h ^ (h >>> 13), 0xc2b2ae35);
  return (h ^ (h >>> 16)) >>> 0;
}

/** A hash mapped to [0, 1). */
const unit = (a, b, c) => hash3(a, b, c) / 4294967296;

/**
 * Floor colour at (x, y): tiles 0.45 m deep in rows, each row shifted by a random offset and
 * each tile of random length (0.35–0.65 m), so the grid is irregular; per-tile intensity
 * 90–160 with a beige tint, plus fine 1 cm noise (±4).
 */
export function floorColour(x, y) {
  const rowDepth = 0.45;
  const row = Math.floor(y / rowDepth);
  const shift = unit(row, 7, 1) * 0.6;
  // Irregular lengths: a tile index from a jittered 0.5 m lattice.
  const u = (x + shift) / 0.5;
  let col = Math.floor(u);
  const edge = 0.5 + (unit(row, col, 2) - 0.5) * 0.6; // where this cell's split falls, 0.2–0.8
  col = u - col < edge ? 2 * col : 2 * col + 1;
  const tile = 90 + unit(row, col, 3) * 70;
  const beige = 0.6 + unit(row, col, 4) * 0.4; // how warm the tile is
  const noise = (unit(Math.floor(x * 100), Math.floor(y * 100), 5) - 0.5) * 8;
  const i = tile + noise;
  return [i * (1 + 0.08 * beige), i, i * (1 - 0.14 * beige)];
}

/** Wall colour at (x, z): pale painted plaster with faint large-scale variation. */
function wallColour(x, z) {
  const n = (unit(Math.floor(x * 50), Math.floor(z * 50), 6) - 0.5) * 8;
  const i = 196 + n - 8 * Math.min(z, 2.5) / 2.5;
  return [i, i * 0.98, i * 0.93];
}

/**
 * The box's colour on a face: dark blue-grey with mild shading (top lit, sides darker, a
 * slight darkening towards the floor).
 * @param {'front'|'back'|'side'|'top'} face
 */
function boxColour(box, face, z) {
  const base = box.colour ?? [52, 60, 78];
  const light = { front: 1.0, back: 0.75, side: 0.82, top: 1.25 }[face];
  const ao = 0.88 + 0.12 * Math.min(1, z / Math.max(box.height_m, 1e-6));
  return base.map((c) => c * light * ao);
}

/**
 * Entry distance of a ray into an axis-aligned box, and the face it enters, or null.
 * @returns {{t: number, face: string}|null}
 */
function hitBox(px, py, pz, dx, dy, dz, b) {
  let t0 = -Infinity;
  let t1 = Infinity;
  let face = 'front';
  const slabs = [
    [px, dx, b.x0, b.x1, 'side', 'side'],
    [py, dy, b.y0, b.y1, 'front', 'back'],
    [pz, dz, 0, b.height_m, 'bottom', 'top'],
  ];
  for (const [p, d, lo, hi, loFace, hiFace] of slabs) {
    if (Math.abs(d) < 1e-12) {
      if (p < lo || p > hi) return null;
      continue;
    }
    let ta = (lo - p) / d;
    let tb = (hi - p) / d;
    let entering = loFace;
    if (ta > tb) {
      [ta, tb] = [tb, ta];
      entering = hiFace;
    }
    if (ta > t0) {
      t0 = ta;
      face = entering;
    }
    t1 = Math.min(t1, tb);
    if (t0 > t1) return null;
  }
  return t0 > 1e-9 ? { t: t0, face } : null;
}

/**
 * The camera's pixel geometry for a `width × height` image.
 * @returns {{f: number, cx: number, cy: number}} focal length and principal point (pixels)
 */
export function pixelCamera(width, height, hfovDeg) {
  return { f: Math.max(width, height) / 2 / Math.tan((hfovDeg * DEG) / 2), cx: width / 2, cy: height / 2 };
}

/**
 * The box's footprint rectangle in world coordinates.
 * @param {{x_m: number, y_near_m: number, width_m: number, depth_m: number, height_m: number}} box
 */
export function boxBounds(box) {
  return {
    x0: box.x_m - box.width_m / 2,
    x1: box.x_m + box.width_m / 2,
    y0: box.y_near_m,
    y1: box.y_near_m + box.depth_m,
    height_m: box.height_m,
    colour: box.colour,
  };
}

/**
 * What a walker needs to know about the box: the horizontal distance from the camera to the
 * nearest point of its footprint, and the bearing of its centre (degrees, positive right).
 */
export function truthOf(scene) {
  const { camera, box } = scene;
  const b = boxBounds(box);
  const cx = camera.x_m ?? 0;
  const cy = camera.y_m ?? 0;
  const dx = Math.max(b.x0 - cx, 0, cx - b.x1);
  const dy = Math.max(b.y0 - cy, 0, cy - b.y1);
  const centreY = (b.y0 + b.y1) / 2;
  return {
    distance_m: Math.hypot(dx, dy),
    bearing_deg: Math.atan2(box.x_m - cx, centreY - cy) / DEG,
  };
}

/**
 * Renders one frame of `scene` as RGBA.
 * @param {object} scene `{ camera: {height_m, pitch_deg, hfov_deg, x_m?, y_m?}, box, wall_y_m }`
 * @param {number} width pixels
 * @param {number} height pixels
 * @param {number} [supersample] samples per pixel side (anti-aliasing)
 * @returns {Uint8ClampedArray} width × height × 4 bytes
 */
export function renderFrame(scene, width, height, supersample = 2) {
  const { camera } = scene;
  const { f, cx, cy } = pixelCamera(width, height, camera.hfov_deg);
  const pitch = camera.pitch_deg * DEG;
  // Camera axes in the world: forward F, image right R, image down D (orthonormal).
  const F = [0, Math.cos(pitch), -Math.sin(pitch)];
  const D = [0, -Math.sin(pitch), -Math.cos(pitch)];
  const [px, py, pz] = [camera.x_m ?? 0, camera.y_m ?? 0, camera.height_m];
  const box = boxBounds(scene.box);
  const wallY = scene.wall_y_m ?? 10;
  const out = new Uint8ClampedArray(width * height * 4);
  const s = supersample;
  for (let j = 0; j < height; j++) {
    for (let i = 0; i < width; i++) {
      let r = 0;
      let g = 0;
      let bl = 0;
      for (let sj = 0; sj < s; sj++) {
        for (let si = 0; si < s; si++) {
          // 1. The ray through this sub-pixel: F + a·R + b·D with R = (1, 0, 0).
          const a = (i + (si + 0.5) / s - cx) / f;
          const b = (j + (sj + 0.5) / s - cy) / f;
          const dx = a;
          const dy = F[1] + b * D[1];
          const dz = F[2] + b * D[2];
          // 2. The nearest surface it meets: floor, wall or box.
          let t = Infinity;
          let colour = [235, 238, 242]; // above everything: a bright ceiling light
          if (dz < 0) {
            t = -pz / dz;
            colour = null;
          }
          if (dy > 0) {
            const tw = (wallY - py) / dy;
            if (tw < t) {
              t = tw;
              colour = wallColour(px + tw * dx, pz + tw * dz);
            }
          }
          const hit = hitBox(px, py, pz, dx, dy, dz, box);
          if (hit && hit.t < t) {
            t = hit.t;
            colour = boxColour(box, hit.face, pz + t * dz);
          }
          // 3. Floor texture is looked up last, only when the floor is what the ray sees.
          if (colour === null) colour = floorColour(px + t * dx, py + t * dy);
          r += colour[0];
          g += colour[1];
          bl += colour[2];
        }
      }
      const n = s * s;
      const k = (j * width + i) * 4;
      out[k] = r / n;
      out[k + 1] = g / n;
      out[k + 2] = bl / n;
      out[k + 3] = 255;
    }
  }
  return out;
}
