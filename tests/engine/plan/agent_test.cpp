// The agent loop (engine/plan/agent.h): episodes on the slippery world with its true rules,
// reproducible instances and runs, exploration, and learning while acting.
#include <gtest/gtest.h>

#include "engine/plan/agent.h"
#include "plan_test_support.h"

namespace rulelab::plan {
namespace {

struct SlipperyAgent {
  RulesWorldDescription world = testing::SlipperyWorld();
  MakeWorld make = [this]() -> Result<std::unique_ptr<World>> { return std::unique_ptr<World>(new RulesWorld(world)); };
  std::unique_ptr<TaskGenerator> tasks;
  std::unique_ptr<Planner> planner;
  AgentParameters params;

  explicit SlipperyAgent(const RuleSet* rules = nullptr) {
    auto t = ParseTaskSpec("tower:3", *world.vocabulary);
    EXPECT_TRUE(t.ok());
    tasks = std::move(t).value();
    planner = MakePlanner(*world.vocabulary, rules ? *rules : world.rules, PlannerParameters{});
    params.walk_rules = &world.rules;
  }
};

TEST(Agent, SolvesTowersWithTheTrueRules) {
  // Noise that flips literals can leave a state no rule repairs (docs/planning.md); here the
  // world's noise changes nothing, so that every failure would be the planner's.
  SlipperyAgent s;
  s.world.noise = NoiseModel::kNoChange;
  Agent agent(s.make, *s.tasks, *s.planner, nullptr, s.params);
  for (int i = 0; i < 6; ++i) ASSERT_OK(agent.RunEpisode());
  const SolveSummary sum = Summarize(agent.finished());
  EXPECT_EQ(sum.episodes, 6);
  EXPECT_GE(sum.successes, 6);
  EXPECT_LT(sum.mean_steps, 16);
  EXPECT_GT(sum.decisions, 10u);
  for (const EpisodeRecord& e : agent.finished()) {
    EXPECT_EQ(e.actions.size(), static_cast<size_t>(e.steps));
    EXPECT_EQ(e.task.rfind("tower:3 on(", 0), 0u);
    if (!e.success) {
      EXPECT_EQ(e.steps, s.params.max_steps);
    }
  }
}

TEST(Agent, RunsRepeatBitForBit) {
  std::vector<std::vector<EpisodeRecord>> runs;
  for (int k = 0; k < 2; ++k) {
    SlipperyAgent s;
    Agent agent(s.make, *s.tasks, *s.planner, nullptr, s.params);
    for (int i = 0; i < 3; ++i) ASSERT_OK(agent.RunEpisode());
    runs.push_back(agent.finished());
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (size_t i = 0; i < runs[0].size(); ++i) {
    EXPECT_EQ(runs[0][i].task, runs[1][i].task);
    EXPECT_EQ(runs[0][i].actions, runs[1][i].actions);
    EXPECT_EQ(runs[0][i].success, runs[1][i].success);
  }
}

TEST(Agent, InstancesDependOnlyOnTheSeedAndTheEpisode) {
  // A planner with no rules acts at random; its episodes start from the same instances.
  SlipperyAgent planned, blind;
  blind.planner = MakePlanner(*blind.world.vocabulary, RuleSet{}, PlannerParameters{});
  Agent a(planned.make, *planned.tasks, *planned.planner, nullptr, planned.params);
  Agent b(blind.make, *blind.tasks, *blind.planner, nullptr, blind.params);
  for (int i = 0; i < 3; ++i) {
    ASSERT_OK_AND_ASSIGN(StepRecord ra, a.Step());
    ASSERT_OK_AND_ASSIGN(StepRecord rb, b.Step());
    EXPECT_EQ(ra.experience.pre, rb.experience.pre);
    EXPECT_EQ(a.task()->literals, b.task()->literals);
    EXPECT_EQ(rb.decision, DecisionKind::kNoPlan);
    while (!a.current() || a.current()->index == i) {
      ASSERT_OK_AND_ASSIGN(StepRecord r, a.Step());
      if (r.episode_over) break;
    }
    while (!b.current() || b.current()->index == i) {
      ASSERT_OK_AND_ASSIGN(StepRecord r, b.Step());
      if (r.episode_over) break;
    }
  }
}

TEST(Agent, ExploresAsTold) {
  SlipperyAgent s;
  s.params.random_steps = 5;
  Agent agent(s.make, *s.tasks, *s.planner, nullptr, s.params);
  for (int i = 0; i < 8; ++i) {
    ASSERT_OK_AND_ASSIGN(StepRecord r, agent.Step());
    if (i < 5) {
      EXPECT_EQ(r.decision, DecisionKind::kExplore);
      EXPECT_EQ(r.plan_seconds, 0.0);
    }
    if (r.episode_over) break;
  }
  SlipperyAgent e;
  e.params.epsilon = 1;
  Agent random(e.make, *e.tasks, *e.planner, nullptr, e.params);
  for (int i = 0; i < 10; ++i) {
    ASSERT_OK_AND_ASSIGN(StepRecord r, random.Step());
    EXPECT_EQ(r.decision, DecisionKind::kExplore);
  }
}

TEST(Agent, LearnsWhileActing) {
  SlipperyAgent s;
  learn::LearnerParameters lp;
  lp.mode = learn::LearningMode::kIncremental;
  learn::Learner learner(*s.world.vocabulary, lp);
  s.planner = MakePlanner(*s.world.vocabulary, learner.rules(), PlannerParameters{});
  s.params.random_steps = 40;
  s.params.max_steps = 15;
  Agent agent(s.make, *s.tasks, *s.planner, &learner, s.params);
  int planned = 0;
  for (int i = 0; i < 4; ++i) {
    ASSERT_OK_AND_ASSIGN(EpisodeRecord e, agent.RunEpisode());
    for (DecisionKind d : e.decisions) planned += d == DecisionKind::kPlanned ? 1 : 0;
  }
  EXPECT_EQ(learner.experiences_seen(), agent.steps_taken());
  EXPECT_GT(learner.rules().rules.size(), 0u);
  EXPECT_GT(planned, 0);  // the learned rules were good enough to plan with
}

TEST(Agent, SummaryPercentilesAreNearestRank) {
  EpisodeRecord a, b;
  a.success = true;
  a.steps = 4;
  a.plan_seconds = {0.001, 0.002, 0.003, 0.004, 0.005};
  b.steps = 20;
  b.plan_seconds = {0.006, 0.007, 0.008, 0.009, 0.010};
  const SolveSummary s = Summarize({a, b});
  EXPECT_EQ(s.successes, 1);
  EXPECT_EQ(s.success_rate, 0.5);
  EXPECT_EQ(s.mean_steps, 12);
  EXPECT_DOUBLE_EQ(s.plan_ms_median, 5);
  EXPECT_DOUBLE_EQ(s.plan_ms_p90, 9);
  EXPECT_EQ(s.decisions, 10u);
}

TEST(Agent, BadParametersAreNamed) {
  AgentParameters p;
  p.max_steps = 0;
  EXPECT_EQ(ValidateParameters(p).error().field(), "max_steps");
  p = AgentParameters{};
  p.epsilon = -0.1;
  EXPECT_EQ(ValidateParameters(p).error().field(), "epsilon");
}

TEST(Agent, ReplayingTheTakenStepsContinuesBitForBit) {
  // A session's restore: a fresh agent replays the steps taken (planned, explored, given)
  // without planning, then plans on exactly as the original does.
  SlipperyAgent a_setup, b_setup;
  a_setup.params.epsilon = b_setup.params.epsilon = 0.3;
  a_setup.params.random_steps = b_setup.params.random_steps = 2;
  Agent a(a_setup.make, *a_setup.tasks, *a_setup.planner, nullptr, a_setup.params);
  std::vector<TakenStep> taken;
  for (int i = 0; i < 25; ++i) {
    std::optional<GroundAtom> given;
    if (i == 7) given = a.world()->Actions().front();
    auto r = a.Step(given);
    ASSERT_OK(r);
    taken.push_back({r.value().decision, r.value().action, r.value().plan});
  }
  Agent b(b_setup.make, *b_setup.tasks, *b_setup.planner, nullptr, b_setup.params);
  for (const TakenStep& t : taken) ASSERT_OK(b.Replay(t));
  EXPECT_EQ(a.world()->state(), b.world()->state());
  EXPECT_EQ(a.steps_taken(), b.steps_taken());
  EXPECT_EQ(a.hint(), b.hint());
  bool hinted = false;
  for (int i = 0; i < 15; ++i) {
    hinted = hinted || !a.hint().empty();
    auto ra = a.Step();
    auto rb = b.Step();
    ASSERT_OK(ra);
    ASSERT_OK(rb);
    EXPECT_EQ(a.hint(), b.hint());
    EXPECT_EQ(ra.value().decision, rb.value().decision);
    EXPECT_EQ(ra.value().action, rb.value().action);
    EXPECT_EQ(ra.value().plan, rb.value().plan);
    EXPECT_EQ(ra.value().experience.post, rb.value().experience.post);
  }
  EXPECT_EQ(a.finished().size(), b.finished().size());
  EXPECT_TRUE(hinted);  // the hint was part of what the replay had to restore
  // A step that is not the agent's own fails to replay.
  Agent c(b_setup.make, *b_setup.tasks, *b_setup.planner, nullptr, b_setup.params);
  TakenStep wrong = taken.front();
  wrong.decision = DecisionKind::kPlanned;
  EXPECT_FALSE(c.Replay(wrong).ok());
}

TEST(Agent, DecisionKindsHaveNames) {
  for (DecisionKind k : {DecisionKind::kPlanned, DecisionKind::kExplore, DecisionKind::kNoPlan, DecisionKind::kGiven}) {
    EXPECT_EQ(ParseDecisionKind(DecisionKindName(k)), k);
  }
  EXPECT_FALSE(ParseDecisionKind("random").has_value());
}

}  // namespace
}  // namespace rulelab::plan
