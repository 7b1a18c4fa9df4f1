/**
 * The bundled sample recording (`web/sample/walk/`, made by `web/sample/render.mjs`): played in
 * real time and looped, so a desktop without a camera hears the real pipeline.
 *
 * Recording times restart at 0 each loop, but the engine needs time to move forward, so each
 * loop `k` is shifted by `k × period`; the period is the last frame's time plus one frame
 * interval. `RecordingPlayer` is pure (it is told the elapsed time) and is tested in Node.
 */

/** Plays a recording's timeline: which samples and which frame are due at an elapsed time. */
export class RecordingPlayer {
  /** @param {{frames: {t_ms: number, file: string}[], orientation: object[]}} recording */
  constructor(recording) {
    const frames = recording.frames;
    if (!frames?.length) throw new Error('the recording has no frames');
    const step = frames.length > 1 ? frames[frames.length - 1].t_ms - frames[frames.length - 2].t_ms : 100;
    this.frames = frames;
    this.samples = [...(recording.orientation ?? [])].sort((a, b) => a.t_ms - b.t_ms);
    this.periodMs = frames[frames.length - 1].t_ms + step;
    /** Index (over all loops) of the next sample and next frame to hand out. */
    this.nextSample = 0;
    this.nextFrame = 0;
  }

  /**
   * Everything due by `elapsedMs` since playback began: every orientation sample not yet
   * handed out (in order), and the newest frame not yet handed out (older ones are skipped:
   * playback stays in real time when frames are slow to process).
   * @returns {{samples: object[], frame: {index: number, file: string, t_ms: number}|null}}
   */
  advance(elapsedMs) {
    const samples = [];
    const nSamples = this.samples.length;
    while (nSamples > 0) {
      const loop = Math.floor(this.nextSample / nSamples);
      const sample = this.samples[this.nextSample % nSamples];
      const t_ms = sample.t_ms + loop * this.periodMs;
      if (t_ms > elapsedMs) break;
      samples.push({ ...sample, t_ms });
      this.nextSample++;
    }
    let frame = null;
    const nFrames = this.frames.length;
    for (;;) {
      const loop = Math.floor(this.nextFrame / nFrames);
      const index = this.nextFrame % nFrames;
      const t_ms = this.frames[index].t_ms + loop * this.periodMs;
      if (t_ms > elapsedMs) break;
      frame = { index, file: this.frames[index].file, t_ms };
      this.nextFrame++;
    }
    return { samples, frame };
  }

  /** The recording time (ms within one loop) of a timeline time. */
  recordingTime(t_ms) {
    return ((t_ms % this.periodMs) + this.periodMs) % this.periodMs;
  }
}

/**
 * Loads the recording at `baseUrl` (a folder URL ending in `/`): its JSON and every frame's
 * PNG bytes as a Blob (decoded to an `ImageBitmap` only when played).
 * @returns {Promise<{recording: object, blobs: Blob[]}>}
 */
export async function loadRecording(baseUrl) {
  const response = await fetch(new URL('recording.json', baseUrl));
  if (!response.ok) throw new Error(`sample recording: HTTP ${response.status}`);
  const recording = await response.json();
  if (recording.format !== 'sightline-recording' || recording.version !== 1) {
    throw new Error('sample recording: not a sightline-recording version 1');
  }
  const blobs = await Promise.all(
    recording.frames.map(async ({ file }) => {
      const frame = await fetch(new URL(file, baseUrl));
      if (!frame.ok) throw new Error(`sample frame ${file}: HTTP ${frame.status}`);
      return frame.blob();
    }),
  );
  return { recording, blobs };
}
