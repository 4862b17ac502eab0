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

// `extra.covered`: the experiences seen the rule covers (shown, and a button when
// `extra.onShowCovered` is given, which lists them).
export function ruleCard(rule, index, changed, extra = {}) {
  const action = actionText(rule);
  const context = contextText(rule);
  const outcomes = rule.outcomes.map((o) =>
    outcomeRow(o.probability, o.changes.length ? o.changes.map(literalText).join(' ') : '<no-change>', 'normal'));
  outcomes.push(outcomeRow(rule.noise, '<noise>', 'noise'));
  let coverage = null;
  if (extra.covered !== undefined) {
    const text = `covers ${fmtCount(extra.covered)} experience${extra.covered === 1 ? '' : 's'}`;
    coverage = extra.onShowCovered
      ? h('button', { type: 'button', class: 'coverage link', title: 'Experiences seen whose state and action this rule\'s action and context match (duplicates counted). Click to list them.',
        onclick: () => extra.onShowCovered(index) }, text)
      : h('span', { class: 'coverage', title: 'Experiences seen whose state and action the rule matches' }, text);
  }
  return h('article', { class: `rule${changed ? ' changed' : ''}`, 'data-rule': index, tabindex: '0',
                        'aria-label': `rule ${index + 1}${changed ? ', changed in the last step' : ''}` },
    h('header', {}, h('span', { class: 'index' }, `#${index + 1}`), h('code', { class: 'action' }, action),
      h('span', { class: 'colon' }, ':'), h('code', { class: 'context' }, context), coverage),
    h('ul', { class: 'outcomes' }, outcomes));
}

function fmtCount(x) {
  return Number.isInteger(x) ? String(x) : x.toFixed(1);
}

export function actionText(rule) {
  return `${rule.action.symbol}(${rule.action.args.map(term).join(' ')})`;
}

export function contextText(rule) {
  return rule.context.length ? rule.context.map(literalText).join(' ') : '--';
}

// A rule's structure (action, context, outcomes' changes; probabilities aside): two rules with
// the same key are the same rule, as the learner's "changed" means it (learner.h).
export function ruleKey(rule) {
  const outcomes = rule.outcomes.map((o) => o.changes.map(literalText).join(' ')).sort();
  return `${actionText(rule)} : ${contextText(rule)} → ${outcomes.join(' | ')}`;
}

// The rules of `after` not in `before` (added) and of `before` not in `after` (removed), by
// structure; rules in both whose probabilities moved by more than 0.005 are "reweighted".
export function diffRuleSets(before, after) {
  const old = new Map((before?.rules || []).map((r) => [ruleKey(r), r]));
  const now = new Map((after?.rules || []).map((r) => [ruleKey(r), r]));
  const added = [...now.keys()].filter((k) => !old.has(k)).map((k) => now.get(k));
  const removed = [...old.keys()].filter((k) => !now.has(k)).map((k) => old.get(k));
  const reweighted = [...now.keys()].filter((k) => old.has(k)).filter((k) => {
    const a = old.get(k), b = now.get(k);
    return Math.abs(a.noise - b.noise) > 0.005 || a.outcomes.some((o, i) => Math.abs(o.probability - (b.outcomes[i]?.probability ?? 0)) > 0.005);
  }).map((k) => now.get(k));
  return { added, removed, reweighted };
}

// The notation of the rules, as the thesis writes them.
export function notationLegend() {
  const item = (code, text) => h('div', { class: 'legend-item' }, h('dt', {}, h('code', {}, code)), h('dd', {}, text));
  return h('details', { class: 'notation' }, h('summary', {}, 'How to read a rule'),
    h('dl', {},
      item('puton(X) : table(X) inhand(Y)', 'A rule: the action with its argument X, then its context, the literals that must hold before the action. The rule covers an experience when the action matches and the context holds for exactly one binding.'),
      item('X', 'The action\'s argument: the object the action names (here, what is put on or grabbed).'),
      item('Y, Z', 'Deictic references: objects the rule picks out by the context alone, e.g. Y in inhand(Y) is "the block in the hand". They must be unique, and differ from the action\'s arguments.'),
      item('-upright(X)', 'A leading minus negates: upright(X) is false. In an outcome, -on(Y X) means on(Y X) stops holding.'),
      item('inhandNil()', 'A predicate of no arguments: here, "the hand is empty".'),
      item('size(X)<2, height(X)=?', 'Function values: a comparison with a constant, or "=?" for a value the outcome changes.'),
      item('0.900  on(Y X) -inhand(Y)', 'An outcome: with this probability, these changes happen together; <no-change> changes nothing.'),
      item('<noise>', 'The noise outcome: with this probability, something the rule does not model happens (any change; it explains anything at a tiny likelihood p_min).'),
      item('default : --', 'The default rule: takes the experiences no rule (or more than one rule) covers; it predicts no change or noise.'),
      item('--', 'An empty context: the rule applies whenever the action does.')));
}

export function defaultCard(def) {
  return h('article', { class: 'rule default', 'data-rule': 'default' },
    h('header', {}, h('code', { class: 'action' }, 'default'), h('span', { class: 'colon' }, ':'),
      h('code', { class: 'context' }, '--')),
    h('ul', { class: 'outcomes' }, outcomeRow(def.no_change, '<no-change>', 'normal'),
      outcomeRow(def.noise, '<noise>', 'noise')));
}
