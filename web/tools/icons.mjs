#!/usr/bin/env node
/**
 * Draws Sightline's app icons once (the PNGs in icons/ are committed):
 *     node web/tools/icons.mjs icons
 * A yellow dot (the walker's eye) sending three white arcs ahead (the spoken warning) on navy.
 * `maskable-*` keep everything inside the central 80 % safe zone; `icon-*` use the full square.
 */
import { writeFileSync, mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { encodePng } from '../sample/png.mjs';

const NAVY = [11, 29, 58];
const YELLOW = [255, 214, 10];
const WHITE = [255, 255, 255];

/** The colour at (x, y) in unit coordinates, with the drawing scaled by `scale` about the centre. */
function colourAt(x, y, scale) {
  const u = (x - 0.5) / scale + 0.5;
  const v = (y - 0.5) / scale + 0.5;
  const dx = u - 0.36;
  const dy = v - 0.5;
  const r = Math.hypot(dx, dy);
  if (r < 0.12) return YELLOW;
  const angle = Math.abs(Math.atan2(dy, dx));
  if (angle < Math.PI / 4) {
    for (const radius of [0.24, 0.34, 0.44]) if (Math.abs(r - radius) < 0.028) return WHITE;
  }
  return NAVY;
}

/** Renders a `size`² icon with 4×4 supersampling. */
function icon(size, scale) {
  const rgba = new Uint8Array(size * size * 4);
  const s = 4;
  for (let j = 0; j < size; j++) {
    for (let i = 0; i < size; i++) {
      const sum = [0, 0, 0];
      for (let sj = 0; sj < s; sj++) {
        for (let si = 0; si < s; si++) {
          const c = colourAt((i + (si + 0.5) / s) / size, (j + (sj + 0.5) / s) / size, scale);
          for (let k = 0; k < 3; k++) sum[k] += c[k];
        }
      }
      const p = (j * size + i) * 4;
      for (let k = 0; k < 3; k++) rgba[p + k] = Math.round(sum[k] / (s * s));
      rgba[p + 3] = 255;
    }
  }
  return encodePng(size, size, rgba);
}

const dir = process.argv[2] ?? 'icons';
mkdirSync(dir, { recursive: true });
for (const size of [192, 512]) {
  writeFileSync(join(dir, `icon-${size}.png`), icon(size, 1.0));
  writeFileSync(join(dir, `maskable-${size}.png`), icon(size, 0.78));
}
console.error(`icons written to ${dir}`);
