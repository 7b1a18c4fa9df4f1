/**
 * KITTI frames as a phone's camera would see them, for the browser runs that play them
 * (`kitti.test.mjs`, `scripts/slow-detector.mjs`): the shared data's labels, the 4:3 view around
 * a frame's principal point that `sightline eval kitti --through app` cuts, and its pixels
 * decoded by the browser. KITTI is development data (CC BY-NC-SA 3.0), never shipped.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT } from './helpers.mjs';

/** Where the shared data is (`SIGHTLINE_DATA`, or `../shared/data` beside the project). */
export const DATA = process.env.SIGHTLINE_DATA ?? join(ROOT, '../shared/data');
/** The KITTI frames with their labels. */
export const KITTI = join(DATA, 'kitti_object_tiny');

/** The labelled objects of `frames` (rows of kitti_objects_gt.csv as objects of strings). */
export function labels(frames) {
  const [header, ...lines] = readFileSync(join(KITTI, 'kitti_objects_gt.csv'), 'utf8').trim().split('\n');
  const keys = header.split(',');
  return lines
    .map((line) => Object.fromEntries(line.split(',').map((v, i) => [keys[i], v])))
    .filter((row) => frames.includes(row.frame));
}

/**
 * The 4:3 view of a `w × h` frame around its principal point, as the CLI's `View::Crop`
 * (cli/src/eval/through_app.rs); the width made even for 4:2:0 (at most one column less).
 */
export function cropRect(w, h, cx, cy) {
  const halfH0 = Math.floor(Math.min(cy, h - cy));
  const halfW = Math.floor(Math.min(cx, w - cx));
  const halfH = Math.min(halfH0, halfW * 0.75);
  const ch = 2 * halfH;
  const cw = Math.round((ch * 4) / 3);
  const x = Math.max(0, Math.round(cx - cw / 2));
  const y = Math.max(0, Math.round(cy - ch / 2));
  return { x, y, w: cw - (cw % 2), h: ch };
}

/** The size of image `file` (a JPEG), as the browser decodes it (pixels). */
export async function imageSize(browser, file) {
  const page = await browser.newPage();
  try {
    return await page.evaluate(async (url) => {
      const i = new Image();
      i.src = url;
      await i.decode();
      return { width: i.naturalWidth, height: i.naturalHeight };
    }, `data:image/jpeg;base64,${readFileSync(file).toString('base64')}`);
  } finally {
    await page.close();
  }
}

/**
 * Decodes `file` (a JPEG) in the browser and returns the RGBA of `rect`, scaled to
 * `out` (`{w, h}`, pixels; `rect`'s own size when not given).
 */
export async function cropPixels(browser, file, rect, out = rect) {
  const page = await browser.newPage();
  try {
    const url = `data:image/jpeg;base64,${readFileSync(file).toString('base64')}`;
    const b64 = await page.evaluate(async ({ url, rect, out }) => {
      const image = new Image();
      image.src = url;
      await image.decode();
      const canvas = new OffscreenCanvas(out.w, out.h);
      const g = canvas.getContext('2d');
      g.drawImage(image, rect.x, rect.y, rect.w, rect.h, 0, 0, out.w, out.h);
      const data = g.getImageData(0, 0, out.w, out.h).data;
      let s = '';
      for (let i = 0; i < data.length; i += 0x8000) s += String.fromCharCode(...data.subarray(i, i + 0x8000));
      return btoa(s);
    }, { url, rect, out: { w: out.w, h: out.h } });
    return Buffer.from(b64, 'base64');
  } finally {
    await page.close();
  }
}

/** Share of the narrower of two boxes' columns that they share (`observe::column_overlap`). */
export function columnOverlap(a, b) {
  const shared = Math.max(0, Math.min(a[2], b[2]) - Math.max(a[0], b[0]));
  const narrower = Math.min(a[2] - a[0], b[2] - b[0]);
  return narrower > 0 ? shared / narrower : 0;
}
