/**
 * The settings store: schema-versioned in `localStorage`, validated on load. Pure checks of
 * `settings.js` and `verbosity.js` first (a damaged value is reset and described, a calibration
 * reaches the engine's configuration), then in the browser: settings surviving a reload (and
 * heard in the chosen language and verbosity), a store of garbage JSON and one with out-of-range
 * values reset with the user told on screen and aloud, a schema-1 store migrated, and "Reset all".
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { resolveSettings, engineConfig, DEFAULTS } from '../../web/js/settings.js';
import { readStore, writeStore, saveSettings, STORAGE_KEY, LEGACY_KEY, SCHEMA_VERSION } from '../../web/js/settings-store.js';
import { STORE_SAY, problemText, say, setLanguage } from '../../web/js/words.js';
import { warningText } from '../../web/js/verbosity.js';
import { Feedback } from '../../web/js/feedback.js';
import { TonePlayer } from '../../web/js/tones.js';
import { setUp, spiedContext, openPage, spoken, waitFor } from './helpers.mjs';
import { memoryStorage } from '../../web/tests/support.mjs';

const CALIBRATION = { focal_per_long_side: 0.79, focal_rel_sigma: 0.006, object: 'a4', distance_m: 1, shots: 5 };

test('store: garbage JSON, a newer schema and a non-object are reset whole, with the reason', () => {
  for (const [text, said] of [
    ['{not json', STORE_SAY.unreadable],
    ['[1, 2]', STORE_SAY.unreadable],
    [JSON.stringify({ schema: 2, values: 'x' }), STORE_SAY.unreadable],
    [JSON.stringify({ schema: SCHEMA_VERSION + 1, values: { warn: 3 } }), STORE_SAY.newer],
  ]) {
    const storage = memoryStorage({ [STORAGE_KEY]: text });
    const { stored, problems } = readStore(storage);
    assert.deepEqual({ stored, problems: problems.map(problemText) }, { stored: {}, problems: [said] }, text);
    assert.deepEqual(JSON.parse(storage.items[STORAGE_KEY]), { schema: SCHEMA_VERSION, values: {} }, 'rewritten empty');
  }
  assert.deepEqual(readStore(undefined), { stored: {}, problems: [] }, 'no storage: nothing stored, nothing to tell');
  const throwing = { getItem: () => { throw new Error('SecurityError'); } };
  assert.deepEqual(readStore(throwing), { stored: {}, problems: [] });
  assert.equal(writeStore(throwing, {}), false);
});

test('store: each out-of-range or damaged value is reset to its default and named; good values stay', () => {
  const values = {
    warn: 99, close: 'abc', units: 'feet', repeat: 10, rate: 7, verbosity: 'loud', language: 'de', haptics: 'off',
    calibration: { ...CALIBRATION, focal_per_long_side: 42 }, camera_height: { height_m: 1.2, sigma_m: 0.02, source: 'entered' }, source: 'sample',
  };
  const storage = memoryStorage({ [STORAGE_KEY]: JSON.stringify({ schema: SCHEMA_VERSION, values }) });
  const { stored, problems } = readStore(storage);
  assert.deepEqual(stored, { units: 'feet', repeat: 10, language: 'de', haptics: 'off', camera_height: values.camera_height });
  assert.deepEqual(problems.map(problemText), [
    'The stored warning distance was not valid (99), so it was reset to its default (2.5).',
    'The stored close-warning distance was not valid ("abc"), so it was reset to its default (1).',
    'The stored speech rate was not valid (7), so it was reset to its default (1.1).',
    'The stored verbosity was not valid ("loud"), so it was reset to its default (numbers).',
    'The stored camera calibration was damaged, so it was reset to its default (none).',
  ]);
  assert.deepEqual(JSON.parse(storage.items[STORAGE_KEY]).values, stored, 'the store is cleaned: told once');
  assert.deepEqual(readStore(storage).problems, []);
  const beyond = memoryStorage({ [STORAGE_KEY]: JSON.stringify({ schema: SCHEMA_VERSION, values: { warn: 2, close: 3 } }) });
  const told = readStore(beyond).problems;
  assert.deepEqual(told.map(problemText), ['The stored close-warning distance was beyond the warning distance, so it was reset to its default (1).']);
  // In German, with the locale's decimal point.
  setLanguage('de');
  try {
    assert.deepEqual(told.map(problemText), ['Die gespeicherte Einstellung „Nahwarnabstand“ lag über dem Warnabstand und wurde auf ihren Standardwert (1) zurückgesetzt.']);
    assert.equal(problemText(problems[0]), 'Die gespeicherte Einstellung „Warnabstand“ war ungültig (99) und wurde auf ihren Standardwert (2,5) zurückgesetzt.');
    assert.equal(problemText(problems[4]), 'Die gespeicherte Einstellung „Kamerakalibrierung“ war beschädigt und wurde auf ihren Standardwert (keiner) zurückgesetzt.');
    assert.equal(say('settingIgnored', { problem: problemText(resolveSettings('?warn=99').errors[0]) }), 'Einstellung ignoriert: Warnabstand: „99“ ist keine Zahl von 0,5 bis 8.');
  } finally {
    setLanguage('en');
  }
});

test('store: schema 1 (a flat object under the old key) is migrated', () => {
  const storage = memoryStorage({ [LEGACY_KEY]: JSON.stringify({ repeat: 10, output: 'reader' }) });
  assert.deepEqual(readStore(storage), { stored: { repeat: 10, output: 'reader' }, problems: [] });
  assert.equal(storage.items[LEGACY_KEY], undefined);
  assert.deepEqual(JSON.parse(storage.items[STORAGE_KEY]), { schema: 2, values: { repeat: 10, output: 'reader' } });
  assert.equal(saveSettings(storage, { repeat: null, units: 'steps' }), true);
  assert.deepEqual(readStore(storage).stored, { output: 'reader', units: 'steps' });
});

test('engineConfig: the stored calibration is the camera (calibrated, its sigma); a stated focal wins; language and height SD pass', () => {
  const stored = { calibration: CALIBRATION, language: 'de', height: 1.26, camera_height: { height_m: 1.26, sigma_m: 0.0525, source: 'body_height' } };
  const config = engineConfig(resolveSettings('', stored).settings, 320, 240);
  assert.deepEqual(config.camera, { focal_per_long_side: 0.79, principal_point_rel: [0.5, 0.5], calibrated: true, focal_rel_sigma: 0.006 });
  assert.equal(config.language, 'de');
  assert.equal(config.camera_height_m, 1.26);
  assert.equal(config.camera_height_sigma_m, 0.0525);
  const linked = engineConfig(resolveSettings('?focal=0.9&height=1.5', stored).settings, 320, 240);
  assert.deepEqual(linked.stated_focal, { focal_per_long_side: 0.9 }, 'a focal length in the link wins for this visit');
  assert.equal(linked.camera, undefined);
  assert.equal(linked.camera_height_sigma_m, undefined, 'the record is about another height');
  assert.equal(engineConfig(resolveSettings('').settings, 320, 240).camera, undefined, 'uncalibrated: the core prior');
});

test("verbosity: numbers as the core says them, the core's band phrase for bands, nothing for tones only", () => {
  const warning = { phrase: 'Hindernis, etwa 2,5 Meter, links', band_phrase: 'Hindernis, nah, links' };
  assert.equal(warningText(warning, 'numbers'), 'Hindernis, etwa 2,5 Meter, links');
  assert.equal(warningText(warning, 'bands'), 'Hindernis, nah, links');
  assert.equal(warningText(warning, 'tones'), null);
});

test('feedback: the voice gets the rate, the chosen voice and the warning language; tones-only verbosity says no warning; haptics off', () => {
  const utterances = [];
  const voices = [{ name: 'Anna' }, { name: 'Daniel' }];
  const synth = { speak: (u) => utterances.push(u), cancel() {}, getVoices: () => voices };
  class Utterance extends EventTarget {
    constructor(text) {
      super();
      this.text = text;
    }
  }
  const sounds = [];
  const feedback = new Feedback({
    settings: { ...DEFAULTS, rate: 1.6, voice: 'Anna', language: 'de', verbosity: 'bands' },
    regions: { polite: null, assertive: null },
    player: { unlock() {}, play: (sound) => sounds.push(sound.kind) },
    show() {},
    speech: { synth, Utterance },
    now: () => 0,
  });
  feedback.start({ warn_distance_m: 2.5, close_distance_m: 1 });
  const report = { status: 'ok', obstacles: [{ distance_m: 2, bearing_deg: 0 }], warning: { phrase: 'Hindernis, etwa 2 Meter, geradeaus', band_phrase: 'Hindernis, nah, geradeaus', urgency: 'warning', interrupt: false } };
  feedback.report(report);
  const [said] = utterances;
  assert.deepEqual({ text: said.text, rate: said.rate, voice: said.voice?.name, lang: said.lang }, { text: 'Hindernis, nah, geradeaus', rate: 1.6, voice: 'Anna', lang: 'de-DE' });
  said.dispatchEvent(new Event('end'));
  feedback.configure({ ...DEFAULTS, verbosity: 'tones' });
  assert.equal(feedback.tonesOn, true, 'tones-only verbosity plays the pulses');
  feedback.report({ ...report, warning: { ...report.warning, phrase: 'Obstacle, about 1 and a half metres, ahead' } });
  assert.equal(utterances.length, 1, 'no warning is said');
  feedback.stop('Sightline stopped.');
  assert.equal(utterances.at(-1).voice, undefined, 'back to the default voice');

  const buzzes = [];
  const player = new TonePlayer({ AudioContext: null, vibrate: (pattern) => buzzes.push(pattern) });
  player.play({ kind: 'pulse', notes: [], pan: 0, vibrate_ms: [20] });
  player.haptics = false;
  player.play({ kind: 'pulse', notes: [], pan: 0, vibrate_ms: [20] });
  assert.deepEqual(buzzes, [[20]], 'no vibration with haptics off');
});

const env = setUp();

/** A context whose pages start with `text` in the store (once: a reload keeps what the page wrote). */
async function contextWithStore(text, key = STORAGE_KEY) {
  const context = await spiedContext(env.browser, { serviceWorkers: 'block' });
  await context.addInitScript(
    ([k, t]) => {
      if (sessionStorage.getItem('seeded')) return;
      sessionStorage.setItem('seeded', 'yes');
      localStorage.setItem(k, t);
    },
    [key, text],
  );
  return context;
}

