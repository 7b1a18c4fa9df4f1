/**
 * The speech queue's rules (priorities, cancel, the core's repeats, staleness, lost events) and
 * the voice that carries them out, with a fake `speechSynthesis`.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { SpeechQueue, PRIORITY, STALE_WARNING_MS } from '../js/speech-queue.js';
import { VoiceChannel, START_TIMEOUT_MS, RETRY_START_TIMEOUT_MS, maxSpeakMs } from '../js/voice.js';
import { random } from './support.mjs';

const warning = (text, extra = {}) => ({ text, priority: PRIORITY.warning, kind: 'warning', ...extra });
const close = (text, extra = {}) => ({ text, priority: PRIORITY.close, kind: 'warning', ...extra });
const message = (text, level = 'info') => ({ text, priority: PRIORITY[level], kind: 'message' });
const asked = (text) => ({ text, priority: PRIORITY.asked, kind: 'asked' });
/** A warning the core marks a repeat: the words of the one before it, after the interval. */
const again = { repeat: true };

/** The actions as short strings: "speak TEXT" or "cancel". */
const show = (actions) => actions.map((a) => (a.type === 'cancel' ? 'cancel' : `speak ${a.item.text}`));

test('priorities: obstacles outrank advice and answers; only failures outrank obstacles', () => {
  const q = new SpeechQueue();
  assert.deepEqual(show(q.offer(message('Running.'), 0)), ['speak Running.']);
  assert.deepEqual(show(q.offer(asked('Nothing detected in view.'), 50)), ['cancel', 'speak Nothing detected in view.']);
  assert.deepEqual(show(q.offer(warning('Obstacle, 2 metres, ahead'), 100)), ['cancel', 'speak Obstacle, 2 metres, ahead']);
  assert.deepEqual(show(q.offer(close('Obstacle, 1 metre, ahead'), 200)), ['cancel', 'speak Obstacle, 1 metre, ahead']);
  // A failure cuts in even on a close warning; warnings wait behind it.
  assert.deepEqual(show(q.offer(message('The camera stopped.', 'alert'), 300)), ['cancel', 'speak The camera stopped.']);
  assert.deepEqual(show(q.offer(close('Obstacle, under 1 metre, ahead'), 400)), []);
  assert.deepEqual(show(q.finished(q.speaking, 900)), ['speak Obstacle, under 1 metre, ahead']);
  // The cut-off message is said again, whole; the cut-off answer and warnings are not.
  assert.deepEqual(show(q.finished(q.speaking, 1500)), ['speak Running.']);
  assert.deepEqual(show(q.finished(q.speaking, 2000)), []);
});

test('a message cut off is resumed before later messages, and cut off again by news', () => {
  const q = new SpeechQueue();
  q.offer(message('Distances use a default camera setting.'), 0);
  q.offer(message('A later note.'), 10);
  q.offer(warning('Obstacle, 2 metres, ahead'), 100);
  q.finished(q.speaking, 1000);
  assert.equal(q.speaking.text, 'Distances use a default camera setting.');
  assert.deepEqual(show(q.offer(warning('Obstacle, 1.5 metres, ahead', { interrupt: true }), 1500)), ['cancel', 'speak Obstacle, 1.5 metres, ahead']);
  assert.deepEqual(show(q.finished(q.speaking, 2500)), ['speak Distances use a default camera setting.']);
  assert.deepEqual(show(q.finished(q.speaking, 3500)), ['speak A later note.']);
});

test('an equal priority waits unless the core marks it "interrupt" (closer)', () => {
  const q = new SpeechQueue();
  q.offer(warning('Obstacle, 2.5 metres, ahead'), 0);
  assert.deepEqual(show(q.offer(warning('Obstacle, 2.5 metres, left'), 500)), [], 'waits');
  assert.deepEqual(show(q.offer(warning('Obstacle, 2 metres, ahead', { interrupt: true }), 1500)), ['cancel', 'speak Obstacle, 2 metres, ahead']);
  assert.deepEqual(show(q.finished(q.speaking, 2500)), [], 'the replaced, waiting warning is gone');
});

test('a warning the core marks a repeat waits for a message instead of cutting it off', () => {
  const q = new SpeechQueue();
  q.offer(warning('Obstacle, 2 metres, ahead'), 0);
  q.finished(q.speaking, 1400);
  q.offer(message('Running. Hold the phone upright, camera facing ahead.'), 1500);
  assert.deepEqual(show(q.offer(warning('Obstacle, 2 metres, ahead', again), 4000)), [], 'the repeat waits');
  assert.deepEqual(show(q.finished(q.speaking, 4400)), ['speak Obstacle, 2 metres, ahead']);
  q.offer(message('A note.'), 5000);
  assert.deepEqual(show(q.offer(warning('Obstacle, 2 metres, left'), 5100)), [], 'waits behind the repeat being said');
  q.finished(q.speaking, 5800);
  assert.deepEqual(show(q.finished(q.speaking, 6500)), ['speak A note.']);
  assert.deepEqual(show(q.offer(warning('Obstacle, 2 metres, ahead'), 8100)).slice(0, 1), ['cancel'], 'not a repeat: news, it cuts in');
  q.hush();
  q.offer(close('Obstacle, 1 metre, ahead'), 9000);
  q.finished(q.speaking, 9500);
  q.offer(message('Another note.'), 9600);
  assert.deepEqual(show(q.offer(close('Obstacle, 1 metre, ahead', again), 13000)), [], 'not even a close repeat: the close tone goes on');
});

