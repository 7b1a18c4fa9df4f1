/**
 * How a worker puts a transferred camera frame into its WASM module's input buffer; shared by
 * the engine's worker and the learned detector's.
 *
 * A frame of the buffer's size goes in by `VideoFrame.copyTo`, straight into WASM memory (one
 * copy: `copied`). Where there is no `VideoFrame`, or the frame has another size, it is drawn at
 * the buffer's size and its pixels read and written (two copies: `drawn`).
 */

/**
 * Puts `bitmap` (an `ImageBitmap`, transferred; always closed here) into a module's buffer of
 * `width × height` pixels. `context` is a 2D context of that size to draw on; `copy(frame)`
 * copies a `VideoFrame` into the buffer (the module's `copyFrame`) and `write(rgba)` writes
 * drawn pixels. Returns `'copied'` or `'drawn'`.
 */
export async function inputFrame(bitmap, { width, height, context, copy, write }) {
  if (typeof VideoFrame === 'undefined' || bitmap.width !== width || bitmap.height !== height) {
    try {
      context.drawImage(bitmap, 0, 0, width, height);
    } finally {
      bitmap.close();
    }
    write(context.getImageData(0, 0, width, height).data);
    return 'drawn';
  }
  const frame = new VideoFrame(bitmap, { timestamp: 0 });
  bitmap.close();
  try {
    await copy(frame);
  } finally {
    frame.close();
  }
  return 'copied';
}