/** The page's store. */
const storeOf = (page) => page.evaluate((key) => JSON.parse(localStorage.getItem(key)), STORAGE_KEY);

test('settings survive a reload, and the sample is heard in the chosen language and verbosity', async () => {
  const context = await spiedContext(env.browser, { serviceWorkers: 'block' });
  const { page, errors } = await openPage(context, `${env.server.url}?source=sample`);
  await page.click('#settings summary');
  await page.selectOption('#set-verbosity', 'bands');
  await page.selectOption('#set-language', 'de');
  await page.fill('#set-rate', '1.5');
  await page.dispatchEvent('#set-rate', 'change');
  await page.uncheck('input[name="haptics"]');
  await page.selectOption('#set-units', 'feet');
  // In the language just chosen.
  assert.match(await page.textContent('#settings-note'), /^Gespeichert\./);
  await page.reload();
  await page.waitForFunction(() => /^(Ready|Bereit)\./.test(document.getElementById('state').textContent));
  const form = await page.evaluate(() => {
    const { elements } = document.getElementById('settings-form');
    return { verbosity: elements.verbosity.value, language: elements.language.value, rate: elements.rate.value, haptics: elements.haptics.checked, units: elements.units.value };
  });
  assert.deepEqual(form, { verbosity: 'bands', language: 'de', rate: '1.5', haptics: false, units: 'feet' });
  const store = await storeOf(page);
  assert.equal(store.schema, 2);
  assert.deepEqual(store.values, { verbosity: 'bands', language: 'de', rate: 1.5, haptics: 'off', units: 'feet' }, "the panel's choices (the link's channel is for the visit only)");
  await page.click('#start');
  const german = await waitFor(async () => (await spoken(page)).find((t) => /^[A-ZÄÖÜ][\wäöüß ]*, (nah|sehr nah), (links|geradeaus|rechts|auf \d+ Uhr)$/.test(t)), 25000);
  assert.ok(german, `a German band warning; said: ${JSON.stringify(await spoken(page))}`);
  console.log(`[reload] heard after the reload: "${german}"`);
  assert.deepEqual(errors, []);
  await context.close();
});