test('the queue says every warning it is offered: when the same words come again is the core\'s rule', () => {
  const q = new SpeechQueue();
  const text = 'Obstacle, 2 metres, ahead';
  assert.deepEqual(show(q.offer(warning(text), 0)), [`speak ${text}`]);
  q.finished(q.speaking, 1500);
  assert.deepEqual(show(q.offer(warning(text), 1600)), [`speak ${text}`]);
  q.finished(q.speaking, 3000);
  assert.deepEqual(show(q.offer(asked(text), 3100)), [`speak ${text}`], 'repeat-last');
});

test('a message is cut off by every new warning and said whole once they stop; a repeat waits', () => {
  const q = new SpeechQueue();
  const note = 'Playing the sample recording: its warnings are not about your surroundings.';
  q.offer(message(note), 0);
  q.offer(warning('Obstacle, 1.5 metres, left'), 500);
  assert.deepEqual(show(q.finished(q.speaking, 1900)), [`speak ${note}`]);
  assert.deepEqual(show(q.offer(warning('Obstacle, 1.5 metres, right'), 3400)), ['cancel', 'speak Obstacle, 1.5 metres, right'], 'news cuts in again');
  assert.deepEqual(show(q.finished(q.speaking, 4800)), [`speak ${note}`]);
  assert.deepEqual(show(q.offer(warning('Obstacle, 1.5 metres, right', again), 7500)), [], 'a repeat is no news: it waits');
  assert.deepEqual(show(q.finished(q.speaking, 8500)), ['speak Obstacle, 1.5 metres, right']);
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

test('messages are never dropped as repeats', () => {
  const q = new SpeechQueue();
  q.offer(message('Obstacle detection stopped. Restarting.', 'alert'), 0);
  q.finished(q.speaking, 100);
  assert.deepEqual(show(q.offer(message('Obstacle detection stopped. Restarting.', 'alert'), 200)), ['speak Obstacle detection stopped. Restarting.']);
});

test('"path clear" never replaces a real warning that waits', () => {
  const q = new SpeechQueue();
  q.offer(message('The camera stopped.', 'alert'), 0);
  q.offer(warning('Obstacle, 2 metres, ahead'), 100);
  q.offer({ text: 'Path clear.', priority: PRIORITY.info, kind: 'warning' }, 200);
  assert.deepEqual(show(q.finished(q.speaking, 500)), ['speak Obstacle, 2 metres, ahead']);
  assert.deepEqual(show(q.finished(q.speaking, 900)), ['speak Path clear.']);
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

test('voice: no "start" within 1 s: cancel and speak again once; stuck again: handed over within 2 s', () => {
  const { synth, Utterance, log } = fakeSynth();
  let t = 0;
  const failures = [];
  const voice = new VoiceChannel({ synth, Utterance, now: () => t, onFailure: (reason, unsaid) => failures.push({ t, reason, unsaid: unsaid.map((i) => i.text) }) });
  voice.say(message('Starting Sightline.'));
  t = 600;
  voice.say(close('Obstacle, under 1 metre, ahead')); // cuts in; the stuck clock runs on from t = 0
  for (t = 620; t <= 3000 && !failures.length; t += 20) voice.tick();
  assert.deepEqual(log, ['speak Starting Sightline.', 'cancel', 'speak Obstacle, under 1 metre, ahead', 'cancel', 'speak Obstacle, under 1 metre, ahead', 'cancel']);
  assert.equal(failures.length, 1);
  assert.ok(failures[0].t <= START_TIMEOUT_MS + RETRY_START_TIMEOUT_MS + 2 * 20, `handed over at ${failures[0].t} ms (two ticks of slack)`);
  assert.ok(failures[0].t <= 2000, 'within 2 s of the first speak(), so of any warning said since');
  assert.deepEqual(failures[0].unsaid, ['Obstacle, under 1 metre, ahead', 'Starting Sightline.'], 'the warning first, then the cut-off message');
  assert.equal(voice.failed, true);
  voice.say(message('After.'));
  assert.equal(log.length, 6, 'a failed voice is never used again');
});

test('voice: no "end" long after its start: one more try, then handed over; a voice that recovers goes on', () => {
  const { synth, Utterance, log, end } = fakeSynth();
  let t = 0;
  const failures = [];
  const voice = new VoiceChannel({ synth, Utterance, now: () => t, onFailure: (reason) => failures.push(reason) });
  const text = 'Running. Hold the phone upright, camera facing ahead.';
  voice.say(message(text));
  synth.spoken[0].dispatchEvent(new Event('start'));
  t = maxSpeakMs(text);
  voice.tick();
  assert.deepEqual(log, [`speak ${text}`], 'within its time');
  t += 21;
  voice.tick();
  assert.deepEqual(log.slice(1), ['cancel', `speak ${text}`], 'retried once');
  // The retry works: it starts and ends, and the next utterance gets a second chance of its own.
  synth.spoken[1].dispatchEvent(new Event('start'));
  end(synth.spoken[0]); // a late event of the cancelled one: ignored
  assert.equal(voice.queue.speaking?.text, text);
  end(synth.spoken[1]);
  voice.say(message('Next.'));
  t += START_TIMEOUT_MS + 1;
  voice.tick();
  assert.deepEqual(log.slice(3), ['speak Next.', 'cancel', 'speak Next.']);
  assert.deepEqual(failures, []);
  t += RETRY_START_TIMEOUT_MS + 1;
  voice.tick();
  assert.equal(failures.length, 1, 'stuck twice in a row: handed over');
});

test('queue properties on seeded random runs: one voice, obstacles first, messages never lost, nothing stale', () => {
  const RUNS = 400;
  const STEPS = 80;
  const texts = ['Obstacle, about 2 metres, ahead', 'Obstacle, about 1 metre, left', 'Person, under 1 metre, ahead', 'Path clear.'];
  let checked = 0;
  for (let seed = 1; seed <= RUNS; seed++) {
    const next = random(seed);
    const pick = (list) => list[Math.floor(next() * list.length)];
    const q = new SpeechQueue();
    let t = 0;
    let current = null; // what the "browser" is saying
    const offeredMessages = [];
    const finishedWhole = [];
    const offeredAt = new Map();
    const apply = (actions) => {
      for (const action of actions) {
        if (action.type === 'cancel') {
          current = null;
        } else {
          assert.equal(current, null, `seed ${seed}: a second utterance while one is said`);
          if (action.item.kind === 'warning') assert.ok(t - offeredAt.get(action.item) <= STALE_WARNING_MS, `seed ${seed}: a stale warning said`);
          current = { item: action.item, at: t };
        }
      }
    };
    for (let step = 0; step < STEPS; step++) {
      t += Math.floor(next() * 1500);
      const roll = next();
      if (roll < 0.35 && current) {
        finishedWhole.push({ text: current.item.text, t });
        const item = current.item;
        current = null;
        apply(q.finished(item, t));
        continue;
      }
      let item;
      if (roll < 0.6) item = warning(pick(texts), { interrupt: next() < 0.3, repeat: next() < 0.2 });
      else if (roll < 0.72) item = close(pick(texts), { interrupt: next() < 0.5, repeat: next() < 0.2 });
      else if (roll < 0.8) item = asked(`Answer ${step}.`);
      else item = message(`Note ${seed}.${step}.`, pick(['info', 'info', 'alert']));
      if (item.text === 'Path clear.') item.priority = PRIORITY.info;
      if (item.kind === 'message') offeredMessages.push({ text: item.text, t });
      offeredAt.set(item, t);
      const saying = current?.item;
      const repeat = Boolean(item.repeat) && saying?.kind === 'message';
      apply(q.offer(item, t));
      // Obstacles first: a warning that is news cuts off any page message or answer.
      if (item.priority >= PRIORITY.warning && saying && saying.priority < PRIORITY.warning && !repeat) {
        assert.equal(current?.item, item, `seed ${seed} step ${step}: "${item.text}" waited behind "${saying.text}"`);
        checked++;
      }
      // Only failures outrank a close warning.
      if (item.priority === PRIORITY.close && saying && saying.priority < PRIORITY.close && !repeat) {
        assert.equal(current?.item, item, `seed ${seed} step ${step}: a close warning waited`);
      }
    }
    // Drain: every message offered is eventually said to its end.
    for (let guard = 0; current && guard < 1000; guard++) {
      t += 100;
      finishedWhole.push({ text: current.item.text, t });
      const item = current.item;
      current = null;
      apply(q.finished(item, t));
    }
    for (const m of offeredMessages) {
      assert.ok(finishedWhole.some((f) => f.text === m.text && f.t >= m.t), `seed ${seed}: "${m.text}" was never said whole`);
    }
  }
  assert.ok(checked > 200, `the "obstacles first" case came up ${checked} times`);
  console.log(`speech queue: ${RUNS} seeded runs of ${STEPS} steps; "obstacles first" checked ${checked} times`);
});
