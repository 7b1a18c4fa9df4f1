/**
 * What carries over from one page load to the next is told, and nothing is silently made
 * permanent: a crash in the middle of a walk is said (urgently) after the reload; a clean Stop
 * or a reload is not; settings from a link apply to that visit only, until the user keeps them;
 * an ignored setting is told once, its value cut short.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { setUp, spiedContext, openPage, spoken, spokenTimed, reports, tones, waitFor } from './helpers.mjs';

const UNCLEAN = 'Sightline stopped unexpectedly during the last walk, and gave no warnings after that. Tap Start to begin again.';

const env = setUp();

const storeOf = (page) => page.evaluate(() => JSON.parse(localStorage.getItem('sightline.settings') ?? 'null'));
const ready = (page) => page.waitForFunction(() => /^(Ready|Bereit)\./.test(document.getElementById('state').textContent));

test('a crash mid-walk is told after the reload, urgently and once; a clean Stop is not', async () => {
  const context = await spiedContext(env.browser, { serviceWorkers: 'block' });
  try {
    const { page } = await openPage(context, `${env.server.url}?source=sample`);
    await page.click('#start');
    assert.ok(await waitFor(async () => (await reports(page)).length > 3, 15000), 'walking');
    // The walk ends uncleanly: the tab goes away and nothing of the page runs as it does, as
    // after a renderer crash or an operating system killing it — here the clean end's removal
    // of the flag is made to do nothing. (A real `Page.crash` leaves Playwright's page
    // unusable for the reload.)
    await page.evaluate(() => (Storage.prototype.removeItem = () => {}));
    await page.reload();
    await ready(page);
    const shown = await page.textContent('#said');
    await page.click('#start');
    assert.ok(await waitFor(async () => (await spoken(page)).includes(UNCLEAN), 5000), `said: ${JSON.stringify(await spoken(page))}`);
    const said = await spokenTimed(page);
    for (const { text, at_ms } of said) console.log(`[crash] ${((at_ms - said[0].at_ms) / 1000).toFixed(2)} s: "${text}"`);
    assert.equal(shown, UNCLEAN, 'shown at load, before any tap');
    assert.equal(said[0].text, UNCLEAN, 'the first thing said at Start');
    assert.ok((await tones(page)).some((s) => s.kind === 'failure'), 'with the failure cue');
    // A clean Stop, then a reload: nothing to tell.
    await page.click('#start');
    await page.reload();
    await ready(page);
    await page.click('#start');
    await page.waitForTimeout(1500);
    assert.ok(!(await spoken(page)).includes(UNCLEAN), 'not after a clean Stop');
  } finally {
    await context.close();
  }
});

test('link settings apply to this visit only; kept on this phone only when the user taps Keep', async () => {
  const context = await spiedContext(env.browser, { serviceWorkers: 'block' });
  try {
    const { page, errors } = await openPage(context, `${env.server.url}?output=reader&tones=off&source=sample`);
    assert.equal(await storeOf(page), null, 'nothing stored');
    assert.equal(await page.isVisible('#link-keep'), true, 'a visible way to keep them');
    const note = await page.textContent('#link-note');
    console.log(`[link] ${note}`);
    assert.match(note, /this visit only: way warnings reach you reader, tones with speech off/);
    // The next visit without the link: the defaults, and the first-run choice (nothing was chosen).
    await page.goto(env.server.url);
    await ready(page);
    assert.equal(await page.isVisible('#first-run'), true, 'the first-run choice, as nothing was kept');
    assert.equal(await page.isChecked('input[name="tones"]'), true);
    // Kept on request.
    await page.goto(`${env.server.url}?output=reader&tones=off&source=sample`);
    await ready(page);
    await page.click('#link-keep');
    assert.deepEqual((await storeOf(page)).values, { output: 'reader', tones: 'off' }, 'source is never kept');
    assert.match(await page.textContent('#link-note'), /^Kept on this phone/);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('an ignored link setting is told once, its value cut short', async () => {
  const context = await spiedContext(env.browser, { serviceWorkers: 'block' });
  try {
    const { page } = await openPage(context, `${env.server.url}?source=sample&warn=${'9'.repeat(4000)}`);
    await page.click('#start');
    const told = await waitFor(async () => (await spoken(page)).find((t) => t.startsWith('Setting ignored')), 5000);
    console.log(`[long value] said: "${told}"`);
    assert.ok(told && told.length <= 120, `${told?.length} characters`);
    // Told once means not told again at the next Start. (Within the first walk, a warning
    // cutting in on the note makes it be said again after the warning: speech-queue rule 4.)
    await page.click('#start');
    const before = (await spoken(page)).length;
    await page.click('#start');
    await page.waitForTimeout(1500);
    const after = (await spoken(page)).slice(before);
    assert.ok(after.length > 0, 'the second walk is heard');
    assert.deepEqual(after.filter((t) => t.startsWith('Setting ignored')), [], 'not told again at the next Start');
  } finally {
    await context.close();
  }
});
