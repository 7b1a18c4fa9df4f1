/**
 * The speech queue's rules (priorities, cancel, repeat interval, staleness, lost events) and
 * the voice that carries them out, with a fake `speechSynthesis`.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { SpeechQueue, VoiceChannel, PRIORITY, STALE_WARNING_MS, REPEAT_SLACK_MS, maxSpeakMs } from '../js/speech.js';

const warning = (text, extra = {}) => ({ text, priority: PRIORITY.warning, kind: 'warning', ...extra });
const close = (text, extra = {}) => ({ text, priority: PRIORITY.close, kind: 'warning', ...extra });
const message = (text, level = 'info') => ({ text, priority: PRIORITY[level], kind: 'message' });
const asked = (text) => ({ text, priority: PRIORITY.asked, kind: 'asked', force: true });

/** The actions as short strings: "speak TEXT" or "cancel". */
const show = (actions) => actions.map((a) => (a.type === 'cancel' ? 'cancel' : `speak ${a.item.text}`));

test('priorities: a more urgent item cuts in on a less urgent one being said', () => {
  const q = new SpeechQueue();
  assert.deepEqual(show(q.offer(message('Running.'), 0)), ['speak Running.']);
  assert.deepEqual(show(q.offer(warning('Obstacle, 2 metres, ahead'), 100)), ['cancel', 'speak Obstacle, 2 metres, ahead']);
  assert.deepEqual(show(q.offer(close('Obstacle, 1 metre, ahead'), 200)), ['cancel', 'speak Obstacle, 1 metre, ahead']);
  // A less urgent one waits for the end, then is said.
  assert.deepEqual(show(q.offer(message('Obstacle detection stopped. Restarting.', 'alert'), 300)), []);
  assert.equal(q.speaking.text, 'Obstacle, 1 metre, ahead');
  assert.deepEqual(show(q.finished(q.speaking, 900)), ['speak Obstacle detection stopped. Restarting.']);
  // The cut-off message is said again, whole; the cut-off warning is not (it is stale).
  assert.deepEqual(show(q.finished(q.speaking, 1500)), ['speak Running.']);
  assert.deepEqual(show(q.finished(q.speaking, 2000)), []);
});

test('a message cut off is resumed before later messages, and then before the warning that waited', () => {
  const q = new SpeechQueue();
  q.offer(message('Distances use a default camera setting.'), 0);
  q.offer(message('A later note.'), 10);
  q.offer(warning('Obstacle, 2 metres, ahead'), 100);
  q.finished(q.speaking, 1000);
  assert.equal(q.speaking.text, 'Distances use a default camera setting.');
  assert.deepEqual(show(q.offer(warning('Obstacle, 1.5 metres, ahead', { interrupt: true }), 1500)), []);
  assert.deepEqual(show(q.finished(q.speaking, 2500)), ['speak Obstacle, 1.5 metres, ahead']);
  assert.deepEqual(show(q.finished(q.speaking, 3500)), ['speak A later note.']);
});

test('an equal priority waits unless the core marks it "interrupt" (closer)', () => {
  const q = new SpeechQueue();
  q.offer(warning('Obstacle, 2.5 metres, ahead'), 0);
  assert.deepEqual(show(q.offer(warning('Obstacle, 2.5 metres, left'), 500)), [], 'waits');
  assert.deepEqual(show(q.offer(warning('Obstacle, 2 metres, ahead', { interrupt: true }), 1500)), ['cancel', 'speak Obstacle, 2 metres, ahead']);
  assert.deepEqual(show(q.finished(q.speaking, 2500)), [], 'the replaced, waiting warning is gone');
});