test('a store of garbage JSON: start-up goes on, every setting is reset, and the user is told (screen and voice)', async () => {
  const context = await contextWithStore('{"schema": 2, "values": {"warn": 3,');
  const { page, errors } = await openPage(context, `${env.server.url}?source=sample`);
  assert.match(await page.textContent('#state'), new RegExp(`^Ready\\. ${STORE_SAY.unreadable.replace(/\./g, '\\.')}`));
  assert.equal(await page.textContent('#settings-note'), STORE_SAY.unreadable, 'in the status region, for a screen reader');
  assert.deepEqual((await storeOf(page)).values, {}, "rewritten empty (the link's channel is for the visit only)");
  await page.click('#start');
  assert.ok(await waitFor(async () => (await spoken(page)).includes(STORE_SAY.unreadable), 5000), `said: ${JSON.stringify(await spoken(page))}`);
  assert.deepEqual(errors, []);
  await context.close();
});

test('out-of-range stored values are reset to their defaults, the user is told which, the rest apply', async () => {
  const values = { warn: 99, units: 'steps', repeat: 1e9, calibration: { ...CALIBRATION, focal_rel_sigma: -1 } };
  const context = await contextWithStore(JSON.stringify({ schema: 2, values }));
  const { page, errors } = await openPage(context, `${env.server.url}?source=sample`);
  const note = await page.textContent('#settings-note');
  for (const part of ['warning distance was not valid (99), so it was reset to its default (2.5)', 'repeat interval was not valid', 'camera calibration was damaged']) {
    assert.ok(note.includes(part), `"${part}" in "${note}"`);
  }
  const form = await page.evaluate(() => {
    const { elements } = document.getElementById('settings-form');
    return { warn: elements.warn.value, repeat: elements.repeat.value, units: elements.units.value };
  });
  assert.deepEqual(form, { warn: '2.5', repeat: '4', units: 'steps' });
  assert.deepEqual((await storeOf(page)).values, { units: 'steps' });
  await page.click('#start');
  const told = await waitFor(async () => (await spoken(page)).find((t) => t.startsWith('The stored warning distance')), 5000);
  assert.ok(told, `said: ${JSON.stringify(await spoken(page))}`);
  await page.reload();
  await page.waitForFunction(() => /^(Ready|Bereit)\./.test(document.getElementById('state').textContent));
  assert.equal(await page.textContent('#state'), 'Ready. Tap Start.', 'told once: the store was cleaned');
  assert.deepEqual(errors, []);
  await context.close();
});

