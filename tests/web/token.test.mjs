// Browser tests of a server started with --token (issue 13): the dashboard asks for the token
// once, at its first 401, keeps it for the tab (sessionStorage) across views and reloads, sends
// it with every read (the event stream in its query), and a new tab asks again.
//   RULELAB=build/cli/rulelab RULELAB_SOURCE_DIR=. node tests/web/token.test.mjs
import assert from 'node:assert/strict';
import { openBrowser, run, startServer } from './harness.mjs';

const TOKEN = 'tab-secret-42';
const server = await startServer(0, ['--token', TOKEN]);
const base = `http://127.0.0.1:${server.port}`;
// The 401s the page meets before it has the token are expected; nothing else is.
const b = await openBrowser((text) => /401/.test(text));
const { context, page } = b;
const tests = [];
const test = (name, fn) => tests.push({ name, fn });

async function call(method, path, body) {
  const res = await fetch(base + path, {
    method, headers: { Authorization: `Bearer ${TOKEN}`, 'Content-Type': 'application/json' },
    body: body === undefined ? (method === 'POST' ? '' : undefined) : JSON.stringify(body),
  });
  assert.ok(res.ok, `${method} ${path}: ${res.status}`);
  return res.json();
}

const { id: sid } = await call('POST', '/api/v1/sessions', { name: 'guarded', world: { kind: 'rules', name: 'slippery' } });
for (let i = 0; i < 3; ++i) await call('POST', `/api/v1/sessions/${sid}/steps`, {});

// Each page answers the prompts it gets with `answers` in turn and counts them.
function answering(p, answers) {
  const asked = [];
  p.on('dialog', async (d) => {
    asked.push(d.message());
    if (d.type() === 'prompt') await d.accept(answers[Math.min(asked.length - 1, answers.length - 1)]);
    else await d.dismiss();
  });
  return asked;
}

test('without a token nothing is readable, not even the list', async () => {
  const res = await fetch(`${base}/api/v1/sessions`);
  assert.equal(res.status, 401);
  assert.match(res.headers.get('WWW-Authenticate') || '', /^Bearer/);
  assert.equal((await fetch(`${base}/api/v1/health`)).status, 200);
});

const asked = answering(page, [TOKEN]);

test('the page asks once and then shows the sessions', async () => {
  await page.goto(`${base}/#/sessions`);
  await page.locator('.session-list', { hasText: 'guarded' }).waitFor();
  assert.equal(asked.length, 1, asked.join(' | '));
  assert.match(asked[0], /access token/);
  assert.equal(await page.evaluate(() => sessionStorage.getItem('rulelab.token')), TOKEN);
});

test('other views, the event stream and a reload use the kept token without asking', async () => {
  await page.goto(`${base}/#/sessions/${sid}`);
  await page.locator('.session-view h1, .session-view h2', { hasText: 'guarded' }).first().waitFor();
  // A step made elsewhere reaches the page over the event stream (its token is in the query).
  await call('POST', `/api/v1/sessions/${sid}/steps`, {});
  await page.locator('.numbers-panel h2', { hasText: 'at step 4' }).waitFor({ timeout: 15000 });
  await page.reload();
  await page.locator('.numbers-panel h2', { hasText: 'at step 4' }).waitFor();
  assert.equal(asked.length, 1, asked.join(' | '));
});

test('a new tab asks again; a wrong token is refused and asked for once more at the next read', async () => {
  const tab = await context.newPage();
  const tabAsked = answering(tab, ['wrong', TOKEN]);
  await tab.goto(`${base}/#/sessions`);
  // The first answer is wrong: the request is refused (one retry, no loop of prompts).
  await tab.locator('[role=alert]', { hasText: /token|401|unauthori[sz]ed/i }).first().waitFor();
  assert.equal(tabAsked.length, 1, tabAsked.join(' | '));
  await tab.reload();
  await tab.locator('.session-list', { hasText: 'guarded' }).waitFor();
  assert.equal(tabAsked.length, 2, tabAsked.join(' | '));
  await tab.close();
});

await run(tests, b, () => [server]);
