// Paired comparison of an experiment's settings (issue 15): every setting learns on the same
// trajectories in each run (experiment.h), so the difference between two settings is measured
// per run, and the runs' differences d_1..d_n give the mean difference with a 95 % interval
// mean ± t(0.975, n − 1) · sd / √n (the paired t interval). Pairing removes what the runs'
// trajectories contribute to both settings alike, which is what makes the ±sd bands of the
// settings overlap completely while their differences may still be clear.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/experiment/experiment.h"

namespace rulelab {

// The figures compared, each per run at the experiment's last step, except "seconds" (the
// mean learning time per step over the whole run). Higher is better for score and the
// held-out log-likelihood; lower for variational distance and seconds.
enum class ComparedMetric { kScore, kHeldOutLogLikelihood, kVariationalDistance, kSeconds };
inline constexpr ComparedMetric kComparedMetrics[] = {ComparedMetric::kScore, ComparedMetric::kHeldOutLogLikelihood,
                                                     ComparedMetric::kVariationalDistance, ComparedMetric::kSeconds};
const char* ComparedMetricName(ComparedMetric m);  // "score", "held_out_log_likelihood", ...
bool HigherIsBetter(ComparedMetric m);

struct PairedDifference {
  int setting = 0;        // index into the spec's settings
  int baseline = 0;
  int runs = 0;           // runs measured for both
  double mean = 0;        // mean of (setting − baseline) over those runs
  double sd = 0;          // their standard deviation
  // The 95 % interval of the mean difference; none with fewer than two runs.
  std::optional<double> low, high;
};

// The two-sided 95 % quantile of Student's t with `df` ≥ 1 degrees of freedom (t_{0.975, df}):
// exact to the table's 3 decimals up to 30, a Cornish–Fisher expansion above.
double StudentT975(int df);

// Per run, the metric of each setting (runs[setting][run]); none where the run did not measure
// it (a held-out metric not asked for, a run a cancel cut short).
std::vector<std::vector<std::optional<double>>> PerRunMetric(const ExperimentResult& r, ComparedMetric m);

// The paired difference of `setting` against `baseline` over the runs that measured both.
PairedDifference Paired(const std::vector<std::vector<std::optional<double>>>& per_run, int setting, int baseline);

// The best setting by the metric's mean over the runs every setting measured; none when no run
// measured it.
std::optional<int> BestSetting(const std::vector<std::vector<std::optional<double>>>& per_run, ComparedMetric m);

}  // namespace rulelab
