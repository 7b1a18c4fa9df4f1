/**
 * YUV4MPEG2 clips for Chromium's fake camera (`--use-file-for-fake-video-capture`): header
 * `YUV4MPEG2 W… H… F30:1 Ip A1:1 C420jpeg` (F30:1 unless told another rate), then per frame
 * `FRAME\n` and the Y, U, V planes (4:2:0, chroma averaged over 2×2 blocks, BT.601 limited
 * range). Chromium loops the clip.
 */

/** Clamps and rounds to a byte. */
const byte = (v) => Math.max(0, Math.min(255, Math.round(v)));

/**
 * Converts RGBA to planar I420 (width and height must be even).
 * @returns {Buffer} Y (w·h) then U and V ((w/2)·(h/2) each)
 */
export function i420FromRgba(width, height, rgba) {
  if (width % 2 || height % 2) throw new RangeError('4:2:0 needs an even width and height');
  const ySize = width * height;
  const cSize = ySize / 4;
  const out = Buffer.alloc(ySize + 2 * cSize);
  for (let p = 0; p < ySize; p++) {
    const r = rgba[4 * p] / 255;
    const g = rgba[4 * p + 1] / 255;
    const b = rgba[4 * p + 2] / 255;
    out[p] = byte(16 + 65.481 * r + 128.553 * g + 24.966 * b);
  }
  for (let cy = 0; cy < height / 2; cy++) {
    for (let cx = 0; cx < width / 2; cx++) {
      let r = 0;
      let g = 0;
      let b = 0;
      for (const [dx, dy] of [[0, 0], [1, 0], [0, 1], [1, 1]]) {
        const p = (2 * cy + dy) * width + 2 * cx + dx;
        r += rgba[4 * p] / 1020;
        g += rgba[4 * p + 1] / 1020;
        b += rgba[4 * p + 2] / 1020;
      }
      const c = cy * (width / 2) + cx;
      out[ySize + c] = byte(128 - 37.797 * r - 74.203 * g + 112.0 * b);
      out[ySize + cSize + c] = byte(128 + 112.0 * r - 93.786 * g - 18.214 * b);
    }
  }
  return out;
}

/**
 * A whole `.y4m` file from RGBA frames of one size.
 * @param {number} width
 * @param {number} height
 * @param {Array<Uint8Array|Uint8ClampedArray>} frames
 * @param {number} [fps] frames per second (whole)
 * @returns {Buffer}
 */
export function encodeY4m(width, height, frames, fps = 30) {
  const parts = [Buffer.from(`YUV4MPEG2 W${width} H${height} F${fps}:1 Ip A1:1 C420jpeg\n`, 'latin1')];
  for (const rgba of frames) {
    parts.push(Buffer.from('FRAME\n', 'latin1'), i420FromRgba(width, height, rgba));
  }
  return Buffer.concat(parts);
}
