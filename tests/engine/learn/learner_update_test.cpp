// Update(): the six settings, reduction without loss, and save / restore.
#include <gtest/gtest.h>

#include <algorithm>

#include "engine/learn/learner.h"
#include "engine/world/rules_world.h"
#include "test_support.h"

namespace rulelab::learn {
namespace {

class LearnerUpdateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string dir = std::string(RULELAB_SOURCE_DIR) + "/data/worlds/slippery/";
    auto d = LoadRulesWorld(dir + "symbols.dat", dir + "rules.dat", dir + "state.dat");
    ASSERT_TRUE(d.ok()) << d.error().message();
    world_ = std::move(d).value();
    RulesWorld w(world_);
    Rng rng(4);
    for (int t = 0; t < 100; ++t) trajectory_.push_back(w.Step(w.RandomAction(rng), rng).value());
  }
  const Vocabulary& v() const { return *world_.vocabulary; }

  static LearnerParameters Setting(const std::string& name) {
    LearnerParameters p;
    const auto s = ParseSetting(name);
    EXPECT_TRUE(s);
    p.mode = s->first;
    p.reduction = s->second;
    p.seed = 11;
    return p;
  }

  RulesWorldDescription world_;
  std::vector<Experience> trajectory_;
};

TEST_F(LearnerUpdateTest, SettingNamesRoundTrip) {
  for (const auto& name : AllSettingNames()) {
    const auto s = ParseSetting(name);
    ASSERT_TRUE(s) << name;
    EXPECT_EQ(SettingName(s->first, s->second), name);
  }
  EXPECT_FALSE(ParseSetting("batch+fuzzy"));
}

// With counts as weights the score over the reduced set equals the score over every
// experience seen, in every setting.
TEST_F(LearnerUpdateTest, WeightedReductionLosesNothing) {
  for (const auto& name : AllSettingNames()) {
    Learner learner(v(), Setting(name));
    for (const auto& e : trajectory_) ASSERT_OK(learner.Update(e));
    ASSERT_OK_AND_ASSIGN(auto all, PrepareAll(v(), trajectory_));
    const RuleSetScore full = ScoreRuleSet(learner.rules(), all, learner.parameters().score);
    EXPECT_NEAR(learner.score(), full.score, 1e-9 * std::fabs(full.score)) << name;
    EXPECT_EQ(learner.experiences_seen(), trajectory_.size());
    double weight = 0;
    for (const auto& e : learner.StoredExperiences()) weight += e.weight;
    EXPECT_EQ(weight, static_cast<double>(trajectory_.size())) << name;
    if (name.find('+') != std::string::npos) {
      EXPECT_LT(learner.experiences_stored(), trajectory_.size()) << name;
    }
  }
}

TEST_F(LearnerUpdateTest, AbstractReductionStoresNoMoreThanExact) {
  LearnerParameters exact = Setting("batch+exact"), abstract = Setting("batch+abstract");
  Learner a(v(), exact), b(v(), abstract);
  for (const auto& e : trajectory_) {
    ASSERT_OK(a.Update(e));
    ASSERT_OK(b.Update(e));
  }
  EXPECT_LE(b.experiences_stored(), a.experiences_stored());
}

TEST_F(LearnerUpdateTest, UnweightedReductionDropsDuplicatesAsTheThesisDid) {
  LearnerParameters p = Setting("batch+exact");
  p.weighted = false;
  Learner learner(v(), p);
  for (const auto& e : trajectory_) ASSERT_OK(learner.Update(e));
  EXPECT_LT(learner.experiences_stored(), trajectory_.size());
  for (const auto& e : learner.StoredExperiences()) EXPECT_EQ(e.weight, 1.0);
}

TEST_F(LearnerUpdateTest, BatchUpdateEqualsFitOnTheSameExperiences) {
  Learner updated(v(), Setting("batch"));
  for (size_t t = 0; t < 40; ++t) ASSERT_OK(updated.Update(trajectory_[t]));
  Learner fitted(v(), Setting("batch"));
  ASSERT_OK(fitted.Fit({trajectory_.begin(), trajectory_.begin() + 40}));
  EXPECT_EQ(prada::WriteRules(v(), updated.rules()), prada::WriteRules(v(), fitted.rules()));
  EXPECT_EQ(updated.score(), fitted.score());
}

// Mean over runs at step 100, as the experiment reports it: within 1% of batch.
TEST_F(LearnerUpdateTest, IncrementalTracksBatch) {
  double batch_total = 0, incremental_total = 0;
  for (uint64_t run = 0; run < 8; ++run) {
    RulesWorld w(world_);
    Rng rng(100 + run);
    Learner batch(v(), Setting("batch")), incremental(v(), Setting("incremental+exact"));
    for (int t = 0; t < 100; ++t) {
      const Experience e = w.Step(w.RandomAction(rng), rng).value();
      ASSERT_OK(batch.Update(e));
      ASSERT_OK(incremental.Update(e));
    }
    batch_total += batch.score();
    incremental_total += incremental.score();
  }
  EXPECT_GE(incremental_total, batch_total - 0.01 * std::fabs(batch_total));
}

// A rule without its probabilities: what makes it the same rule as another.
Rule Structure(Rule r) {
  for (Outcome& o : r.outcomes) o.probability = 0;
  r.noise_probability = 0;
  return r;
}

