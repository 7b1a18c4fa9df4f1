/**
 * The preview: the frame being analysed, drawn for a sighted helper (the canvas is hidden from
 * screen readers). The engine also reads the frame's pixels back from it where a bitmap cannot be
 * sent to its worker.
 */

/** Draws `bitmap` on `canvas`, resizing the canvas to the bitmap's size (px) when they differ. */
export function showPreview(canvas, bitmap) {
  if (canvas.width !== bitmap.width || canvas.height !== bitmap.height) {
    canvas.width = bitmap.width;
    canvas.height = bitmap.height;
  }
  canvas.getContext('2d')?.drawImage(bitmap, 0, 0);
}