test('in German, a damaged store and an ignored link setting are told in German, on screen and aloud', async () => {
  const context = await contextWithStore(JSON.stringify({ schema: 2, values: { warn: 99, language: 'de' } }));
  const { page, errors } = await openPage(context, `${env.server.url}?source=sample&close=abc`);
  const reset = 'Die gespeicherte Einstellung „Warnabstand“ war ungültig (99) und wurde auf ihren Standardwert (2,5) zurückgesetzt.';
  const ignored = 'Nahwarnabstand: „abc“ ist keine Zahl von 0,5 bis 8';
  assert.equal(await page.textContent('#state'), `Bereit. ${reset} Einige Einstellungen wurden ignoriert: ${ignored}.`);
  assert.equal(await page.textContent('#settings-note'), reset);
  await page.click('#start');
  const told = async () => (await spoken(page)).filter((t) => t === reset || t === `Einstellung ignoriert: ${ignored}.`);
  assert.ok(await waitFor(async () => (await told()).length === 2, 8000), `said: ${JSON.stringify(await spoken(page))}`);
  assert.deepEqual(errors, []);
  await context.close();
});

test('a schema-1 store is migrated, and "Reset all" empties the store and says so', async () => {
  const context = await contextWithStore(JSON.stringify({ repeat: 12, directions: 'clock' }), LEGACY_KEY);
  const { page, errors } = await openPage(context, `${env.server.url}?source=sample`);
  const migrated = await page.evaluate(([key, legacy]) => ({ store: JSON.parse(localStorage.getItem(key)), legacy: localStorage.getItem(legacy) }), [STORAGE_KEY, LEGACY_KEY]);
  assert.deepEqual(migrated, { store: { schema: 2, values: { repeat: 12, directions: 'clock' } }, legacy: null });
  await page.click('#settings summary');
  assert.equal(await page.inputValue('#set-repeat'), '12');
  await page.click('#reset-all');
  assert.equal(await page.textContent('#settings-note'), STORE_SAY.reset);
  assert.ok(await waitFor(async () => (await spoken(page)).includes(STORE_SAY.reset), 3000), `said: ${JSON.stringify(await spoken(page))}`);
  assert.deepEqual((await storeOf(page)).values, {});
  assert.equal(await page.inputValue('#set-repeat'), String(DEFAULTS.repeat));
  assert.equal(await page.inputValue('#set-directions'), DEFAULTS.directions);
  assert.deepEqual(errors, []);
  await context.close();
});
