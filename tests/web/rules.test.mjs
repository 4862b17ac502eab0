// Browser tests of the session's research views (issue 15): the figures of the last step with
// their meanings (the score apart as log-likelihood and penalty, per experience, held-out and
// distance to the true rules), the notation legend, each rule's coverage and the experiences
// it covers, and the rule set's history as diffs.
//   RULELAB=build/cli/rulelab RULELAB_SOURCE_DIR=. node tests/web/rules.test.mjs
import assert from 'node:assert/strict';
import { apiClient, openBrowser, run, startServer } from './harness.mjs';

const server = await startServer();
const base = `http://127.0.0.1:${server.port}`;
const b = await openBrowser();
const { page } = b;
const tests = [];
const test = (name, fn) => tests.push({ name, fn });

const api = apiClient(base);

const { id: sid } = await api('POST', '/api/v1/sessions', { world: { kind: 'rules', name: 'slippery' }, seed: 3 });
for (let i = 0; i < 40; ++i) await api('POST', `/api/v1/sessions/${sid}/steps`, {});

test('the figures of the last step, each with its meaning', async () => {
  await page.goto(`${base}/#/sessions/${sid}`);
  const panel = page.locator('.numbers-panel');
  await panel.locator('h2', { hasText: 'at step 40' }).waitFor();
  const last = (await api('GET', `/api/v1/sessions/${sid}/history?since=39`)).history[0];
  assert.ok(Math.abs(last.score - (last.log_likelihood - last.penalty)) < 1e-9, JSON.stringify(last));
  assert.ok(last.held_out_log_likelihood < 0 && last.variational_distance >= 0 && last.variational_distance <= 1);
  const value = (k) => panel.locator(`dd[data-figure="${k}"]`).textContent();
  assert.equal(await value('score'), last.score.toFixed(2));
  assert.equal(await value('log_likelihood'), last.log_likelihood.toFixed(2));
  assert.equal(await value('penalty'), last.penalty.toFixed(2));
  assert.equal(await value('mean_log_likelihood'), (last.log_likelihood / 40).toFixed(4));
  assert.equal(await value('held_out_log_likelihood'), last.held_out_log_likelihood.toFixed(4));
  assert.equal(await value('variational_distance'), last.variational_distance.toFixed(4));
  // Every figure carries its explanation, and the page says why the score falls.
  assert.equal(await panel.locator('.figure[title]').count(), await panel.locator('.figure').count());
  assert.match(await panel.textContent(), /Why the score falls: it is a sum over all experiences seen/);
  // A step that does not measure held-out metrics keeps the last measured ones, and says when.
  await api('POST', `/api/v1/sessions/${sid}/steps`, {});
  await panel.locator('h2', { hasText: 'at step 41; held-out at step 40' }).waitFor();
  assert.equal(await value('held_out_log_likelihood'), last.held_out_log_likelihood.toFixed(4));
});

test('the notation legend', async () => {
  const legend = page.locator('details.notation');
  await legend.locator('summary').click();
  const text = await legend.textContent();
  for (const term of ['Deictic references', '-upright(X)', 'inhandNil()', '<noise>', 'default : --']) {
    assert.ok(text.includes(term), `legend lacks ${term}`);
  }
});

test('each rule\'s coverage, and the experiences it covers', async () => {
  const rules = await api('GET', `/api/v1/sessions/${sid}/rules`);
  assert.equal(rules.covered.length, rules.rules.length);
  const cards = page.locator('.rules article.rule:not(.default)');
  await cards.first().locator('.coverage').waitFor();
  assert.equal(await cards.count(), rules.rules.length);
  for (let i = 0; i < rules.rules.length; ++i) {
    const n = rules.covered[i];
    assert.match(await cards.nth(i).locator('.coverage').textContent(), new RegExp(`^covers ${n} experiences?$`));
  }
  // The first rule's experiences, listed in a dialog; the list agrees with the endpoint.
  const i = rules.covered.findIndex((n) => n > 1);
  const listed = await api('GET', `/api/v1/sessions/${sid}/rules/${i}/experiences?limit=20`);
  assert.ok(listed.total >= 1);
  await cards.nth(i).locator('.coverage').click();
  const dialog = page.locator('dialog.covered-dialog');
  await dialog.locator('h2', { hasText: `Rule #${i + 1} covers ${listed.total} experience` }).waitFor();
  assert.equal(await dialog.locator('ol.covered li').count(), Math.min(20, listed.total));
  const first = listed.experiences[0];
  assert.match(await dialog.locator('ol.covered li').first().textContent(), new RegExp(`^step ${first.index + 1}: ${first.experience.action.symbol}\\(`));
  await dialog.getByRole('button', { name: 'Close' }).click();
});

test('the rule history: what changed at each step, as a diff', async () => {
  const all = await api('GET', `/api/v1/sessions/${sid}/rules/history?limit=1000`);
  assert.ok(all.total >= 2, JSON.stringify(all.total));
  const panel = page.locator('details.history-panel');
  await panel.locator('summary').click();
  const versions = panel.locator('li.version');
  await versions.first().waitFor();
  assert.equal(await versions.count(), Math.min(50, all.total));
  // Newest first; the oldest shown is the first version: every rule in it added.
  const newest = all.versions[all.versions.length - 1];
  assert.equal(await versions.first().getAttribute('data-step'), String(newest.step));
  const oldest = versions.last();
  assert.equal(await oldest.getAttribute('data-step'), String(all.versions[0].step));
  assert.equal(await oldest.locator('li.diff.added').count(), all.versions[0].rule_set.rules.length);
  assert.equal(await oldest.locator('li.diff.removed').count(), 0);
  // Some later version adds or removes a rule, and shows it.
  assert.ok(await panel.locator('li.version li.diff.added, li.version li.diff.removed').count() > all.versions[0].rule_set.rules.length);
});

await run(tests, b, () => [server]);
