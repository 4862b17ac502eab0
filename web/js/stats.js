// The comparison of an experiment's settings as the page shows it (the server computes the
// paired intervals: engine/experiment/comparison.h): which metrics there are, how each reads,
// and the verdict on one paired difference.

export const METRICS = {
  held_out_log_likelihood: {
    label: 'held-out log-likelihood',
    help: 'Mean log-likelihood per experience of held-out experiences (separate trajectories the learner never saw), at the last step. Higher is better; it does not grow with the data, so steps and settings compare directly.',
  },
  variational_distance: {
    label: 'variational distance to the true rules',
    help: 'Rules worlds only: mean over held-out (state, action) pairs of ½ Σ |P − Q| between the true next-state distribution and the learned one, at the last step. 0 is perfect, 1 is disjoint. Lower is better.',
  },
  score: {
    label: 'training score',
    help: 'The learner\'s objective at the last step: log-likelihood of the experiences seen minus α × the rules\' size. A sum over the experiences, so it falls as they accumulate; compare settings at the same step only.',
  },
  seconds: {
    label: 'learning time per step',
    help: 'Mean seconds of learning per step over the run. Lower is better.',
  },
};

// Metrics present in a summary's comparison, in the order the page offers them.
export function availableMetrics(summary) {
  const c = summary?.comparison || {};
  return Object.keys(METRICS).filter((m) => c[m]);
}

// The default metric: what judges rules best where measured (held-out), else the score.
export function defaultMetric(summary) {
  return availableMetrics(summary)[0] || null;
}

// 'better', 'worse' or 'unclear' for a paired difference {mean, low, high} of a metric where
// higher (or lower) is better: clear only when the 95 % interval excludes 0.
export function verdict(d, higherIsBetter) {
  if (!d || d.low === undefined || d.high === undefined) return 'unclear';
  if (d.low > 0) return higherIsBetter ? 'better' : 'worse';
  if (d.high < 0) return higherIsBetter ? 'worse' : 'better';
  return 'unclear';
}
