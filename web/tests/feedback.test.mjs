/**
 * One channel at a time: what goes to the app's voice, to the screen reader's live regions and
 * to tones, per `output` setting; the fallback when the voice fails; repeat, "what's ahead?",
 * quiet and "path clear" through the hub.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Feedback, FEEDBACK_SAY } from '../js/feedback.js';
import { LIVE_KEEP } from '../js/live.js';

const WARN = { warn_distance_m: 2.5, close_distance_m: 1.0 };

/** A feedback hub over fakes: a logging synth, two region objects, a logging tone player. */
function rig(output, { tones = 'on', speechWorks = true } = {}) {
  let t = 0;
  const spoken = [];
  const synth = {
    speak(u) {
      spoken.push(u.text);
      if (!speechWorks) u.dispatchEvent(Object.assign(new Event('error'), { error: 'synthesis-failed' }));
    },
    cancel() {},
  };
  class Utterance extends EventTarget {
    constructor(text) {
      super();
      this.text = text;
    }
  }
  const live = [];
  /** A region with the few DOM calls the live channel makes; logs each line added. */
  const region = (name) => {
    const lines = [];
    return {
      ownerDocument: { createElement: () => ({ textContent: '' }) },
      append(line) {
        lines.push(line);
        live.push(`${name}: ${line.textContent}`);
      },
      get childElementCount() {
        return lines.length;
      },
      get firstElementChild() {
        return { remove: () => lines.shift() };
      },
      lines,
    };
  };
  const sounds = [];
  const player = { unlock() {}, play: (sound) => sounds.push(sound.kind) };
  const shown = [];
  const regions = { polite: region('polite'), assertive: region('assertive') };
  const feedback = new Feedback({
    settings: { output, tones, repeat: 4 },
    regions,
    player,
    show: (text) => shown.push(text),
    speech: { synth, Utterance },
    now: () => t,
  });
  const end = () => {
    // Ends the utterance being spoken, as the browser would.
    const u = feedback.voice.utterance;
    if (u) u.dispatchEvent(new Event('end'));
  };
  return { feedback, spoken, live, regions, sounds, shown, end, at: (ms) => (t = ms) };
}

const warningReport = (phrase, distance_m, urgency = 'warning') => ({
  status: 'ok',
  obstacles: [{ distance_m, bearing_deg: 0, phrase }],
  warning: { phrase, distance_m, bearing_deg: 0, direction: 'ahead', urgency, interrupt: false },
});

test('voice channel: everything is spoken, nothing goes to the live regions', () => {
  const r = rig('voice');
  r.feedback.unlock('Starting Sightline.');
  r.feedback.start(WARN);
  r.end();
  r.feedback.report(warningReport('Obstacle, 2 metres, ahead', 2));
  r.end();
  r.feedback.say('Obstacle detection stopped. Restarting.', 'alert');
  r.feedback.stop('Sightline stopped.');
  assert.deepEqual(r.spoken, ['Starting Sightline.', 'Obstacle, 2 metres, ahead', 'Obstacle detection stopped. Restarting.', 'Sightline stopped.']);
  assert.deepEqual(r.live, []);
  assert.deepEqual(r.shown, r.spoken, 'and shown on screen');
  assert.deepEqual(r.sounds, ['failure'], 'a failure plays the failure cue');
});

test('screen-reader channel: the live regions get the text and speechSynthesis is never called', () => {
  const r = rig('reader');
  r.feedback.unlock('Starting Sightline.');
  r.feedback.start(WARN);
  r.feedback.report(warningReport('Obstacle, 2 metres, ahead', 2));
  r.at(1000);
  r.feedback.report(warningReport('Obstacle, under 1 metre, ahead', 0.6, 'close'));
  r.feedback.say('Obstacle detection stopped. Restarting.', 'alert');
  r.feedback.repeatLast();
  r.feedback.stop('Sightline stopped.');
  assert.deepEqual(r.spoken, []);
  assert.deepEqual(r.live, [
    'polite: Starting Sightline.',
    'polite: Obstacle, 2 metres, ahead',
    'assertive: Obstacle, under 1 metre, ahead',
    'assertive: Obstacle detection stopped. Restarting.',
    'polite: Obstacle detection stopped. Restarting.',
    'polite: Sightline stopped.',
  ]);
  assert.equal(r.regions.polite.lines.length, LIVE_KEEP, 'each text a new line; only the last few kept');
});

test('tones channel: warnings only toned; failures and answers spoken', () => {
  const r = rig('tones', { tones: 'off' });
  r.feedback.unlock('Starting Sightline.');
  r.end();
  r.feedback.start(WARN);
  r.feedback.say('Running. Hold the phone upright, camera facing ahead.');
  r.feedback.report(warningReport('Obstacle, 2 metres, ahead', 2));
  r.feedback.tick();
  r.at(2000);
  r.feedback.report(warningReport('Obstacle, under 1 metre, ahead', 0.6, 'close'));
  r.at(2200);
  r.feedback.say('Obstacle detection stopped. Restarting.', 'alert');
  r.end();
  r.feedback.ahead();
  r.feedback.stop('Sightline stopped.');
  assert.deepEqual(r.spoken, ['Starting Sightline.', 'Obstacle detection stopped. Restarting.', 'Obstacle, under 1 metre, ahead.', 'Sightline stopped.']);
  assert.deepEqual(r.sounds, ['pulse', 'failure'], 'tones always play in this channel');
  assert.deepEqual(r.live, []);
  assert.ok(r.shown.includes('Obstacle, 2 metres, ahead'), 'the warning is still shown');
});