test('a warning that only repeats the last one waits for a message instead of cutting it off', () => {
  const q = new SpeechQueue({ repeatMs: 4000 });
  q.offer(warning('Obstacle, 2 metres, ahead'), 0);
  q.finished(q.speaking, 1400);
  q.offer(message('Running. Hold the phone upright, camera facing ahead.'), 1500);
  assert.deepEqual(show(q.offer(warning('Obstacle, 2 metres, ahead'), 4000)), [], 'the repeat waits');
  assert.deepEqual(show(q.finished(q.speaking, 4400)), ['speak Obstacle, 2 metres, ahead']);
  q.offer(message('A note.'), 5000);
  assert.deepEqual(show(q.offer(warning('Obstacle, 2 metres, left'), 5100)), [], 'waits behind the repeat being said');
  q.finished(q.speaking, 5800);
  assert.deepEqual(show(q.finished(q.speaking, 6500)), ['speak A note.']);
  assert.deepEqual(show(q.offer(warning('Obstacle, 2 metres, ahead'), 8100)).slice(0, 1), ['cancel'], 'different words from the last: news, it cuts in');
  q.hush();
  q.offer(close('Obstacle, 1 metre, ahead'), 9000);
  q.finished(q.speaking, 9500);
  q.offer(message('Another note.'), 9600);
  assert.deepEqual(show(q.offer(close('Obstacle, 1 metre, ahead'), 13000)), [], 'not even a close repeat: the close tone goes on');
});

test('a resumed message gets through: only close news cuts it again', () => {
  const q = new SpeechQueue();
  q.offer(message('Playing the sample recording: its warnings are not about your surroundings.'), 0);
  q.offer(warning('Obstacle, 1.5 metres, left'), 500);
  assert.deepEqual(show(q.finished(q.speaking, 1900)), ['speak Playing the sample recording: its warnings are not about your surroundings.']);
  assert.deepEqual(show(q.offer(warning('Obstacle, 1.5 metres, right'), 3400)), [], 'news, but it waits now');
  assert.deepEqual(show(q.offer(close('Obstacle, under 1 metre, ahead'), 3500)), ['cancel', 'speak Obstacle, under 1 metre, ahead']);
});

test('only the newest warning waits; messages all wait, most urgent first', () => {
  const q = new SpeechQueue();
  q.offer(message('Something failed.', 'alert'), 0);
  q.offer(warning('Obstacle, 4 metres, ahead'), 10);
  q.offer(message('A note.'), 20);
  q.offer(warning('Obstacle, 3.5 metres, ahead'), 30);
  q.offer(message('Another note.'), 40);
  const said = [];
  let actions = q.finished(q.speaking, 100);
  while (actions.length) {
    said.push(...show(actions));
    actions = q.finished(q.speaking, 200);
  }
  assert.deepEqual(said, ['speak Obstacle, 3.5 metres, ahead', 'speak A note.', 'speak Another note.']);
});

test('a warning that waited too long is dropped: the core will say the current one', () => {
  const q = new SpeechQueue();
  q.offer(message('A long failure message.', 'alert'), 0);
  q.offer(warning('Obstacle, 2 metres, ahead'), 100);
  assert.deepEqual(show(q.finished(q.speaking, 100 + STALE_WARNING_MS + 1)), []);
  q.offer(message('Again.', 'alert'), 5000);
  q.offer(warning('Obstacle, 2 metres, left'), 5100);
  assert.deepEqual(show(q.finished(q.speaking, 5100 + STALE_WARNING_MS)), ['speak Obstacle, 2 metres, left']);
});

test('an identical warning is not repeated within the repeat interval; the user can force it', () => {
  const q = new SpeechQueue({ repeatMs: 4000 });
  const text = 'Obstacle, 2 metres, ahead';
  assert.deepEqual(show(q.offer(warning(text), 0)), [`speak ${text}`]);
  q.finished(q.speaking, 1500);
  for (const t of [1600, 2500, 4000 - REPEAT_SLACK_MS - 1]) assert.deepEqual(show(q.offer(warning(text), t)), [], `t=${t}`);
  assert.deepEqual(show(q.offer(warning('Obstacle, 2 metres, left'), 3000)), ['speak Obstacle, 2 metres, left'], 'another text is said');
  q.finished(q.speaking, 3500);
  assert.deepEqual(show(q.offer(warning(text), 4000 - REPEAT_SLACK_MS)), [`speak ${text}`], 'the core repeats after the interval, with jitter');
  q.finished(q.speaking, 4500);
  assert.deepEqual(show(q.offer(asked(text), 4600)), [`speak ${text}`], 'repeat-last is never dropped');
  // A user-set interval.
  const slow = new SpeechQueue({ repeatMs: 30000 });
  slow.offer(warning(text), 0);
  slow.finished(slow.speaking, 1000);
  assert.deepEqual(show(slow.offer(warning(text), 20000)), []);
  assert.deepEqual(show(slow.offer(warning(text), 30000)), [`speak ${text}`]);
});

