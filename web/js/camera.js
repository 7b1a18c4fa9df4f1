/**
 * The rear camera: `getUserMedia` with `facingMode: 'environment'`, played into a muted,
 * inline `<video>` from which frames are grabbed as `ImageBitmap`s.
 */

/** Errors that mean "there is no usable camera here" (the page then plays the sample). */
const NO_CAMERA = new Set(['NotFoundError', 'OverconstrainedError', 'DevicesNotFoundError']);

/**
 * Classifies a `getUserMedia` failure.
 * @returns {'no-camera'|'denied'|'other'}
 */
export function classifyCameraError(error) {
  if (error?.name === 'NoMediaDevices' || NO_CAMERA.has(error?.name)) return 'no-camera';
  if (error?.name === 'NotAllowedError' || error?.name === 'SecurityError') return 'denied';
  return 'other';
}

/**
 * Opens the rear camera into `video`.
 * @param {HTMLVideoElement} video
 * @returns {Promise<{width: number, height: number, track: MediaStreamTrack, stop: () => void}>}
 * @throws {Error} named as `getUserMedia` names it, or `NoMediaDevices` without `mediaDevices`
 */
export async function openCamera(video) {
  if (!navigator.mediaDevices?.getUserMedia) {
    const error = new Error('this browser exposes no camera (navigator.mediaDevices is missing)');
    error.name = 'NoMediaDevices';
    throw error;
  }
  const stream = await navigator.mediaDevices.getUserMedia({
    audio: false,
    video: { facingMode: { ideal: 'environment' }, width: { ideal: 640 }, height: { ideal: 480 } },
  });
  video.muted = true;
  video.playsInline = true;
  video.srcObject = stream;
  await video.play();
  if (!video.videoWidth) {
    await new Promise((resolve) => video.addEventListener('loadedmetadata', resolve, { once: true }));
  }
  return {
    width: video.videoWidth,
    height: video.videoHeight,
    track: stream.getVideoTracks()[0],
    stop() {
      for (const track of stream.getTracks()) track.stop();
      video.srcObject = null;
    },
  };
}

/**
 * Grabs the current video frame, already scaled to the working size by the browser.
 * @returns {Promise<ImageBitmap>}
 */
export function grabFrame(video, width, height) {
  return createImageBitmap(video, { resizeWidth: width, resizeHeight: height, resizeQuality: 'medium' });
}
