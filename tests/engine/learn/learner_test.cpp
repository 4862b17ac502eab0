// The learner as a whole: quality against libPRADA on its own data, recovery of a known
// model, determinism, and robustness on degenerate input.
#include "engine/learn/learner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/logic/prediction.h"
#include "engine/world/rules_world.h"
#include "test_support.h"

namespace rulelab::learn {
namespace {

using testing::DataPath;

struct Data {
  Vocabulary v;
  std::vector<Experience> experiences;
};

Data Load(const std::string& symbols, const std::string& data) {
  Data d;
  auto v = prada::ReadSymbols(DataPath(symbols));
  EXPECT_TRUE(v.ok());
  d.v = std::move(v).value();
  auto f = prada::ReadExperiences(d.v, DataPath(data));
  EXPECT_TRUE(f.ok());
  d.experiences = f.value().experiences;
  return d;
}

double Learn(const Data& d, double p_min, double p_min_default, uint64_t seed, std::string* rules_text = nullptr) {
  LearnerParameters p;
  p.score.p_min = p_min;
  p.score.p_min_default = p_min_default;
  p.seed = seed;
  Learner learner(d.v, p);
  EXPECT_TRUE(learner.Fit(d.experiences).ok());
  if (rules_text) *rules_text = prada::WriteRules(d.v, learner.rules());
  return learner.score();
}

double MedianOverSeeds(const Data& d, double p_min, double p_min_default) {
  std::vector<double> scores;
  for (uint64_t seed = 1; seed <= 10; ++seed) scores.push_back(Learn(d, p_min, p_min_default, seed));
  std::sort(scores.begin(), scores.end());
  return (scores[4] + scores[5]) / 2;
}

// libPRADA's best score over seeds 1-10 on the desktop data (data/libprada/README.md).
TEST(Learner, DesktopMedianBeatsLibpradasBestOverTheSameSeeds) {
  const Data d = Load("desktop/symbols.dat", "desktop/data.dat");
  EXPECT_GE(MedianOverSeeds(d, 1e-10, 1e-11), -59.680741);
  EXPECT_GE(MedianOverSeeds(d, 1e-8, 1e-9), -50.470400);
}

TEST(Learner, ScaleBeatsLibprada) {
  const Data d = Load("scale/scaleSymbols.dat", "scale/scaleSamples.dat");
  EXPECT_GE(Learn(d, 1e-8, 1e-9, 12345), -485.36656704247264);
}

TEST(Learner, SameDataParametersAndSeedGiveIdenticalRules) {
  const Data d = Load("scale/scaleSymbols.dat", "scale/scaleSamples.dat");
  std::string a, b;
  const double sa = Learn(d, 1e-8, 1e-9, 3, &a);
  const double sb = Learn(d, 1e-8, 1e-9, 3, &b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(sa, sb);  // bit for bit
}

TEST(Learner, StatisticsAccountForEveryStep) {
  const Data d = Load("desktop/symbols.dat", "desktop/data.dat");
  Learner learner(d.v, LearnerParameters{});
  ASSERT_OK_AND_ASSIGN(const LearnReport report, learner.Fit(d.experiences));
  const LearnStatistics& s = report.statistics;
  long long applied = 0, accepted = 0;
  for (const auto& o : s.search.operators) {
    applied += o.applied;
    accepted += o.accepted;
  }
  EXPECT_EQ(applied, s.search.steps);
  EXPECT_EQ(accepted, s.search.accepted);
  EXPECT_FALSE(s.search.hit_step_cap);
  EXPECT_GT(s.phases.rules_evaluated, 0);
  EXPECT_GT(s.phases.cache_hits, 0);
  EXPECT_NEAR(s.search.final_score, learner.score(), 1e-9);
}

TEST(Learner, StepCapStopsTheSearch) {
  const Data d = Load("desktop/symbols.dat", "desktop/data.dat");
  LearnerParameters p;
  p.search.max_steps = 3;
  p.multistart.starts = 1;
  p.search.max_tier = 1;  // no polish: one search
  Learner learner(d.v, p);
  ASSERT_OK_AND_ASSIGN(const LearnReport report, learner.Fit(d.experiences));
  EXPECT_LE(report.statistics.search.steps, 3);
  // The cap is per search: every start, the polish too (and each stage of the curriculum
  // start, left out here).
  p.multistart.starts = 4;
  p.multistart.curriculum = false;
  p.search.max_tier = 2;
  Learner several(d.v, p);
  ASSERT_OK_AND_ASSIGN(const LearnReport report4, several.Fit(d.experiences));
  EXPECT_EQ(report4.statistics.search.starts, 4);
  EXPECT_LE(report4.statistics.search.steps, 3 * (4 + 1));
}

TEST(Learner, EmptyDataLearnsOnlyTheDefaultRule) {
  const Data d = Load("desktop/symbols.dat", "desktop/data.dat");
  Learner learner(d.v, LearnerParameters{});
  ASSERT_OK(learner.Fit({}));
  EXPECT_TRUE(learner.rules().rules.empty());
  EXPECT_EQ(learner.score(), 0.0);
}

TEST(Learner, SingleExperienceGetsARuleThatExplainsIt) {
  const Data d = Load("desktop/symbols.dat", "desktop/data.dat");
  Learner learner(d.v, LearnerParameters{});
  ASSERT_OK(learner.Fit({d.experiences[0]}));
  ASSERT_EQ(learner.rules().rules.size(), 1u);
  EXPECT_GT(learner.score(), std::log(1e-11));  // better than the default rule's noise
}

TEST(Learner, ExperiencesWithoutChangeAreModelled) {
  Data d = Load("desktop/symbols.dat", "desktop/data.dat");
  std::vector<Experience> still;
  for (int i = 0; i < 5; ++i) {
    Experience e = d.experiences[static_cast<size_t>(i)];
    e.post = e.pre;
    still.push_back(e);
  }
  Learner learner(d.v, LearnerParameters{});
  ASSERT_OK(learner.Fit(still));
  // No change is explained by a rule's no-change outcome, not left to the default rule.
  ASSERT_FALSE(learner.rules().rules.empty());
  EXPECT_GT(learner.score(), 5 * std::log(0.95 * 100 * 1e-11));
}

TEST(Learner, ActionsNeverSeenGetNoRules) {
  const Data d = Load("desktop/symbols.dat", "desktop/data.dat");
  std::vector<Experience> grabs;
  for (const auto& e : d.experiences) {
    if (d.v.at(e.action.symbol).name == "grab") grabs.push_back(e);
  }
  Learner learner(d.v, LearnerParameters{});
  ASSERT_OK(learner.Fit(grabs));
  for (const Rule& r : learner.rules().rules) EXPECT_EQ(d.v.at(r.action.symbol).name, "grab");
}

// The slippery gripper (data/worlds/slippery): 500 experiences in episodes of 50 actions;
// the learned model's predictions must be within 0.03 of the truth on held-out pairs.
TEST(Learner, RecoversAKnownModel) {
  const std::string dir = std::string(RULELAB_SOURCE_DIR) + "/data/worlds/slippery/";
  ASSERT_OK_AND_ASSIGN(RulesWorldDescription truth,
                       LoadRulesWorld(dir + "symbols.dat", dir + "rules.dat", dir + "state.dat"));
  auto sample = [&](int steps, uint64_t seed) {
    RulesWorld world(truth);
    Rng rng(seed);
    std::vector<Experience> out;
    for (int t = 0; t < steps; ++t) {
      if (t % 50 == 0) world.Reset();
      auto e = world.Step(world.RandomAction(rng), rng);
      EXPECT_TRUE(e.ok());
      out.push_back(e.value());
    }
    return out;
  };
  const auto train = sample(500, 1);
  const auto test = sample(2000, 100);
  Learner learner(*truth.vocabulary, LearnerParameters{});
  ASSERT_OK(learner.Fit(train));
  ASSERT_OK_AND_ASSIGN(double vd, MeanVariationalDistance(*truth.vocabulary, truth.rules, learner.rules(), test));
  EXPECT_LE(vd, 0.03);
}

}  // namespace
}  // namespace rulelab::learn

namespace rulelab::learn {
namespace {

// The report splits the score into log-likelihood and penalty, as the reference scorer does,
// and counts per rule the experiences it covers (score.h; issue 15).
TEST(Learner, ReportSplitsTheScoreAndCountsCoverage) {
  const Data d = Load("desktop/symbols.dat", "desktop/data.dat");
  Learner learner(d.v, LearnerParameters{});
  ASSERT_TRUE(learner.Fit(d.experiences).ok());
  const LearnReport& r = learner.report();
  auto prepared = PrepareAll(d.v, d.experiences);
  ASSERT_TRUE(prepared.ok());
  const RuleSetScore reference = ScoreRuleSet(r.rules, prepared.value(), LearnerParameters{}.score);
  EXPECT_NEAR(r.log_likelihood, reference.log_likelihood, 1e-6);
  EXPECT_NEAR(r.penalty, reference.penalty, 1e-12);
  EXPECT_DOUBLE_EQ(r.score, r.log_likelihood - r.penalty);
  ASSERT_EQ(r.covered.size(), r.rules.rules.size());
  ASSERT_GE(r.covered.size(), 2u);
  // A batch fit's rules are disjoint: each covers what it takes in the reference.
  for (size_t i = 0; i < r.covered.size(); ++i) EXPECT_EQ(r.covered[i], reference.covered_count[i]) << i;
}

TEST(Learner, IncrementalReportCountsDuplicatesInCoverage) {
  const Data d = Load("desktop/symbols.dat", "desktop/data.dat");
  LearnerParameters p;
  p.mode = LearningMode::kIncremental;
  p.reduction = Reduction::kExact;
  Learner learner(d.v, p);
  // Every experience twice: the store keeps one of each, weighted 2.
  for (int round = 0; round < 2; ++round) {
    for (const Experience& e : d.experiences) ASSERT_TRUE(learner.Update(e).ok());
  }
  const LearnReport& r = learner.report();
  EXPECT_EQ(r.experiences_seen, 2 * d.experiences.size());
  EXPECT_DOUBLE_EQ(r.score, r.log_likelihood - r.penalty);
  double covered = 0;
  for (double c : r.covered) {
    EXPECT_EQ(std::fmod(c, 2.0), 0.0);  // duplicates counted with their weight
    covered += c;
  }
  EXPECT_GT(covered, 0);
}

}  // namespace
}  // namespace rulelab::learn
