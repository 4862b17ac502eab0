// The paired comparison of settings (engine/experiment/comparison.h): Student's t quantile,
// paired intervals over runs, the best setting, and per-run metrics of an experiment's records
// (a run a cancel cut short measures nothing; complete runs are those with every last step).
#include "engine/experiment/comparison.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rulelab {
namespace {

TEST(Comparison, StudentTQuantile) {
  EXPECT_DOUBLE_EQ(StudentT975(1), 12.706);
  EXPECT_DOUBLE_EQ(StudentT975(3), 3.182);
  EXPECT_DOUBLE_EQ(StudentT975(30), 2.042);
  // Above the table: continuous with it, decreasing towards the normal quantile 1.96.
  EXPECT_NEAR(StudentT975(31), 2.040, 0.001);
  EXPECT_NEAR(StudentT975(60), 2.000, 0.001);
  EXPECT_NEAR(StudentT975(120), 1.980, 0.001);
  EXPECT_LT(StudentT975(1000), StudentT975(120));
  EXPECT_GT(StudentT975(1000), 1.96);
  EXPECT_TRUE(std::isnan(StudentT975(0)));
}

TEST(Comparison, PairedIntervalOverRuns) {
  // Setting 1 is setting 0 plus 1, 2, 3 (runs differ by a lot, the pairs by little).
  const std::vector<std::vector<std::optional<double>>> per_run = {{10.0, 100.0, 1000.0}, {11.0, 102.0, 1003.0}};
  const PairedDifference d = Paired(per_run, 1, 0);
  EXPECT_EQ(d.runs, 3);
  EXPECT_DOUBLE_EQ(d.mean, 2.0);
  EXPECT_DOUBLE_EQ(d.sd, 1.0);
  ASSERT_TRUE(d.low && d.high);
  EXPECT_NEAR(*d.low, 2.0 - 4.303 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(*d.high, 2.0 + 4.303 / std::sqrt(3.0), 1e-12);
  // Against itself: zero, with a zero-width interval.
  const PairedDifference self = Paired(per_run, 0, 0);
  EXPECT_EQ(self.mean, 0.0);
  EXPECT_EQ(*self.low, 0.0);
  EXPECT_EQ(*self.high, 0.0);
}

TEST(Comparison, PairsOnlyRunsBothMeasured) {
  const std::vector<std::vector<std::optional<double>>> per_run = {{1.0, 2.0, std::nullopt}, {2.0, std::nullopt, 5.0}};
  const PairedDifference d = Paired(per_run, 1, 0);
  EXPECT_EQ(d.runs, 1);
  EXPECT_DOUBLE_EQ(d.mean, 1.0);
  EXPECT_FALSE(d.low.has_value());  // no interval from one run
  const std::vector<std::vector<std::optional<double>>> none = {{std::nullopt}, {std::nullopt}};
  EXPECT_EQ(Paired(none, 1, 0).runs, 0);
  EXPECT_FALSE(BestSetting(none, ComparedMetric::kScore).has_value());
}

TEST(Comparison, BestSettingFollowsTheMetricsDirection) {
  const std::vector<std::vector<std::optional<double>>> per_run = {{1.0, 2.0}, {3.0, 4.0}, {0.5, 9.0}};
  // Means over the runs all measured: 1.5, 3.5, 4.75.
  EXPECT_EQ(*BestSetting(per_run, ComparedMetric::kScore), 2);
  EXPECT_EQ(*BestSetting(per_run, ComparedMetric::kHeldOutLogLikelihood), 2);
  EXPECT_EQ(*BestSetting(per_run, ComparedMetric::kVariationalDistance), 0);
  EXPECT_EQ(*BestSetting(per_run, ComparedMetric::kSeconds), 0);
  // A run one setting lacks is left out for all: then setting 1 (3.0) beats 2 (0.5).
  const std::vector<std::vector<std::optional<double>>> gap = {{1.0, std::nullopt}, {3.0, 4.0}, {0.5, 9.0}};
  EXPECT_EQ(*BestSetting(gap, ComparedMetric::kScore), 1);
}

TEST(Comparison, PerRunMetricOfRecords) {
  ExperimentResult r;
  r.spec.settings = {"batch", "incremental"};
  r.spec.runs = 2;
  r.spec.steps = 2;
  auto add = [&](int setting, int run, int step, double score, double seconds, std::optional<double> ll) {
    StepRecord s;
    s.setting = setting;
    s.run = run;
    s.step = step;
    s.score = score;
    s.seconds = seconds;
    s.held_out_log_likelihood = ll;
    r.records.push_back(s);
  };
  add(0, 0, 1, -1, 0.1, std::nullopt);
  add(0, 0, 2, -2, 0.3, -0.5);
  add(0, 1, 1, -1, 0.1, std::nullopt);
  add(0, 1, 2, -3, 0.1, -0.7);
  add(1, 0, 1, -1, 0.2, std::nullopt);
  add(1, 0, 2, -4, 0.2, -0.6);
  add(1, 1, 1, -1, 0.2, std::nullopt);  // run 1 of setting 1 cut short by a cancel
  const auto score = PerRunMetric(r, ComparedMetric::kScore);
  EXPECT_EQ(score[0][0], -2.0);
  EXPECT_EQ(score[0][1], -3.0);
  EXPECT_EQ(score[1][0], -4.0);
  EXPECT_FALSE(score[1][1].has_value());
  const auto seconds = PerRunMetric(r, ComparedMetric::kSeconds);
  EXPECT_DOUBLE_EQ(*seconds[0][0], 0.2);  // (0.1 + 0.3) / 2 steps
  const auto ll = PerRunMetric(r, ComparedMetric::kHeldOutLogLikelihood);
  EXPECT_EQ(ll[1][0], -0.6);
  EXPECT_FALSE(PerRunMetric(r, ComparedMetric::kVariationalDistance)[0][0].has_value());
  EXPECT_EQ(r.CompleteRuns(), std::vector<int>{0});
  EXPECT_EQ(Paired(score, 1, 0).runs, 1);
}

}  // namespace
}  // namespace rulelab