test('tones with speech follow the setting', () => {
  const off = rig('voice', { tones: 'off' });
  off.feedback.start(WARN);
  off.feedback.report(warningReport('Obstacle, 2 metres, ahead', 2));
  off.feedback.tick();
  assert.deepEqual(off.sounds, []);
  off.feedback.configure({ output: 'voice', tones: 'on', repeat: 4 });
  off.at(1000);
  off.feedback.report(warningReport('Obstacle, 2 metres, ahead', 2));
  off.feedback.tick();
  assert.deepEqual(off.sounds, ['pulse']);
  off.feedback.stop('Sightline stopped.');
});

test('a failing voice hands over to the live regions and tones, with what was unsaid', () => {
  const r = rig('voice', { tones: 'off', speechWorks: false });
  r.feedback.unlock('Starting Sightline.');
  r.feedback.start(WARN);
  r.feedback.report(warningReport('Obstacle, 2 metres, ahead', 2));
  r.feedback.tick();
  assert.deepEqual(r.spoken, ['Starting Sightline.'], 'one try of the voice, then never again');
  assert.deepEqual(r.live, [`assertive: ${FEEDBACK_SAY.speechFailed}`, 'polite: Starting Sightline.', 'polite: Obstacle, 2 metres, ahead']);
  assert.deepEqual(r.sounds, ['failure', 'pulse'], 'the failure is toned, and tones take over');
  r.feedback.stop('Sightline stopped.');
});

test('"path clear" once after a warning, when the path has been clear for a while', () => {
  const r = rig('reader');
  r.feedback.start(WARN);
  r.feedback.report(warningReport('Obstacle, 2 metres, ahead', 2));
  for (let t = 100; t <= 5000; t += 100) {
    r.at(t);
    r.feedback.report({ status: 'ok', pose: { floor: { near_m: 0.8, far_m: 8.4 } }, obstacles: [], warning: null });
  }
  assert.deepEqual(r.live.filter((l) => l.includes(FEEDBACK_SAY.clear)), [`polite: ${FEEDBACK_SAY.clear}`]);
  assert.ok(r.sounds.includes('clear'));
  r.feedback.stop('Sightline stopped.');
});

test('quiet cancels speech and silences the pulses', () => {
  const r = rig('voice');
  r.feedback.start(WARN);
  r.feedback.report(warningReport('Obstacle, 2 metres, ahead', 2));
  r.feedback.hush();
  assert.equal(r.feedback.voice.queue.speaking, null);
  r.feedback.tick();
  assert.deepEqual(r.sounds, []);
  r.feedback.stop('Sightline stopped.');
});

test('before the first tap: told on screen, said at the first tap (first, in order); a reader gets it at once', () => {
  const r = rig('voice');
  r.feedback.tell('Sightline stopped unexpectedly during the last walk.', 'alert');
  r.feedback.tell('Setting ignored: warn.');
  assert.deepEqual(r.spoken, [], 'no speech before a tap');
  assert.deepEqual(r.shown, ['Sightline stopped unexpectedly during the last walk.', 'Setting ignored: warn.']);
  r.feedback.unlock('Starting Sightline.');
  assert.deepEqual(r.spoken, ['Sightline stopped unexpectedly during the last walk.']);
  r.end();
  r.end();
  assert.deepEqual(r.spoken, ['Sightline stopped unexpectedly during the last walk.', 'Starting Sightline.', 'Setting ignored: warn.']);
  const reader = rig('reader');
  reader.feedback.tell('Sightline stopped unexpectedly during the last walk.', 'alert');
  assert.deepEqual(reader.live, ['assertive: Sightline stopped unexpectedly during the last walk.']);
  reader.feedback.unlock('Starting Sightline.');
  assert.deepEqual(reader.live.length, 2, 'told once');
});

test('tones channel: notices about the walk are spoken, notes are not', () => {
  const r = rig('tones');
  r.feedback.unlock('Starting Sightline.');
  r.end();
  r.feedback.say('Distances use a default camera setting; calibrate for accuracy.');
  r.feedback.say('Camera working again: warnings are back.', 'notice');
  assert.deepEqual(r.spoken, ['Starting Sightline.', 'Camera working again: warnings are back.']);
  assert.equal(r.feedback.pulsesOnly, true);
});

test('a stuck voice: the warning reaches the live regions within 2 s, with the failure cue', () => {
  const r = rig('voice', { tones: 'off' });
  r.feedback.voice.synth.speak = (u) => r.spoken.push(u.text); // accepts, never starts
  r.feedback.unlock('Starting Sightline.');
  r.feedback.start(WARN);
  r.at(300);
  r.feedback.report(warningReport('Obstacle, about 2 metres, ahead', 2));
  for (let t = 320; t <= 2300 && !r.live.length; t += 20) {
    r.at(t);
    r.feedback.tick();
  }
  assert.deepEqual(r.live.slice(0, 2), [`assertive: ${FEEDBACK_SAY.speechFailed}`, 'polite: Obstacle, about 2 metres, ahead']);
  assert.ok(r.sounds.includes('failure'), 'the failure cue');
  r.feedback.stop('Sightline stopped.');
});
