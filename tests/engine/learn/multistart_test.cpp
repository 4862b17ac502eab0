// The multi-start search (multistart.h): its result depends on the data, the parameters and
// the seed, never on the number of threads; more starts find better optima on libPRADA's
// scale data; the statistics account for every start.
#include "engine/learn/multistart.h"

#include <gtest/gtest.h>

#include <set>

#include "engine/learn/learner.h"
#include "engine/world/rules_world.h"
#include "learn_test_support.h"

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

struct Learned {
  std::string rules;
  double score;
  int best_start;
};

Learned Fit(const Data& d, LearnerParameters p) {
  Learner learner(d.v, p);
  EXPECT_TRUE(learner.Fit(d.experiences).ok());
  return {prada::WriteRules(d.v, learner.rules()), learner.score(), learner.report().statistics.search.best_start};
}

TEST(MultiStart, ResultsDoNotDependOnTheNumberOfThreads) {
  const Data d = Load("desktop/symbols.dat", "desktop/data.dat");
  for (RuleLanguage language : {RuleLanguage::kExtended, RuleLanguage::kPrada}) {
    for (uint64_t seed : {1, 7}) {
      LearnerParameters p;
      p.operators.language = language;
      p.seed = seed;
      p.multistart.starts = 4;
      p.multistart.threads = 1;
      const Learned one = Fit(d, p);
      for (int threads : {2, 3, 8}) {
        p.multistart.threads = threads;
        const Learned many = Fit(d, p);
        EXPECT_EQ(many.rules, one.rules) << threads << " threads";
        EXPECT_EQ(many.score, one.score);  // bit for bit
        EXPECT_EQ(many.best_start, one.best_start);
      }
    }
  }
}

TEST(MultiStart, IncrementalLearningDoesNotDependOnThreadsEither) {
  // The incremental learner's searches from scratch (restarts) are multi-start searches too.
  const std::string dir = std::string(RULELAB_SOURCE_DIR) + "/data/worlds/slippery/";
  ASSERT_OK_AND_ASSIGN(RulesWorldDescription w, LoadRulesWorld(dir + "symbols.dat", dir + "rules.dat", dir + "state.dat"));
  auto run = [&](int threads) {
    RulesWorld world(w);
    Rng rng(4);
    LearnerParameters p;
    p.mode = LearningMode::kIncremental;
    p.reduction = Reduction::kExact;
    p.multistart.threads = threads;
    Learner learner(*w.vocabulary, p);
    for (int t = 0; t < 80; ++t) EXPECT_TRUE(learner.Update(world.Step(world.RandomAction(rng), rng).value()).ok());
    return std::pair{prada::WriteRules(*w.vocabulary, learner.rules()), learner.score()};
  };
  EXPECT_EQ(run(1), run(2));
}

TEST(MultiStart, MoreStartsFindBetterOptimaOnTheScaleData) {
  // One start lands far below the others for some seeds (issue 14: seed 7 at -316.87 where
  // the median was -177.6); the best of four never does on seeds 6-8.
  const Data d = Load("scale/scaleSymbols.dat", "scale/scaleSamples.dat");
  LearnerParameters p;
  p.score.p_min = 1e-8;
  p.score.p_min_default = 1e-9;
  p.seed = 7;
  p.multistart.starts = 1;
  p.search.max_tier = 1;
  const Learned single = Fit(d, p);
  EXPECT_LT(single.score, -300);  // the poor optimum, as before multi-start
  p.multistart.starts = 4;
  p.search.max_tier = 2;
  const Learned four = Fit(d, p);
  EXPECT_GT(four.score, -200);
  EXPECT_NE(four.best_start, 0);
}

TEST(MultiStart, StatisticsAccountForEveryStart) {
  const Data d = Load("desktop/symbols.dat", "desktop/data.dat");
  LearnerParameters p;
  p.multistart.starts = 3;
  Learner learner(d.v, p);
  ASSERT_OK(learner.Fit(d.experiences));
  const SearchStatistics& s = learner.report().statistics.search;
  EXPECT_EQ(s.starts, 3);
  EXPECT_GE(s.best_start, 0);
  EXPECT_LT(s.best_start, 3);
  long long applied = 0;
  for (const auto& o : s.operators) applied += o.applied;
  EXPECT_EQ(applied, s.steps);
  EXPECT_NEAR(s.final_score, learner.score(), 1e-9);
}

TEST(MultiStart, StartSeedsAreDistinct) {
  std::set<uint64_t> seeds;
  for (uint64_t seed : {0, 1, 2}) {
    for (int k = 1; k <= 16; ++k) seeds.insert(StartSeed(seed, k));
  }
  EXPECT_EQ(seeds.size(), 48u);
}

}  // namespace
}  // namespace rulelab::learn
