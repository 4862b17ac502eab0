// A rule set written as the thesis writes it: the action and its context, then each outcome
// with its probability (as a bar), the noise outcome last.
import { h } from './dom.js';

function term(t) {
  return typeof t === 'string' ? t : String(t);
}

export function literalText(l) {
  const args = `(${l.args.map(term).join(' ')})`;
  const name = `${l.relation === 'false' ? '-' : ''}${l.symbol}${args}`;
  switch (l.relation) {
    case 'true':
    case 'false': return name;
    case '=?': return `${name}=?`;
    default: return `${name}${l.relation}${l.value}`;
  }
}

function outcomeRow(probability, text, kind) {
  const pct = Math.max(0, Math.min(100, probability * 100));
  return h('li', { class: `outcome ${kind}` },
    h('span', { class: 'prob' }, probability.toFixed(3)),
    h('span', { class: 'bar', role: 'img', 'aria-label': `probability ${probability.toFixed(3)}` },
      h('span', { style: `width:${pct}%` })),
    h('span', { class: 'changes' }, text));
}

export function ruleCard(rule, index, changed) {
  const action = `${rule.action.symbol}(${rule.action.args.map(term).join(' ')})`;
  const context = rule.context.length ? rule.context.map(literalText).join(' ') : '--';
  const outcomes = rule.outcomes.map((o) =>
    outcomeRow(o.probability, o.changes.length ? o.changes.map(literalText).join(' ') : '<no-change>', 'normal'));
  outcomes.push(outcomeRow(rule.noise, '<noise>', 'noise'));
  return h('article', { class: `rule${changed ? ' changed' : ''}`, 'data-rule': index, tabindex: '0',
                        'aria-label': `rule ${index + 1}${changed ? ', changed in the last step' : ''}` },
    h('header', {}, h('span', { class: 'index' }, `#${index + 1}`), h('code', { class: 'action' }, action),
      h('span', { class: 'colon' }, ':'), h('code', { class: 'context' }, context)),
    h('ul', { class: 'outcomes' }, outcomes));
}

export function defaultCard(def) {
  return h('article', { class: 'rule default', 'data-rule': 'default' },
    h('header', {}, h('code', { class: 'action' }, 'default'), h('span', { class: 'colon' }, ':'),
      h('code', { class: 'context' }, '--')),
    h('ul', { class: 'outcomes' }, outcomeRow(def.no_change, '<no-change>', 'normal'),
      outcomeRow(def.noise, '<noise>', 'noise')));
}
