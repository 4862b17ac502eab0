// Held-out metrics (metrics.h) against independent computations: the held-out log-likelihood
// equals EvaluateHeldOut's (prediction.h), the variational distance is 0 to itself and is
// checked by hand on small cases, and a learned model comes close to the truth.
#include "engine/learn/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/learn/learner.h"
#include "engine/world/held_out.h"
#include "engine/world/rules_world.h"
#include "test_support.h"

namespace rulelab::learn {
namespace {

class MetricsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string dir = std::string(RULELAB_SOURCE_DIR) + "/data/worlds/slippery/";
    auto d = LoadRulesWorld(dir + "symbols.dat", dir + "rules.dat", dir + "state.dat");
    ASSERT_TRUE(d.ok()) << d.error().message();
    world_ = std::move(d).value();
  }
  MakeWorldFunction Maker() const {
    return [this]() -> Result<std::unique_ptr<World>> { return std::unique_ptr<World>(std::make_unique<RulesWorld>(world_)); };
  }
  TrueDistribution Truth() {
    truth_world_ = std::make_unique<RulesWorld>(world_);
    return [this](const State& pre, const GroundAtom& a) { return truth_world_->Distribution(pre, a); };
  }
  RuleSet Learn(int experiences, uint64_t seed) {
    RulesWorld w(world_);
    Rng rng(seed);
    std::vector<Experience> train;
    for (int t = 0; t < experiences; ++t) {
      if (t % 50 == 0) w.Reset();
      train.push_back(w.Step(w.RandomAction(rng), rng).value());
    }
    Learner learner(*world_.vocabulary, LearnerParameters{});
    EXPECT_TRUE(learner.Fit(train).ok());
    return learner.rules();
  }
  RulesWorldDescription world_;
  std::unique_ptr<RulesWorld> truth_world_;
};

TEST_F(MetricsTest, HeldOutLogLikelihoodEqualsTheReferenceComputation) {
  ASSERT_OK_AND_ASSIGN(std::vector<Experience> held, SampleHeldOut(Maker(), 4, 50, 3));
  const RuleSet learned = Learn(300, 1);
  const ScoreParameters score;
  ASSERT_OK_AND_ASSIGN(HeldOutMetrics m, HeldOutMetrics::Make(*world_.vocabulary, held, nullptr, score));
  ASSERT_OK_AND_ASSIGN(HeldOutEvaluation reference, EvaluateHeldOut(*world_.vocabulary, learned, held, score));
  const LearningMetrics got = m.Evaluate(learned);
  EXPECT_EQ(got.experiences, 200u);
  EXPECT_NEAR(got.held_out_log_likelihood, reference.mean_log_likelihood, 1e-12);
  EXPECT_FALSE(got.variational_distance.has_value());  // no truth given
}

TEST_F(MetricsTest, VariationalDistanceByHand) {
  const Vocabulary& v = *world_.vocabulary;
  const State a = testing::MustParseState(v, "table(10) block(11) on(11 10)");
  const State b = testing::MustParseState(v, "table(10) block(11) inhand(11)");
  const State c = testing::MustParseState(v, "table(10) block(11)");
  Prediction truth;
  truth.successors = {{a, 0.5}, {b, 0.3}, {c, 0.2}};
  EXPECT_DOUBLE_EQ(VariationalDistanceToTruth(truth, truth), 0.0);
  Prediction q;
  q.successors = {{a, 0.6}, {b, 0.3}};
  q.noise = 0.1;  // "some other state": matched against the 0.2 of c
  EXPECT_NEAR(VariationalDistanceToTruth(truth, q), 0.5 * (0.1 + 0.0 + 0.1), 1e-15);
  Prediction disjoint;
  disjoint.successors = {{c, 1.0}};
  Prediction only_a;
  only_a.successors = {{a, 1.0}};
  EXPECT_NEAR(VariationalDistanceToTruth(only_a, disjoint), 1.0, 1e-15);
}

TEST_F(MetricsTest, ALearnedModelComesCloseToTheTruthAndBeatsTheDefaultRule) {
  ASSERT_OK_AND_ASSIGN(std::vector<Experience> held, SampleHeldOut(Maker(), 20, 50, 7));
  ASSERT_OK_AND_ASSIGN(HeldOutMetrics m, HeldOutMetrics::Make(*world_.vocabulary, held, Truth(), ScoreParameters{}));
  const LearningMetrics learned = m.Evaluate(Learn(500, 1));
  const LearningMetrics nothing = m.Evaluate(RuleSet{});
  ASSERT_TRUE(learned.variational_distance && nothing.variational_distance);
  EXPECT_LT(*learned.variational_distance, 0.03);
  EXPECT_GT(*nothing.variational_distance, 0.2);
  EXPECT_GT(learned.held_out_log_likelihood, nothing.held_out_log_likelihood);
  // The world's own rules predict its noise only as a bin: close, but not 0.
  const LearningMetrics rules = m.Evaluate(world_.rules);
  EXPECT_LT(*rules.variational_distance, 0.03);
}

TEST_F(MetricsTest, HeldOutTrajectoriesAreDeterministicAndSeparate) {
  ASSERT_OK_AND_ASSIGN(std::vector<Experience> a, SampleHeldOut(Maker(), 3, 20, 5));
  ASSERT_OK_AND_ASSIGN(std::vector<Experience> b, SampleHeldOut(Maker(), 3, 20, 5));
  ASSERT_OK_AND_ASSIGN(std::vector<Experience> c, SampleHeldOut(Maker(), 3, 20, 6));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  ASSERT_EQ(a.size(), 60u);
  // Each trajectory starts from the initial state.
  EXPECT_EQ(a[0].pre, world_.initial);
  EXPECT_EQ(a[20].pre, world_.initial);
  EXPECT_EQ(a[40].pre, world_.initial);
}

TEST_F(MetricsTest, ABadHeldOutExperienceIsAnError) {
  ASSERT_OK_AND_ASSIGN(std::vector<Experience> held, SampleHeldOut(Maker(), 1, 3, 1));
  held[2].pre.SetAtom(GroundAtom(static_cast<SymbolId>(world_.vocabulary->size() + 3), {}), true);
  auto m = HeldOutMetrics::Make(*world_.vocabulary, held, nullptr, ScoreParameters{});
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().message().find("held-out experience 2"), std::string::npos) << m.error().message();
}

}  // namespace
}  // namespace rulelab::learn
