// The session's figures of the last step, each explained where it appears: the score apart as
// log-likelihood and penalty, the log-likelihood per experience, and the held-out metrics
// (measured every few steps on the session's held-out set; server/session.h).
import { h, fmt } from './dom.js';

// The server measures held-out metrics every this many steps (Session::kHeldOutEvery).
export const HELD_OUT_EVERY = 10;

const FIGURES = [
  ['score', 'Score', (r) => fmt(r.score), 'log-likelihood − penalty: what the learner maximises (Pasula et al. 2007, §5.1).'],
  ['log_likelihood', 'Log-likelihood', (r) => fmt(r.log_likelihood),
    'Σ over the experiences seen of log P(what happened | the rules). Each experience adds a negative term, so this sum (and the score) falls as experiences accumulate, even while the rules improve.'],
  ['penalty', 'Penalty', (r) => fmt(r.penalty), 'α × the number of literals in the rules: the price of complex rules.'],
  ['mean_log_likelihood', 'Log-likelihood / experience', (r) => fmt(r.mean_log_likelihood, 4),
    'The log-likelihood divided by the experiences seen: comparable across steps. 0 means every experience was predicted with certainty.'],
  ['held_out_log_likelihood', 'Held-out log-likelihood', (r) => fmt(r.held_out_log_likelihood, 4),
    `Mean log-likelihood per experience of held-out experiences (separate trajectories sampled once with the session's seed, never learned from), measured every ${HELD_OUT_EVERY} steps. Higher is better.`],
  ['variational_distance', 'Distance to the true rules', (r) => fmt(r.variational_distance, 4),
    `Rules worlds only: mean over the held-out (state, action) pairs of ½ Σ |P − Q| between the true next-state distribution and the rules' prediction; 0 is perfect, 1 disjoint. Every ${HELD_OUT_EVERY} steps.`],
  ['experiences', 'Experiences seen / stored', (r) => `${r.experiences_seen} / ${r.experiences_stored}`,
    'Seen: every step. Stored: after reduction, duplicates merged into one weighted experience.'],
  ['rules', 'Rules', (r) => String(r.rules), 'Rules learned, the default rule not counted.'],
];

export function numbersPanel() {
  const values = {};
  const measuredAt = h('span', { class: 'meta' });
  const list = h('dl', { class: 'numbers' }, FIGURES.map(([key, label, , help]) => {
    values[key] = h('dd', { 'data-figure': key }, '–');
    return h('div', { class: 'figure', title: help }, h('dt', {}, label, h('span', { class: 'help', 'aria-hidden': 'true' }, ' ⓘ')), values[key],
      h('dd', { class: 'explain' }, help));
  }));
  const element = h('section', { class: 'numbers-panel', 'aria-label': 'Figures of the last step' },
    h('h2', {}, 'Figures ', measuredAt), list,
    h('p', { class: 'meta' }, 'Why the score falls: it is a sum over all experiences seen, each contributing log P ≤ 0. ',
      'Judge learning by the log-likelihood per experience, the held-out log-likelihood and (rules worlds) the distance to the true rules.'));
  let lastHeldOut = null;
  let hasWorld = true;  // uploaded data has no world to sample a held-out set from
  return {
    element,
    setHasWorld(on) { hasWorld = on; },
    // The figures of `record` (the last step); the held-out ones from the last step that measured them.
    update(record, history = null) {
      if (!record) return;
      if (record.held_out_log_likelihood !== undefined) lastHeldOut = record;
      else if (history && (!lastHeldOut || lastHeldOut.step > record.step)) {
        lastHeldOut = null;
        for (let i = history.length - 1; i >= 0; --i) {
          if (history[i].held_out_log_likelihood !== undefined) { lastHeldOut = history[i]; break; }
        }
      }
      for (const [key, , show] of FIGURES) {
        const heldOut = key === 'held_out_log_likelihood' || key === 'variational_distance';
        const source = heldOut ? lastHeldOut : record;
        values[key].textContent = source ? show(source) : '–';
      }
      const heldOut = !hasWorld ? '; no held-out metrics (uploaded data has no world)'
        : lastHeldOut ? `; held-out at step ${lastHeldOut.step}` : `; held-out from step ${HELD_OUT_EVERY}`;
      measuredAt.textContent = `at step ${record.step}${heldOut}`;
    },
  };
}
