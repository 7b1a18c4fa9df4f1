/**
 * The AR anchor mode (seed 002 §3.3): where WebXR `immersive-ar` with `hit-test` is available
 * (Chrome on Android with ARCore), the user aims at the floor where an object stands and taps;
 * an anchor is placed at the hit-test point (or, without a surface, at the depth-sensing depth
 * of the image centre where `depth-sensing` is granted), and the camera → anchor distance is
 * shown every frame and spoken at a calm rate, computed by the core from the XR poses.
 * Feature-detected: elsewhere the button says "AR distance is not supported on this phone".
 */
import { XR_SAY, bearingWords, errorWords, metresExact, say as sayText } from './words.js';
import { setLabel } from './page-words.js';

/** Fastest the distance is repeated (ms), and the change that is worth saying sooner (metres). */
export const SPEAK_EVERY_MS = 3000;
export const SPEAK_CHANGE_M = 0.2;
/** An unchanged distance is still said this often (ms), so the user knows the mode is alive. */
export const SPEAK_UNCHANGED_MS = 10000;

/**
 * Whether this browser can start an `immersive-ar` session (whether `hit-test` is granted is
 * only known when the session is requested).
 * @param {XRSystem|undefined} xr `navigator.xr`
 */
export async function arSupported(xr) {
  if (typeof xr?.isSessionSupported !== 'function') return false;
  try {
    return (await xr.isSessionSupported('immersive-ar')) === true;
  } catch {
    return false;
  }
}

/**
 * Decides when the distance is said: not more often than `SPEAK_EVERY_MS`, and then only when
 * it changed by `SPEAK_CHANGE_M` since last said or `SPEAK_UNCHANGED_MS` have passed.
 */
export class SpeakPacer {
  constructor() {
    this.lastMs = -Infinity;
    this.lastM = null;
  }

  /** True when `distance_m` should be said at `nowMs` (and then it counts as said). */
  due(nowMs, distance_m) {
    const since = nowMs - this.lastMs;
    const changed = this.lastM === null || Math.abs(distance_m - this.lastM) >= SPEAK_CHANGE_M;
    if (since < SPEAK_EVERY_MS || (!changed && since < SPEAK_UNCHANGED_MS)) return false;
    this.lastMs = nowMs;
    this.lastM = distance_m;
    return true;
  }
}

/** An `XRRigidTransform`'s position and orientation as plain arrays. */
const positionOf = (t) => new Float64Array([t.position.x, t.position.y, t.position.z]);
const orientationOf = (t) => new Float64Array([t.orientation.x, t.orientation.y, t.orientation.z, t.orientation.w]);

/**
 * Wires the AR button.
 * @param {object} options
 * @param {HTMLButtonElement} options.button the AR distance button
 * @param {HTMLElement} options.note its description, which says whether the mode is offered
 * @param {HTMLElement} options.status where the distance is shown
 * @param {HTMLElement} options.overlay the DOM overlay shown over the camera view
 * @param {(text: string, level?: string) => void} options.say the page's feedback
 * @param {(text: string) => void} options.unlock speaks inside the tap (unlocks speech)
 * @param {() => Promise<{anchorDistance: Function, anchorFromDepth: Function, measurementWords: Function}>} options.methods
 * @param {() => {units: string, step_m: number, language: string}} [options.wording] the user's units, step (metres) and language
 * @param {() => boolean} [options.pauseWalking] stops the obstacle warnings (the camera is the
 *   AR session's now); true when they were running
 * @param {() => number} [options.now] the clock (ms)
 * @returns {{offered: Promise<boolean>, active: () => boolean, stop: () => void}} whether the
 *   mode is offered (once detected), whether a session runs, and ends it
 */
