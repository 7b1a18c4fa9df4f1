/**
 * Settings from a link: parsed safely from anything (seeded random query strings), echoed
 * short, applied for the visit and never stored by themselves; and the walk's crash flag.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { resolveSettings, echo, rangeOf, applyRanges, DEFAULTS, CHOICES, ECHO_MAX } from '../js/settings.js';
import { SCHEMA } from '../js/settings-schema.js';
import { readStore, STORAGE_KEY } from '../js/settings-store.js';
import { linkChanges, describeChanges } from '../js/link-settings.js';
import { markWalking, markEnded, endedUncleanly } from '../js/walk-flag.js';
import { random, memoryStorage } from './support.mjs';
import { problemText, setLanguage } from '../js/words.js';
import { applyPageWords } from '../js/page-words.js';

/** The numeric settings' ranges, from the core's schema. */
const RANGES = Object.fromEntries(SCHEMA.settings.filter((s) => s.type === 'number').map((s) => [s.key, s.range]));

test("the schema's ranges reach the checks and the form", () => {
  assert.deepEqual(Object.keys(RANGES), ['height', 'hfov', 'focal', 'warn', 'close', 'repeat', 'rate', 'step']);
  for (const [key, [min, max]] of Object.entries(RANGES)) {
    const bad = resolveSettings(`?${key}=${max + 0.01}`);
    assert.equal(bad.settings[key], DEFAULTS[key], key);
    assert.equal(bad.errors[0].setting, key);
    assert.match(problemText(bad.errors[0]), new RegExp(`: ".*" is not a number from ${min} to ${max}$`));
    assert.equal(resolveSettings(`?${key}=${min}`).settings[key], min, key);
  }
  // A form's input, as the page marks it.
  const input = { dataset: { range: 'floor_mark_m' }, min: '', max: '' };
  applyRanges({ querySelectorAll: (selector) => (selector === '[data-range]' ? [input] : []) });
  assert.deepEqual([input.min, input.max], [String(rangeOf('floor_mark_m')[0]), String(rangeOf('floor_mark_m')[1])]);
  assert.throws(() => rangeOf('nothing'), /no range for nothing/);
});

test('settings parsing on seeded random links: never throws; every value in range or a choice; errors short', () => {
  const keys = [...Object.keys(DEFAULTS), 'calibration', 'camera_height', 'x'];
  const wild = ['', 'NaN', 'Infinity', '-0', '1e309', '0x10', ' 2 ', '１', '\u202e3', 'on', 'sample', '<b>', '%00', '2.5.5'];
  const runs = 2000;
  for (let seed = 1; seed <= runs; seed++) {
    const next = random(seed);
    const params = new URLSearchParams();
    const n = Math.floor(next() * 6);
    for (let i = 0; i < n; i++) {
      const key = keys[Math.floor(next() * keys.length)];
      const roll = next();
      let value;
      if (roll < 0.3 && RANGES[key]) value = String(RANGES[key][0] + next() * (RANGES[key][1] - RANGES[key][0]) * 1.4 - 0.2);
      else if (roll < 0.5 && CHOICES[key]) value = CHOICES[key][Math.floor(next() * CHOICES[key].length)];
      else if (roll < 0.75) value = wild[Math.floor(next() * wild.length)];
      else value = Array.from({ length: Math.floor(next() * 3000) }, () => String.fromCharCode(Math.floor(next() * 0x3000))).join('');
      params.append(key, value);
    }
    const { settings, errors, fromQuery } = resolveSettings(params);
    for (const [key, [min, max]] of Object.entries(RANGES)) {
      const v = settings[key];
      assert.ok(v === null || (Number.isFinite(v) && v >= min && v <= max), `seed ${seed}: ${key} = ${v}`);
    }
    for (const [key, choices] of Object.entries(CHOICES)) assert.ok(choices.includes(settings[key]), `seed ${seed}: ${key}`);
    assert.ok(settings.close <= settings.warn, `seed ${seed}: close beyond warn`);
    assert.ok(settings.hfov === null || settings.focal === null, `seed ${seed}: both hfov and focal`);
    assert.ok(fromQuery.every((key) => key in DEFAULTS), `seed ${seed}: ${fromQuery}`);
    for (const text of errors.map(problemText)) assert.ok(text.length <= 120, `seed ${seed}: an error of ${text.length} characters`);
  }
  console.log(`settings parsing: ${runs} seeded random links`);
});

test('an echoed value is cut short and stripped of control and direction characters', () => {
  assert.equal(echo('abc'), 'abc');
  assert.equal(echo('x'.repeat(5000)), `${'x'.repeat(ECHO_MAX)}…`);
  assert.equal(echo('\u202emetres\u0000'), 'metres');
  const { errors } = resolveSettings(`?output=${'reader'.repeat(1000)}`);
  assert.equal(errors.length, 1);
  assert.ok(problemText(errors[0]).length < 100, problemText(errors[0]));
});

test('a link changes the settings of this visit only; the store is not touched', () => {
  const storage = memoryStorage({ [STORAGE_KEY]: JSON.stringify({ schema: 2, values: { warn: 3 } }) });
  const { stored } = readStore(storage);
  const { settings, fromQuery } = resolveSettings('?output=reader&tones=off&warn=3&source=sample&height=1.4', stored);
  assert.deepEqual(linkChanges(settings, fromQuery, stored), [['output', 'reader'], ['tones', 'off']], 'what equals the store or the default is no change; source is never kept');
  assert.equal(describeChanges(linkChanges(settings, fromQuery, stored)), 'way warnings reach you reader, tones with speech off');
  assert.deepEqual(JSON.parse(storage.items[STORAGE_KEY]).values, { warn: 3 });
});

test('the walk flag: set while walking, cleared by a clean end, found once after an unclean one', () => {
  const storage = memoryStorage();
  assert.equal(endedUncleanly(storage), false);
  markWalking(storage);
  markEnded(storage);
  assert.equal(endedUncleanly(storage), false);
  markWalking(storage);
  assert.equal(endedUncleanly(storage), true, 'the page was reloaded mid-walk');
  assert.equal(endedUncleanly(storage), false, 'told once');
  const throwing = { getItem() { throw new Error('SecurityError'); }, setItem() { throw new Error('SecurityError'); }, removeItem() {} };
  markWalking(throwing);
  assert.equal(endedUncleanly(throwing), false, 'no storage: nothing to tell, nothing thrown');
});

test("the page's labels: in the current language, a range in its words, an aria-label, the document's lang", () => {
  const label = { dataset: { say: 'ui.setRepeat', sayRange: 'repeat' }, textContent: '' };
  const button = { dataset: { say: 'ui.stop' }, textContent: '' };
  const group = { dataset: { sayLabel: 'ui.controls' }, setAttribute(name, value) { this[name] = value; } };
  const root = { documentElement: { lang: '' }, querySelectorAll: (selector) => (selector === '[data-say]' ? [label, button] : [group]) };
  applyPageWords(root);
  assert.deepEqual([root.documentElement.lang, label.textContent, button.textContent, group['aria-label']], ['en', 'Repeat an unchanged warning after (seconds, 2 to 30)', 'Stop', 'While walking']);
  setLanguage('de');
  applyPageWords(root);
  setLanguage('en');
  assert.deepEqual([root.documentElement.lang, label.textContent, button.textContent, group['aria-label']], ['de', 'Eine unveränderte Warnung wiederholen nach (Sekunden, 2 bis 30)', 'Stopp', 'Beim Gehen']);
});
