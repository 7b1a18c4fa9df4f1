/** Accessibility: axe-core finds no violations on the start screen nor on the running screen. */
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import AxeBuilder from '@axe-core/playwright';
import { requireBuild, serveRoot, launch, spiedContext, reports, waitFor } from './helpers.mjs';

let server;
let browser;
before(async () => {
  requireBuild();
  server = await serveRoot();
  browser = await launch();
});
after(async () => {
  await browser?.close();
  await server?.close();
});

/** Runs axe and fails with every violation listed. */
async function assertNoViolations(page, where) {
  const { violations, passes } = await new AxeBuilder({ page }).analyze();
  const listed = violations.map((v) => `${v.id} (${v.impact}): ${v.help} — ${v.nodes.map((n) => n.target.join(' ')).join(', ')}`);
  console.log(`[a11y] ${where}: ${passes.length} rules pass, ${violations.length} violations`);
  assert.deepEqual(listed, [], `axe violations on the ${where}`);
}

test('the start screen and the running screen have no axe violations', async () => {
  const context = await spiedContext(browser, { serviceWorkers: 'block' });
  const page = await context.newPage();
  await page.goto(`${server.url}?source=sample`);
  await page.waitForFunction(() => document.getElementById('state').textContent.startsWith('Ready'));
  await assertNoViolations(page, 'start screen');
  // The button is the first control, labelled, and big.
  const box = await page.locator('#start').boundingBox();
  const viewport = page.viewportSize();
  assert.ok(box.height * box.width > 0.3 * viewport.height * viewport.width, 'Start fills much of the screen');
  await page.click('#start');
  assert.ok(await waitFor(async () => (await reports(page)).length > 0, 15000), 'running');
  assert.equal(await page.textContent('#start'), 'Stop');
  await assertNoViolations(page, 'running screen');
  await context.close();
});
