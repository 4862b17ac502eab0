// Experiment results do not depend on how many runs are learned in parallel (--jobs), nor on
// the learners' own threads: every record but the timing is the same.
#include <gtest/gtest.h>

#include "engine/experiment/experiment.h"
#include "engine/world/rules_world.h"
#include "test_support.h"

namespace rulelab {
namespace {

TEST(Experiment, ResultsDoNotDependOnJobsOrThreads) {
  const std::string dir = std::string(RULELAB_SOURCE_DIR) + "/data/worlds/slippery/";
  ASSERT_OK_AND_ASSIGN(RulesWorldDescription d, LoadRulesWorld(dir + "symbols.dat", dir + "rules.dat", dir + "state.dat"));
  auto shared = std::make_shared<const RulesWorldDescription>(d);
  const WorldFactory factory = [shared]() -> Result<std::unique_ptr<World>> {
    return std::unique_ptr<World>(std::make_unique<RulesWorld>(*shared));
  };
  auto run = [&](int jobs, int threads) {
    ExperimentSpec spec;
    spec.settings = {"batch", "incremental", "incremental+abstract"};
    spec.runs = 4;
    spec.steps = 25;
    spec.seed = 3;
    spec.jobs = jobs;
    spec.learner.multistart.threads = threads;
    auto r = RunExperiment(spec, factory, nullptr);
    EXPECT_TRUE(r.ok());
    return r.ok() ? r.value().records : std::vector<StepRecord>{};
  };
  const std::vector<StepRecord> reference = run(1, 1);
  ASSERT_EQ(reference.size(), 3u * 4u * 25u);
  for (auto [jobs, threads] : {std::pair{2, 1}, std::pair{3, 2}, std::pair{4, 0}}) {
    const std::vector<StepRecord> got = run(jobs, threads);
    ASSERT_EQ(got.size(), reference.size());
    for (size_t i = 0; i < got.size(); ++i) {
      const StepRecord& a = reference[i];
      const StepRecord& b = got[i];
      ASSERT_EQ(std::tie(a.setting, a.run, a.step), std::tie(b.setting, b.run, b.step)) << i;
      EXPECT_EQ(a.score, b.score) << "jobs " << jobs << " threads " << threads << " record " << i;  // bit for bit
      EXPECT_EQ(a.experiences_seen, b.experiences_seen);
      EXPECT_EQ(a.experiences_stored, b.experiences_stored);
      EXPECT_EQ(a.rules, b.rules);
    }
  }
}

}  // namespace
}  // namespace rulelab
