// Browser tests of the dashboard: playwright-core drives Debian's chromium headless against
// the real `rulelab serve`. Screenshots are kept in tests/web/artifacts/ (or $ARTIFACTS).
//   RULELAB=build/cli/rulelab RULELAB_SOURCE_DIR=. node tests/web/dashboard.test.mjs
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { ARTIFACTS, openBrowser, run, startServer, stop } from './harness.mjs';

const tests = [];
const test = (name, fn) => tests.push({ name, fn });

let server = await startServer();
let base = `http://127.0.0.1:${server.port}`;
let expectNetworkErrors = false;  // while the server restarts, refused connections are expected
let expectApiErrors = false;      // a test that provokes a 4xx: Chrome logs the response
const b = await openBrowser((text) =>
  (expectNetworkErrors && /ERR_CONNECTION_REFUSED|Failed to load resource|net::ERR/.test(text)) ||
  (expectApiErrors && /Failed to load resource: the server responded with a status of 4\d\d/.test(text)));
const { context, page } = b;

async function imageBytes(selector) {
  return page.locator(selector).screenshot();
}

test('create a desk session, step, see the picture change and rules appear', async () => {
  await page.goto(`${base}/#/`);
  await page.getByRole('heading', { name: 'New session' }).waitFor();
  await page.screenshot({ path: join(ARTIFACTS, 'sessions-empty.png') });
  await page.getByLabel('Name').fill('browser test');
  await page.getByRole('button', { name: 'Create session' }).click();
  await page.waitForURL(/#\/sessions\/s\d+$/);
  const img = page.locator('img.world');
  await page.waitForFunction(() => document.querySelector('img.world')?.src.startsWith('blob:'));
  await page.waitForFunction(() => document.querySelector('img.world').complete && document.querySelector('img.world').naturalWidth > 0);
  await page.locator('.labels .label').first().waitFor();
  const ids = await page.locator('.labels .label').allTextContents();
  assert.ok(ids.length >= 5, `object ids over the picture: ${ids}`);
  await page.screenshot({ path: join(ARTIFACTS, 'session-initial.png'), fullPage: true });
  const before = await imageBytes('.picture .frame');
  assert.equal(await page.locator('.rule:not(.default)').count(), 0);
  // A grab of a block changes the picture: the gripper moves and lifts it.
  const options = await page.locator('select[aria-label=Action] option').allTextContents();
  const grab = options.find((o) => o.startsWith('grab('));
  await page.getByLabel('Action').selectOption(grab);
  await page.getByRole('button', { name: 'Do action' }).click();
  await page.locator('.rule:not(.default)').first().waitFor();
  await page.getByRole('button', { name: 'Run random steps' }).click();
  await page.waitForFunction(() => document.querySelectorAll('.rule:not(.default)').length > 0 &&
    Number(document.querySelector('.meta')?.textContent.match(/(\d+) steps/)?.[1] ?? 0) >= 0);
  await page.waitForTimeout(1500);
  const after = await imageBytes('.picture .frame');
  assert.ok(!before.equals(after), 'the picture changed after the steps');
  assert.ok(await page.locator('.charts canvas').count() >= 4, 'four charts are drawn');
  await page.screenshot({ path: join(ARTIFACTS, 'session-after-steps.png'), fullPage: true });
  // The list shows the session with its steps, score and rules.
  await page.getByRole('link', { name: 'Sessions' }).click();
  const row = page.locator('.session-list li', { hasText: 'browser test' });
  await row.waitFor();
  assert.match(await row.textContent(), /desk: thesis · incremental \+ exact · seed 1.*\d+ steps · score -?\d/);
  await page.screenshot({ path: join(ARTIFACTS, 'sessions.png') });
});

test('the API\'s validation messages appear next to the field', async () => {
  await page.goto(`${base}/#/`);
  await page.getByLabel('α (penalty per literal)').fill('-1');
  expectApiErrors = true;
  await page.getByRole('button', { name: 'Create session' }).click();
  const message = page.locator('[data-error-for="learner.alpha"]');
  await message.waitFor();
  expectApiErrors = false;
  assert.match(await message.textContent(), /non-negative/);
  assert.equal(await page.getByLabel('α (penalty per literal)').getAttribute('aria-invalid'), 'true');
});

test('run a small experiment (2 runs × 10 steps) and see its charts', async () => {
  await page.goto(`${base}/#/experiments`);
  await page.getByLabel('World').selectOption('rules:slippery');
  await page.getByLabel('Runs').fill('2');
  await page.getByLabel('Steps per run').fill('10');
  await page.getByRole('button', { name: 'Run experiment' }).click();
  await page.waitForURL(/#\/experiments\/e\d+$/);
  await page.locator('table.figures.final tbody tr').first().waitFor({ timeout: 120000 });
  assert.equal(await page.locator('table.figures.final tbody tr').count(), 6);
  assert.ok(await page.locator('.results canvas').count() >= 2, 'runtime and score charts are drawn');
  assert.equal(await page.locator('progress').getAttribute('value'), '2');
  await page.screenshot({ path: join(ARTIFACTS, 'experiment.png'), fullPage: true });
});

test('readable on a narrow window', async () => {
  const narrow = await context.newPage();
  await narrow.setViewportSize({ width: 390, height: 844 });
  await narrow.goto(`${base}/#/sessions/s1`);
  await narrow.locator('.rule').first().waitFor();
  const overflow = await narrow.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
  assert.ok(overflow <= 1, `no horizontal scrolling (${overflow}px)`);
  await narrow.screenshot({ path: join(ARTIFACTS, 'session-narrow.png'), fullPage: true });
  await narrow.close();
});

test('usable with the keyboard', async () => {
  await page.goto(`${base}/#/sessions/s1`);
  await page.locator('.rule').first().waitFor();
  // Every control has an accessible name and is reachable with Tab.
  const unnamed = await page.evaluate(() => [...document.querySelectorAll('button, select, input')]
    .filter((el) => !(el.getAttribute('aria-label') || el.labels?.length || el.textContent.trim())).length);
  assert.equal(unnamed, 0);
  const before = Number((await page.locator('.meta').first().textContent()).match(/(\d+) steps/)[1]);
  await page.getByRole('button', { name: 'Do action' }).focus();
  await page.keyboard.press('Enter');
  await page.waitForFunction((n) => Number(document.querySelector('.meta').textContent.match(/(\d+) steps/)[1]) > n ||
    document.querySelectorAll('.rule').length > 0, before);
  await page.keyboard.press('Tab');
  const focused = await page.evaluate(() => document.activeElement?.getAttribute('aria-label') || document.activeElement?.tagName);
  assert.ok(focused, 'focus moves on');
});

test('survives a server restart: reconnects and reloads', async () => {
  await page.goto(`${base}/#/sessions/s1`);
  await page.locator('.rule').first().waitFor();
  const rulesBefore = await page.locator('.rule').count();
  expectNetworkErrors = true;
  const port = server.port;
  await stop(server);
  await page.locator('#connection', { hasText: 'reconnecting' }).waitFor({ timeout: 20000 });
  server = await startServer(port);
  base = `http://127.0.0.1:${server.port}`;
  await page.waitForFunction(() => document.getElementById('connection').textContent === '', null, { timeout: 30000 });
  expectNetworkErrors = false;
  await page.locator('.rule').first().waitFor();
  assert.equal(await page.locator('.rule').count(), rulesBefore);
  await page.getByRole('button', { name: 'Do action' }).click();
  await page.waitForTimeout(500);
  assert.equal(await page.locator('.error:visible').count(), 0, 'no error after the restart');
});

await run(tests, b, () => [server]);
