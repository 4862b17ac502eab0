#include "api/learner_json.h"

#include <gtest/gtest.h>

#include "engine/world/rules_world.h"
#include "test_support.h"

namespace rulelab::api {
namespace {

TEST(LearnerJson, ParametersRoundTripAndRejectBadValues) {
  learn::LearnerParameters p;
  p.mode = learn::LearningMode::kIncremental;
  p.reduction = learn::Reduction::kAbstract;
  p.weighted = false;
  p.score.alpha = 0.25;
  p.seed = 18446744073709551615ULL;
  ASSERT_OK_AND_ASSIGN(learn::LearnerParameters q, LearnerParametersFromJson(ToJson(p), "learner"));
  EXPECT_EQ(ToJson(q), ToJson(p));
  auto bad = LearnerParametersFromJson(Json{{"mode", "sideways"}}, "learner");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().field(), "learner.mode");
  bad = LearnerParametersFromJson(Json{{"p_min", -1}}, "learner");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().field(), "learner.p_min");
  bad = LearnerParametersFromJson(Json{{"colour", "red"}}, "learner");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().field(), "learner.colour");
}

TEST(LearnerJson, ASavedLearnerReadsBackAndContinuesExactly) {
  const std::string dir = std::string(RULELAB_SOURCE_DIR) + "/data/worlds/slippery/";
  ASSERT_OK_AND_ASSIGN(RulesWorldDescription d, LoadRulesWorld(dir + "symbols.dat", dir + "rules.dat", dir + "state.dat"));
  RulesWorld world(d);
  Rng rng(3);
  std::vector<Experience> trajectory;
  for (int t = 0; t < 60; ++t) trajectory.push_back(world.Step(world.RandomAction(rng), rng).value());
  learn::LearnerParameters p;
  p.mode = learn::LearningMode::kIncremental;
  p.reduction = learn::Reduction::kExact;
  learn::Learner a(*d.vocabulary, p), straight(*d.vocabulary, p);
  for (const auto& e : trajectory) ASSERT_OK(straight.Update(e));
  for (int t = 0; t < 30; ++t) ASSERT_OK(a.Update(trajectory[static_cast<size_t>(t)]));
  const std::string text = SaveLearner(*d.vocabulary, a.Save()).dump();
  ASSERT_OK_AND_ASSIGN(SavedLearner saved, LoadSavedLearner(Json::parse(text)));
  ASSERT_OK_AND_ASSIGN(auto b, learn::Learner::Restore(*saved.vocabulary, saved.state));
  for (int t = 30; t < 60; ++t) ASSERT_OK(b->Update(trajectory[static_cast<size_t>(t)]));
  EXPECT_EQ(prada::WriteRules(*saved.vocabulary, b->rules()), prada::WriteRules(*d.vocabulary, straight.rules()));
  EXPECT_EQ(b->score(), straight.score());
}

TEST(LearnerJson, BadFilesAreRejected) {
  EXPECT_FALSE(LoadSavedLearner(Json::array()).ok());
  Json j = {{"format", "rulelab-learner"}, {"version", 99}};
  auto r = LoadSavedLearner(j);
  ASSERT_FALSE(r.ok());
}

}  // namespace
}  // namespace rulelab::api
