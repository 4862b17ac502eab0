// Outcome variety (issue 5): over 1,000 random actions in the thesis scenario, in episodes of
// 100 as in the experiments, every kind of surprise happens and none dominates. The table of
// docs/desk_world.md comes from the same run through `rulelab world --surprises`.
#include <gtest/gtest.h>

#include "desk_test_support.h"
#include "engine/experiment/experiment.h"
#include "engine/world/world_factory.h"

namespace rulelab::desk {
namespace {

using namespace testing;

TEST(DeskSurprisesTest, EveryKindHappensAndNoneDominates) {
  auto w = MustCreate(MustLoad("thesis"));
  Rng rng(1);
  std::array<int, kNumSurprises> counts{};
  int performed = 0;
  for (int t = 0; t < 1000; ++t) {
    if (t % 100 == 0) w->Reset();
    ASSERT_OK(w->Step(w->RandomAction(rng), rng));
    performed += w->last_step().performed;
    for (int k = 0; k < kNumSurprises; ++k)
      counts[static_cast<size_t>(k)] += w->last_step().surprises[static_cast<size_t>(k)];
  }
  int total = 0;
  for (int n : counts) total += n;
  for (int k = 0; k < kNumSurprises; ++k) {
    const int n = counts[static_cast<size_t>(k)];
    EXPECT_GT(n, 0) << SurpriseName(static_cast<Surprise>(k));
    EXPECT_LT(n, total / 2) << SurpriseName(static_cast<Surprise>(k)) << " dominates";
  }
  // Most actions go as meant: surprises are the exception, not the rule.
  EXPECT_LT(total, performed / 2);
}

TEST(DeskSurprisesTest, TheSixSettingExperimentRunsOnTheDeskWorld) {
  ASSERT_OK_AND_ASSIGN(WorldFactory factory, MakeWorldFactory(DeskWorldSpec{MustLoad("thesis")}));
  ExperimentSpec spec;
  spec.runs = 2;
  spec.steps = 20;
  // One job: nauty's per-thread work space is not freed when a worker thread ends, which
  // LeakSanitizer reports (a finding about engine/learn, not about the desk world).
  spec.jobs = 1;
  ASSERT_OK_AND_ASSIGN(ExperimentResult r, RunExperiment(spec, factory, nullptr));
  EXPECT_EQ(r.records.size(), 6u * 2 * 20);
  // Paired: every setting saw the same experiences, so the unreduced ones stored all of them.
  const auto summary = r.Summary();
  EXPECT_EQ(summary[0][19].mean_stored, 20);
  EXPECT_LE(summary[2][19].mean_stored, 20);
}

}  // namespace
}  // namespace rulelab::desk
