/**
 * Plays the sounds `earcons.js` decides on: WebAudio oscillators with a short envelope, panned
 * with a `StereoPannerNode` where there is one, and the vibration pattern through
 * `navigator.vibrate` where it exists (not on iOS Safari). Every sound played is passed to
 * `onPlayed`, so the page (and the tests) know what was scheduled.
 *
 * Browsers start audio only after a tap: `unlock()` must run inside the Start tap. The phone can
 * suspend the audio later (iOS after a call or Siri: `interrupted`; a page in the background):
 * `state` says whether sound can play, `onState` is told each change, and `resume()` (on the
 * page coming back and on the next tap) tries to bring it back.
 */

/** Attack and release of every note (seconds): no clicks. */
const RAMP_S = 0.006;

export class TonePlayer {
  /**
   * @param {{AudioContext?: typeof AudioContext, vibrate?: (pattern: number[]) => boolean,
   *          onPlayed?: (sound: import('./earcons.js').Sound) => void,
   *          onState?: (state: string) => void}} [options]
   */
  constructor({
    AudioContext = globalThis.AudioContext ?? globalThis.webkitAudioContext,
    vibrate = globalThis.navigator?.vibrate?.bind(globalThis.navigator),
    onPlayed = () => {},
    onState = () => {},
  } = {}) {
    this.AudioContext = AudioContext;
    this.vibrate = vibrate;
    /** Vibration with the tones (the `haptics` setting). */
    this.haptics = true;
    this.onPlayed = onPlayed;
    this.onState = onState;
    this.context = null;
  }

  /**
   * Whether sound can play: the context's state (`running`, `suspended`, `interrupted`,
   * `closed`), `none` without WebAudio or before the first tap.
   */
  get state() {
    return this.context?.state ?? 'none';
  }

  /** Creates or resumes the audio context; call it inside a tap. */
  unlock() {
    if (!this.AudioContext) return;
    try {
      if (!this.context) {
        this.context = new this.AudioContext();
        this.context.addEventListener?.('statechange', () => this.onState(this.state));
      }
      this.resume();
    } catch {
      this.context = null; // no audio output: vibration and the other channels remain
    }
  }

  /** Asks a suspended or interrupted context to run again (a tap, or the page coming back). */
  resume() {
    const context = this.context;
    if (context && context.state !== 'running' && context.state !== 'closed') context.resume().catch(() => {});
  }

  /**
   * Plays `sound` now.
   * @param {import('./earcons.js').Sound} sound
   */
  play(sound) {
    this.onPlayed(sound);
    if (sound.vibrate_ms.length && this.vibrate && this.haptics) {
      try {
        this.vibrate(sound.vibrate_ms);
      } catch {
        // Vibration refused (no recent tap, or disabled): the sound still plays.
      }
    }
    const context = this.context;
    if (!context || context.state !== 'running') return;
    const start = context.currentTime + 0.01;
    let output = context.destination;
    if (context.createStereoPanner) {
      const panner = context.createStereoPanner();
      panner.pan.value = sound.pan;
      panner.connect(output);
      output = panner;
    }
    for (const { offset_ms, frequency_hz, duration_ms, wave, gain } of sound.notes) {
      const t0 = start + offset_ms / 1000;
      const t1 = t0 + duration_ms / 1000;
      const oscillator = context.createOscillator();
      oscillator.type = wave;
      oscillator.frequency.value = frequency_hz;
      const envelope = context.createGain();
      envelope.gain.setValueAtTime(0, t0);
      envelope.gain.linearRampToValueAtTime(gain, t0 + RAMP_S);
      envelope.gain.setValueAtTime(gain, Math.max(t0 + RAMP_S, t1 - RAMP_S));
      envelope.gain.linearRampToValueAtTime(0, t1);
      oscillator.connect(envelope).connect(output);
      oscillator.start(t0);
      oscillator.stop(t1 + 0.02);
    }
  }
}