// Each update's report holds the rules, their score on every experience seen, the counts, and
// as changed rules exactly those that no rule before the update equals but for probabilities.
TEST_F(LearnerUpdateTest, EachUpdateReportsTheRulesTheirScoreAndWhichAreNew) {
  ASSERT_OK_AND_ASSIGN(auto all, PrepareAll(v(), trajectory_));
  for (const char* name : {"batch", "incremental+exact", "incremental+abstract"}) {
    Learner learner(v(), Setting(name));
    RuleSet before = learner.rules();
    int steps_with_new_rules = 0, steps_without = 0;
    for (size_t t = 0; t < trajectory_.size(); ++t) {
      ASSERT_OK_AND_ASSIGN(const LearnReport report, learner.Update(trajectory_[t]));
      const std::vector<PreparedExperience> seen(all.begin(), all.begin() + static_cast<long>(t + 1));
      const RuleSetScore reference = ScoreRuleSet(report.rules, seen, learner.parameters().score);
      EXPECT_NEAR(report.score, reference.score, 1e-9 * std::fabs(reference.score)) << name << " step " << t + 1;
      EXPECT_DOUBLE_EQ(report.rules.default_noise_probability, reference.default_noise_probability);
      EXPECT_EQ(report.experiences_seen, t + 1);
      EXPECT_EQ(report.experiences_stored, learner.StoredExperiences().size());
      EXPECT_EQ(report.rules, learner.rules());
      std::vector<int> expected;
      for (size_t i = 0; i < report.rules.rules.size(); ++i) {
        const Rule now = Structure(report.rules.rules[i]);
        if (std::none_of(before.rules.begin(), before.rules.end(), [&](const Rule& r) { return Structure(r) == now; })) {
          expected.push_back(static_cast<int>(i));
        }
      }
      EXPECT_EQ(report.changed_rules, expected) << name << " step " << t + 1;
      ++(report.changed_rules.empty() ? steps_without : steps_with_new_rules);
      before = report.rules;
    }
    EXPECT_GT(steps_with_new_rules, 0) << name;
    EXPECT_GT(steps_without, 0) << name;
  }
}

TEST_F(LearnerUpdateTest, FitReportsEveryRuleAsNewAndAFailedCallKeepsTheReport) {
  Learner learner(v(), Setting("batch"));
  ASSERT_OK_AND_ASSIGN(const LearnReport fitted, learner.Fit({trajectory_.begin(), trajectory_.begin() + 40}));
  ASSERT_FALSE(fitted.rules.rules.empty());
  EXPECT_EQ(fitted.changed_rules.size(), fitted.rules.rules.size());
  EXPECT_EQ(fitted.experiences_seen, 40u);
  EXPECT_TRUE(fitted.statistics.searched_from_scratch);
  EXPECT_GT(fitted.statistics.search.steps, 0);
  // The same data again: the same rules, so none is new.
  ASSERT_OK_AND_ASSIGN(const LearnReport again, learner.Fit({trajectory_.begin(), trajectory_.begin() + 40}));
  EXPECT_EQ(again.rules, fitted.rules);
  EXPECT_TRUE(again.changed_rules.empty());
  Experience bad = trajectory_[40];
  bad.pre.SetAtom(GroundAtom(static_cast<SymbolId>(v().size() + 5), {}), true);
  auto failed = learner.Fit({trajectory_[0], bad});
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.error().message().find("experience 1"), std::string::npos) << failed.error().message();
  EXPECT_FALSE(learner.Update(bad).ok());
  EXPECT_EQ(learner.report().rules, again.rules);
  EXPECT_EQ(learner.report().score, again.score);
  EXPECT_EQ(learner.report().experiences_seen, 40u);
  EXPECT_EQ(learner.report().statistics.search.steps, again.statistics.search.steps);
}

TEST_F(LearnerUpdateTest, ABadExperienceChangesNothing) {
  Learner learner(v(), Setting("incremental+exact"));
  for (size_t t = 0; t < 10; ++t) ASSERT_OK(learner.Update(trajectory_[t]));
  const std::string before = prada::WriteRules(v(), learner.rules());
  Experience bad = trajectory_[10];
  bad.action.symbol = static_cast<SymbolId>(v().size() + 5);  // no such symbol
  bad.pre.SetAtom(GroundAtom(static_cast<SymbolId>(v().size() + 5), {}), true);
  EXPECT_FALSE(learner.Update(bad).ok());
  EXPECT_EQ(learner.experiences_seen(), 10u);
  EXPECT_EQ(prada::WriteRules(v(), learner.rules()), before);
}

// 50 updates, save, restore, 50 more == 100 straight, in every setting.
TEST_F(LearnerUpdateTest, ARestoredLearnerContinuesExactly) {
  for (const auto& name : AllSettingNames()) {
    Learner straight(v(), Setting(name));
    for (const auto& e : trajectory_) ASSERT_OK(straight.Update(e));

    Learner first(v(), Setting(name));
    for (size_t t = 0; t < 50; ++t) ASSERT_OK(first.Update(trajectory_[t]));
    ASSERT_OK_AND_ASSIGN(std::unique_ptr<Learner> restored, Learner::Restore(v(), first.Save()));
    EXPECT_EQ(restored->rules(), first.rules()) << name;
    EXPECT_EQ(restored->score(), first.score()) << name;
    EXPECT_EQ(restored->experiences_seen(), first.experiences_seen()) << name;
    EXPECT_TRUE(restored->report().changed_rules.empty()) << name;
    for (size_t t = 50; t < trajectory_.size(); ++t) ASSERT_OK(restored->Update(trajectory_[t]));

    EXPECT_EQ(prada::WriteRules(v(), restored->rules()), prada::WriteRules(v(), straight.rules())) << name;
    EXPECT_EQ(restored->score(), straight.score()) << name;
    EXPECT_EQ(restored->experiences_stored(), straight.experiences_stored()) << name;
    EXPECT_EQ(restored->Save().rng, straight.Save().rng) << name;
  }
}

}  // namespace
}  // namespace rulelab::learn
