// The history of a session's rule set (GET .../rules/history: a version each time its structure
// changed) shown as diffs, and the experiences one rule covers (GET .../rules/{i}/experiences).
import { api, errorText } from './api.js';
import { h, clear } from './dom.js';
import { actionText, contextText, diffRuleSets, literalText } from './rules.js';

function ruleLine(rule, sign) {
  const outcomes = rule.outcomes.map((o) => `${o.probability.toFixed(2)} ${o.changes.length ? o.changes.map(literalText).join(' ') : '<no-change>'}`);
  return h('li', { class: `diff ${sign === '+' ? 'added' : sign === '-' ? 'removed' : 'reweighted'}` },
    h('code', {}, `${sign} ${actionText(rule)} : ${contextText(rule)}`), h('span', { class: 'meta' }, `  ${outcomes.join(' · ')} · noise ${rule.noise.toFixed(2)}`));
}

// The panel: newest version first, each with what changed against the one before.
export function ruleHistoryPanel(sessionId) {
  const list = h('ol', { class: 'rule-history', reversed: true, 'aria-label': 'Rule set versions' });
  const note = h('p', { class: 'meta' });
  const message = h('p', { class: 'error', role: 'alert' });
  const more = h('button', { type: 'button', hidden: true }, 'Older versions');
  const element = h('details', { class: 'history-panel' }, h('summary', {}, 'Rule history'),
    h('p', { class: 'meta' }, 'A version is stored whenever the rule set\'s structure changes (a rule added, removed or altered; probabilities alone do not count). + added, − removed, ~ kept with new probabilities.'),
    note, message, list, more);
  let loadedFrom = null;  // offset of the oldest version shown
  async function load() {
    message.textContent = '';
    try {
      const first = await api.get(`/api/v1/sessions/${sessionId}/rules/history?limit=1`);
      const total = first.total;
      const limit = 50;
      const offset = Math.max(0, total - limit);
      const page = await api.get(`/api/v1/sessions/${sessionId}/rules/history?offset=${Math.max(0, offset - 1)}&limit=${limit + 1}`);
      clear(list);
      let versions = page.versions;
      let before = null;
      if (offset > 0) { before = versions[0].rule_set; versions = versions.slice(1); }
      note.textContent = total ? `${total} version${total === 1 ? '' : 's'}${offset > 0 ? `; the last ${versions.length} shown` : ''}.` : 'No rules learned yet.';
      const items = [];
      versions.forEach((v) => {
        items.push(versionItem(v, before));
        before = v.rule_set;
      });
      list.append(...items.reverse());
      loadedFrom = offset;
      more.hidden = offset === 0;
    } catch (err) {
      message.textContent = errorText(err);
    }
  }
  async function older() {
    if (!loadedFrom) return;
    const limit = 50;
    const offset = Math.max(0, loadedFrom - limit);
    try {
      const page = await api.get(`/api/v1/sessions/${sessionId}/rules/history?offset=${Math.max(0, offset - 1)}&limit=${loadedFrom - offset + (offset > 0 ? 1 : 0)}`);
      let versions = page.versions;
      let before = null;
      if (offset > 0) { before = versions[0].rule_set; versions = versions.slice(1); }
      const items = [];
      versions.forEach((v) => { items.push(versionItem(v, before)); before = v.rule_set; });
      list.append(...items.reverse());
      loadedFrom = offset;
      more.hidden = offset === 0;
    } catch (err) {
      message.textContent = errorText(err);
    }
  }
  more.addEventListener('click', older);
  element.addEventListener('toggle', () => { if (element.open) load(); });
  return { element, refresh: () => (element.open ? load() : Promise.resolve()) };
}

function versionItem(v, before) {
  const d = diffRuleSets(before, v.rule_set);
  const lines = [...d.added.map((r) => ruleLine(r, '+')), ...d.removed.map((r) => ruleLine(r, '-')), ...d.reweighted.map((r) => ruleLine(r, '~'))];
  return h('li', { class: 'version', 'data-step': v.step },
    h('strong', {}, `step ${v.step}`), h('span', { class: 'meta' }, ` · ${v.rule_set.rules.length} rules · +${d.added.length} −${d.removed.length}`),
    h('ul', { class: 'diff-lines' }, lines.length ? lines : h('li', { class: 'meta' }, 'no structural change')));
}

// A dialog listing the experiences rule `index` covers, a page at a time.
export function coveredExperiencesDialog(sessionId) {
  const title = h('h2', {});
  const list = h('ol', { class: 'covered' });
  const message = h('p', { class: 'error', role: 'alert' });
  const prev = h('button', { type: 'button' }, 'Previous');
  const next = h('button', { type: 'button' }, 'Next');
  const close = h('button', { type: 'button' }, 'Close');
  const dialog = h('dialog', { class: 'covered-dialog', 'aria-label': 'Experiences the rule covers' }, title, message, list,
    h('div', { class: 'row' }, prev, next, close));
  const limit = 20;
  let rule = 0, offset = 0;
  async function load() {
    message.textContent = '';
    try {
      const r = await api.get(`/api/v1/sessions/${sessionId}/rules/${rule}/experiences?offset=${offset}&limit=${limit}`);
      title.textContent = `Rule #${rule + 1} covers ${r.total} experience${r.total === 1 ? '' : 's'} (rules of step ${r.step})`;
      clear(list).setAttribute('start', String(offset + 1));
      for (const { index, experience } of r.experiences) {
        const e = experience;
        list.append(h('li', { 'data-index': index },
          h('strong', {}, `step ${index + 1}: ${e.action.symbol}(${e.action.args.join(' ')})`),
          h('span', { class: 'meta' }, ` ${changeText(e)}`)));
      }
      if (!r.experiences.length) list.append(h('li', { class: 'empty' }, 'none'));
      prev.disabled = offset === 0;
      next.disabled = offset + limit >= r.total;
    } catch (err) {
      message.textContent = errorText(err);
    }
  }
  prev.addEventListener('click', () => { offset = Math.max(0, offset - limit); load(); });
  next.addEventListener('click', () => { offset += limit; load(); });
  close.addEventListener('click', () => dialog.close());
  return {
    element: dialog,
    show(index) {
      rule = index;
      offset = 0;
      if (!dialog.open) dialog.showModal();
      return load();
    },
  };
}

// What changed in an experience: atoms added (+) and removed (−) from pre to post.
function changeText(e) {
  const key = (a) => `${a.symbol}(${a.args.join(' ')})`;
  const pre = new Set((e.pre.atoms || []).map(key));
  const post = new Set((e.post.atoms || []).map(key));
  const plus = [...post].filter((a) => !pre.has(a)).map((a) => `+${a}`);
  const minus = [...pre].filter((a) => !post.has(a)).map((a) => `−${a}`);
  const all = [...plus, ...minus];
  return all.length ? `→ ${all.join(' ')}` : '→ no change';
}