export function bindXr({
  button, note, status, overlay, say, unlock, methods,
  wording = () => ({}), pauseWalking = () => false, now = () => performance.now(),
}) {
  const xr = navigator.xr;
  const detection = arSupported(xr);
  let session = null;
  button.addEventListener('click', async () => {
    if (!(await detection)) {
      unlock(XR_SAY.unsupported);
      return;
    }
    if (session) {
      session.end();
      return;
    }
    unlock(pauseWalking() ? `${XR_SAY.paused} ${XR_SAY.started}` : XR_SAY.started);
    start().catch((error) => {
      console.error(`Sightline AR: ${error?.name}: ${error?.message}`);
      session = null;
      overlay.hidden = true;
      setLabel(button, 'ui.arDistance');
      say(error?.name === 'NotSupportedError' ? XR_SAY.unsupported : XR_SAY.failed, 'alert');
    });
  });

  /** Starts the session, the hit test and the frame loop. */
  async function start() {
    const current = await xr.requestSession('immersive-ar', {
      requiredFeatures: ['hit-test'],
      optionalFeatures: ['depth-sensing', 'dom-overlay'],
      domOverlay: { root: overlay },
      depthSensing: { usagePreference: ['cpu-optimized'], dataFormatPreference: ['luminance-alpha', 'float32'] },
    });
    session = current;
    setLabel(button, 'ui.arEnd');
    overlay.hidden = false;
    try {
      await track(current);
    } catch (error) {
      current.end().catch(() => {});
      throw error;
    }
  }

  /** Sets up the layer, the spaces and the hit test of `current`, then runs its frame loop. */
  async function track(current) {
    const { anchorDistance, anchorFromDepth, measurementWords } = await methods();
    const gl = document.createElement('canvas').getContext('webgl', { xrCompatible: true });
    const layer = new XRWebGLLayer(current, gl);
    current.updateRenderState({ baseLayer: layer });
    const space = await current.requestReferenceSpace('local');
    const viewer = await current.requestReferenceSpace('viewer');
    const hits = await current.requestHitTestSource({ space: viewer });
    const pacer = new SpeakPacer();
    /** The latest aimed-at point: `{point, fromDepth}`, or null. */
    let aimed = null;
    /** The placed anchor: `{point, fromDepth}`, or null. */
    let anchor = null;
    current.addEventListener('select', () => {
      if (!aimed) {
        say(XR_SAY.noSurface, 'asked');
        return;
      }
      // The first distance is said at once, as the answer to the tap: "Anchor placed, …".
      anchor = { ...aimed, fresh: true };
      pacer.lastMs = -Infinity;
      pacer.lastM = null;
    });
    current.addEventListener('end', () => {
      hits.cancel?.();
      session = null;
      overlay.hidden = true;
      setLabel(button, 'ui.arDistance');
      say(XR_SAY.ended, 'asked');
    });
    const onFrame = (_time, frame) => {
      if (session !== current) return;
      current.requestAnimationFrame(onFrame);
      if (gl && layer.framebuffer !== undefined) {
        gl.bindFramebuffer(gl.FRAMEBUFFER, layer.framebuffer);
        gl.clearColor(0, 0, 0, 0);
        gl.clear(gl.COLOR_BUFFER_BIT);
      }
      const pose = frame.getViewerPose(space);
      if (!pose) return;
      aimed = aimedPoint(frame, hits, space, pose, anchorFromDepth) ?? aimed;
      if (!anchor) return;
      try {
        const r = anchorDistance(positionOf(pose.transform), orientationOf(pose.transform), anchor.point, anchor.fromDepth);
        const words = measurementWords(r.distance_m, r.sigma_m, wording());
        status.textContent = sayText('xrStatus', { distance: words, horizontal: metresExact(r.horizontal_m), bearing: bearingWords(r.bearing_deg) });
        if (pacer.due(now(), r.distance_m)) {
          say(anchor.fresh ? XR_SAY.placed(words) : XR_SAY.anchor(words), 'asked');
          anchor.fresh = false;
        }
      } catch (error) {
        status.textContent = sayText('xrNoDistance', { error: errorWords(error) });
      }
    };
    current.requestAnimationFrame(onFrame);
  }

  const offered = detection.then((supported) => {
    note.textContent = supported ? XR_SAY.offered : XR_SAY.unsupported;
    button.dataset.supported = String(supported);
    return supported;
  });
  return {
    offered,
    active: () => session !== null,
    stop: () => session?.end().catch(() => {}),
  };
}

/**
 * Where the user aims now: the first hit-test result, else the depth-sensing depth at the
 * image centre, else null.
 */
function aimedPoint(frame, hits, space, pose, anchorFromDepth) {
  const hit = frame.getHitTestResults(hits)[0]?.getPose(space);
  if (hit) return { point: positionOf(hit.transform), fromDepth: false };
  const view = pose.views?.[0];
  if (!view || typeof frame.getDepthInformation !== 'function') return null;
  try {
    const depth = frame.getDepthInformation(view);
    const depth_m = depth?.getDepthInMeters(0.5, 0.5);
    if (!depth_m) return null;
    const point = anchorFromDepth(positionOf(view.transform), orientationOf(view.transform), new Float64Array(view.projectionMatrix), 0.5, 0.5, depth_m);
    return { point: new Float64Array(point), fromDepth: true };
  } catch {
    // Depth not granted (getDepthInformation throws without it) or no valid sample here.
    return null;
  }
}
