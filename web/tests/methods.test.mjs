/** The other methods' page logic: the focus reader, the AR mode's detection and pacing, the words, EXIF. */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { focusReader } from '../js/focus.js';
import { arSupported, SpeakPacer, SPEAK_EVERY_MS, SPEAK_UNCHANGED_MS } from '../js/xr.js';
import { stereoWords } from '../js/stereo.js';
import { focal35mm } from '../js/stereo-exif.js';
import { bearingWords, setLanguage } from '../js/words.js';

test('focus: a reported distance with its range, or null where the track reports none', () => {
  const track = (settings, capabilities) => ({ getSettings: () => settings, getCapabilities: () => capabilities });
  const read = focusReader(track({ focusDistance: 1.5 }, { focusDistance: { min: 0.1, max: 10, step: 0.01 } }));
  assert.deepEqual(read(), { focus_distance_m: 1.5, min_m: 0.1, max_m: 10, step_m: 0.01 });
  assert.deepEqual(focusReader(track({ focusDistance: 2 }, {}))(), {
    focus_distance_m: 2,
    min_m: undefined,
    max_m: undefined,
    step_m: undefined,
  });
  assert.equal(focusReader(track({ width: 640 }, {}))(), null, 'no focusDistance: does not apply');
  assert.equal(focusReader(track({ focusDistance: NaN }, {}))(), null);
  assert.equal(focusReader(undefined)(), null, 'no track');
  const throwing = { getSettings: () => { throw new Error('ended'); }, getCapabilities: () => { throw new Error('x'); } };
  assert.equal(focusReader(throwing)(), null, 'a throwing track is no reading, not a crash');
});

test('AR: detected only where immersive-ar is supported', async () => {
  assert.equal(await arSupported(undefined), false, 'no navigator.xr');
  assert.equal(await arSupported({}), false);
  assert.equal(await arSupported({ isSessionSupported: async (mode) => mode === 'immersive-ar' }), true);
  assert.equal(await arSupported({ isSessionSupported: async () => false }), false);
  assert.equal(await arSupported({ isSessionSupported: async () => { throw new Error('SecurityError'); } }), false);
});

test("AR: the bearing on screen, in the page's language", () => {
  assert.equal(bearingWords(18.4), '18° right');
  assert.equal(bearingWords(-5.2), '5° left');
  assert.equal(bearingWords(0.3), 'straight ahead');
  setLanguage('de');
  assert.equal(bearingWords(-5.2), '5° links');
  assert.equal(bearingWords(0.3), 'geradeaus');
  setLanguage('en');
});

test('AR: the distance is said at a calm rate, sooner only when it changed', () => {
  const pacer = new SpeakPacer();
  assert.equal(pacer.due(0, 3), true, 'the first reading');
  assert.equal(pacer.due(SPEAK_EVERY_MS - 1, 1), false, 'never faster than the calm rate');
  assert.equal(pacer.due(SPEAK_EVERY_MS, 2.95), false, 'unchanged: not repeated yet');
  assert.equal(pacer.due(SPEAK_EVERY_MS + 1, 2.7), true, 'changed by 0.3 m');
  assert.equal(pacer.due(SPEAK_EVERY_MS + 1 + SPEAK_UNCHANGED_MS, 2.7), true, 'unchanged, but long ago');
});

test("stereo answer: the core's words for the distance, and the default camera said", () => {
  // The distance's words are the core's (`Wording::write_measurement`, tested in Rust).
  const measured = (d, s) => `${d} m ± ${s}`;
  assert.equal(stereoWords({ distance_m: 2, sigma_m: 0.05, calibrated: true }, 'red', measured), 'The red object is 2 m ± 0.05 away.');
  assert.match(stereoWords({ distance_m: 2, sigma_m: 0.2, calibrated: false }, 'blue', measured), /default camera setting/);
});

/** A JPEG's first bytes with an APP1 EXIF segment holding FocalLengthIn35mmFilm = `f35`. */
function jpegWithFocal(f35, little) {
  const tiff = new DataView(new ArrayBuffer(8 + 2 + 12 + 4 + 2 + 12 + 4));
  tiff.setUint16(0, little ? 0x4949 : 0x4d4d);
  tiff.setUint16(2, 42, little);
  tiff.setUint32(4, 8, little); // IFD0 at 8
  tiff.setUint16(8, 1, little); // one entry: the Exif IFD pointer
  tiff.setUint16(10, 0x8769, little);
  tiff.setUint16(12, 4, little); // LONG
  tiff.setUint32(14, 1, little);
  tiff.setUint32(18, 26, little); // Exif IFD at 26
  tiff.setUint32(22, 0, little);
  tiff.setUint16(26, 1, little);
  tiff.setUint16(28, 0xa405, little);
  tiff.setUint16(30, 3, little); // SHORT
  tiff.setUint32(32, 1, little);
  tiff.setUint16(36, f35, little);
  const body = new Uint8Array(tiff.buffer);
  const segment = new Uint8Array(4 + 6 + body.length);
  const view = new DataView(segment.buffer);
  view.setUint16(0, 0xffe1);
  view.setUint16(2, 2 + 6 + body.length);
  segment.set([0x45, 0x78, 0x69, 0x66, 0, 0], 4);
  segment.set(body, 10);
  return new Uint8Array([0xff, 0xd8, ...segment, 0xff, 0xda, 0, 2]);
}

test("EXIF: the 35 mm-equivalent focal length tag is read in either byte order (the core converts it)", () => {
  for (const little of [true, false]) assert.equal(focal35mm(jpegWithFocal(26, little)), 26);
  assert.equal(focal35mm(new Uint8Array([0x89, 0x50, 0x4e, 0x47])), null, 'a PNG');
  assert.equal(focal35mm(jpegWithFocal(0, true)), 0, 'zero, "unknown": read as it is, refused by the core');
  assert.equal(focal35mm(jpegWithFocal(26, true).slice(0, 20)), null, 'truncated');
});