test('messages are never dropped as repeats', () => {
  const q = new SpeechQueue();
  q.offer(message('Obstacle detection stopped. Restarting.', 'alert'), 0);
  q.finished(q.speaking, 100);
  assert.deepEqual(show(q.offer(message('Obstacle detection stopped. Restarting.', 'alert'), 200)), ['speak Obstacle detection stopped. Restarting.']);
});

test('a lost "end" event does not block the queue', () => {
  const q = new SpeechQueue();
  const text = 'Running. Hold the phone upright, camera facing ahead.';
  q.offer(message(text), 0);
  q.offer(message('Next.'), 10);
  assert.deepEqual(show(q.tick(maxSpeakMs(text))), []);
  assert.deepEqual(show(q.tick(maxSpeakMs(text) + 1)), ['speak Next.']);
});

test('events of cancelled items are ignored; hush stops everything', () => {
  const q = new SpeechQueue();
  q.offer(message('First.'), 0);
  const first = q.speaking;
  q.offer(close('Obstacle, under 1 metre, ahead'), 10);
  assert.deepEqual(show(q.finished(first, 20)), [], "the cancelled item's end");
  q.offer(message('Waiting.'), 30);
  assert.deepEqual(show(q.hush()), ['cancel']);
  assert.equal(q.speaking, null);
  assert.deepEqual(show(q.hush()), [], 'nothing to cancel');
  assert.deepEqual(show(q.offer(message('After.'), 40)), ['speak After.'], 'nothing was left waiting');
});

/** A fake `speechSynthesis`: logs calls; the test ends or fails utterances by hand. */
function fakeSynth() {
  const log = [];
  const synth = {
    spoken: [],
    speak: (u) => {
      log.push(`speak ${u.text}`);
      synth.spoken.push(u);
    },
    cancel: () => log.push('cancel'),
  };
  class Utterance extends EventTarget {
    constructor(text) {
      super();
      this.text = text;
    }
  }
  const end = (u) => u.dispatchEvent(new Event('end'));
  const error = (u, code) => u.dispatchEvent(Object.assign(new Event('error'), { error: code }));
  return { synth, Utterance, log, end, error };
}

test('voice: one utterance at a time, handed over on its end, cut off by a closer warning', () => {
  const { synth, Utterance, log, end, error } = fakeSynth();
  let t = 0;
  const voice = new VoiceChannel({ synth, Utterance, now: () => t });
  voice.say(message('Starting Sightline.'));
  voice.say(message('Running.'));
  assert.deepEqual(log, ['speak Starting Sightline.'], 'the browser is given one utterance at a time');
  t = 800;
  end(synth.spoken[0]);
  assert.deepEqual(log.slice(1), ['speak Running.']);
  t = 900;
  voice.say(close('Obstacle, 1 metre, ahead'));
  assert.deepEqual(log.slice(2), ['cancel', 'speak Obstacle, 1 metre, ahead']);
  error(synth.spoken[1], 'interrupted'); // the browser's report of the cut-off
  assert.equal(voice.failed, false, 'being cut off is not a failure');
  assert.equal(synth.spoken.at(-1).lang, 'en-GB');
});

test('voice: a synthesis failure hands what was unsaid to onFailure, once', () => {
  const { synth, Utterance, error } = fakeSynth();
  const failures = [];
  const voice = new VoiceChannel({ synth, Utterance, now: () => 0, onFailure: (reason, unsaid) => failures.push({ reason, unsaid: unsaid.map((i) => i.text) }) });
  voice.say(message('Starting Sightline.'));
  voice.say(message('Running.'));
  error(synth.spoken[0], 'synthesis-failed');
  assert.deepEqual(failures, [{ reason: 'synthesis-failed', unsaid: ['Starting Sightline.', 'Running.'] }]);
  assert.equal(voice.failed, true);
  const none = new VoiceChannel({ synth: undefined, Utterance: undefined });
  assert.equal(none.available, false);
  none.say(message('Nothing happens.'));
});
