/**
 * The page's words: looked up by key in the core's message table (`messages.js`, generated
 * from `src/messages.rs`) in the chosen language, placeholders filled, live when the language
 * changes.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { say, setLanguage, SAY, STEREO_SAY, TWO_SHOT_SAY, XR_SAY, CALIBRATION_SAY } from '../js/words.js';

test('a message in the chosen language, its placeholders filled; an unknown language is English', () => {
  setLanguage('de');
  assert.equal(SAY.starting, 'Sightline startet.');
  assert.equal(STEREO_SAY.distance('red', '2 Meter'), 'Das Objekt in Rot ist 2 Meter entfernt.');
  assert.equal(XR_SAY.placed('2 Meter, plus minus 4 Zentimeter'), 'Anker gesetzt, 2 Meter, plus minus 4 Zentimeter.');
  assert.equal(say('aheadMore', 3), 'Und 3 weitere.');
  assert.equal(CALIBRATION_SAY.badDistance([0.05, 50]).split(',').slice(0, 3).join(','), 'Geben Sie den Abstand von der Kamera zum Objekt ein, 0,05 bis 50 Meter');
  assert.equal(CALIBRATION_SAY.tooSmall('sheet').split(':')[0], 'Das Blatt ist im Bild zu klein');
  assert.match(CALIBRATION_SAY.checked(1.5, 1.5, 5, true), /^Geprüft: 1,50 Meter gemessen, 1,50 Meter erwartet\. Innerhalb von 5 Prozent/);
  setLanguage('en');
  // The same tables follow the language: read when used, not when loaded.
  assert.equal(SAY.starting, 'Starting Sightline.');
  assert.equal(STEREO_SAY.notFound('blue').split('.')[0], 'No blue object found in both pictures');
  assert.equal(TWO_SHOT_SAY.first('10 centimetres').includes('Slide the phone 10 centimetres straight'), true);
  assert.equal(say('stereoFailed', { error: 'NoMatch' }), 'The distance could not be measured (NoMatch).');
  assert.equal(CALIBRATION_SAY.found('card'), 'Found the card. Hold still.');
  assert.equal(CALIBRATION_SAY.checked(1.02, 1, 5, false), 'Checked: 1.02 metres measured, 1.00 metres expected. More than 5 percent off: check the distances and calibrate again.');
  setLanguage('fr');
  assert.equal(SAY.starting, 'Starting Sightline.');
  assert.throws(() => say('noSuchKey'), /no message noSuchKey/);
  setLanguage('en');
});
