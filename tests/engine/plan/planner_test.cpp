// PRADA, A-PRADA, UCT and the exact evaluator (engine/plan/prada.h, uct.h, exact.h): libPRADA's
// planning demo (the recommendation, its value of 0.194 and its exact success probability),
// the factored frontier against exact enumeration, determinism whatever the threads, and the
// answers when there is nothing to do.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/plan/exact.h"
#include "engine/plan/prada.h"
#include "engine/plan/uct.h"
#include "plan_test_support.h"

namespace rulelab::plan {
namespace {

using testing::Actions;
using testing::LibpradaDemo;
using testing::Slippery;

constexpr const char* kDemoGoal = "on(66 69) on(69 67)";

std::string Format(const Vocabulary& v, const std::vector<GroundAtom>& plan) {
  std::string s;
  for (const GroundAtom& a : plan) s += (s.empty() ? "" : " ") + ToString(v, a);
  return s;
}

PlanResult MustPlan(Planner& planner, const State& s, const Task& t, uint64_t seed) {
  auto r = planner.Plan(s, t, seed);
  EXPECT_TRUE(r.ok()) << r.error().message();
  return r.ok() ? r.value() : PlanResult{};
}

// libPRADA's demo with its settings: PRADA, horizon 4, 500 samples, discount 0.95.
TEST(Prada, RecommendsWhatLibpradaRecommends) {
  const auto p = LibpradaDemo();
  const Task task = testing::Goal(p.v(), p.state, kDemoGoal);
  PradaPlanner planner(p.v(), p.rules, PlannerParameters{});
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const PlanResult r = MustPlan(planner, p.state, task, seed);
    ASSERT_TRUE(r.action) << r.reason;
    EXPECT_EQ(ToString(p.v(), *r.action), "grab(69)") << "seed " << seed;
    EXPECT_EQ(Format(p.v(), r.plan), "grab(69) puton(67) grab(66) puton(69)") << "seed " << seed;
    // The factored frontier's value, libPRADA's 0.194: γ^4 · P(on(69 67)) · P(on(66 69)) at
    // t = 4, where grab(66) applies only as far as the hand is believed empty (0.71).
    const double expected = std::pow(0.95, 4) * 0.71 * (0.71 * 0.666 * 0.71);
    EXPECT_NEAR(r.value, expected, 1e-12);
    EXPECT_NEAR(r.value, 0.194, 5e-4);
  }
}

TEST(Exact, EvaluatesTheDemoPlanByEnumeratingOutcomes) {
  const auto p = LibpradaDemo();
  const Task task = testing::Goal(p.v(), p.state, kDemoGoal);
  const auto plan = Actions(p.v(), {"grab(69)", "puton(67)", "grab(66)", "puton(69)"});
  ASSERT_OK_AND_ASSIGN(PlanEvaluation e, EvaluatePlan(p.v(), p.rules, p.state, plan, task, 0.95));
  // grab(69) always works; each puton works with 0.71, grab(66) with 0.666; the rest is noise.
  EXPECT_NEAR(e.success_probability, 0.71 * 0.666 * 0.71, 1e-12);
  EXPECT_NEAR(e.value, std::pow(0.95, 4) * 0.71 * 0.666 * 0.71, 1e-12);
  EXPECT_NEAR(e.noise_probability, 1 - 0.71 * 0.666 * 0.71, 1e-12);
  // rulelab's recommendation is worth at least libPRADA's, exactly.
  PradaPlanner planner(p.v(), p.rules, PlannerParameters{});
  const PlanResult r = MustPlan(planner, p.state, task, 7);
  ASSERT_OK_AND_ASSIGN(PlanEvaluation ours, EvaluatePlan(p.v(), p.rules, p.state, r.plan, task, 0.95));
  EXPECT_GE(ours.value, e.value - 1e-12);
  // A plan that stops short reaches nothing.
  ASSERT_OK_AND_ASSIGN(PlanEvaluation half, EvaluatePlan(p.v(), p.rules, p.state,
                                                         Actions(p.v(), {"grab(69)", "puton(67)"}), task, 0.95));
  EXPECT_EQ(half.success_probability, 0.0);
  // Success is counted where the goal is first reached: an action after it that falls to the
  // default rule (noise 0.5 here) takes nothing back from the success probability, only from
  // the value of the steps after.
  const Task near = testing::Goal(p.v(), p.state, "on(69 67)");
  ASSERT_OK_AND_ASSIGN(PlanEvaluation on, EvaluatePlan(p.v(), p.rules, p.state,
                                                       Actions(p.v(), {"grab(69)", "puton(67)", "puton(67)"}), near, 0.95));
  EXPECT_NEAR(on.success_probability, 0.71, 1e-12);
  EXPECT_NEAR(on.value, 0.95 * 0.95 * 0.71 + std::pow(0.95, 3) * 0.71 * 0.5, 1e-12);
}

TEST(Exact, FactoredFrontierIsExactWhenRulesAreDeterministic) {
  // With one outcome of probability 1 per rule and unique bindings, beliefs stay 0/1.
  const auto p = LibpradaDemo();
  const RuleSet rules = rulelab::testing::MustParseRules(p.v(), R"(
ACTION:
  puton(X)
CONTEXT:
  block(X) clear(X) inhand(Y)
OUTCOMES:
  1 on(Y X) upright(Y) -inhand(Y)
  0 <noise>
ACTION:
  grab(X)
CONTEXT:
  clear(X) on(X Y) inhandNil()
OUTCOMES:
  1 inhand(X) -on(X Y) -upright(X)
  0 <noise>
)");
  const Task task = testing::Goal(p.v(), p.state, kDemoGoal);
  ASSERT_OK_AND_ASSIGN(GroundModel m, GroundModel::Build(p.v(), rules, p.state));
  const BeliefProgram program(m, task);
  std::vector<int> plan;
  for (const char* a : {"grab(69)", "puton(67)", "grab(66)", "puton(69)"}) plan.push_back(m.FindAction(testing::Action(p.v(), a)));
  double goal = 0;
  const double ff = SequenceValue(program, program.FromState(p.state), plan, 0.95, 0.03, &goal);
  ASSERT_OK_AND_ASSIGN(PlanEvaluation exact,
                       EvaluatePlan(p.v(), rules, p.state, Actions(p.v(), {"grab(69)", "puton(67)", "grab(66)", "puton(69)"}),
                                    task, 0.95));
  EXPECT_EQ(goal, 1.0);
  EXPECT_DOUBLE_EQ(ff, exact.value);
  EXPECT_EQ(exact.success_probability, 1.0);
}

TEST(Prada, SameSeedSamePlanWhateverTheThreads) {
  for (const auto& p : {LibpradaDemo(), Slippery()}) {
    const Task task = testing::Goal(p.v(), p.state, p.v().Find("ball") ? kDemoGoal : "on(15 11) on(16 15)");
    for (PlannerKind kind : {PlannerKind::kPrada, PlannerKind::kAPrada}) {
      PlannerParameters params;
      params.kind = kind;
      std::vector<PlanResult> results;
      for (int threads : {1, 2, 3}) {
        params.threads = threads;
        auto planner = MakePlanner(p.v(), p.rules, params);
        results.push_back(MustPlan(*planner, p.state, task, 42));
        results.push_back(MustPlan(*planner, p.state, task, 42));  // and again, from the cache
      }
      for (const PlanResult& r : results) {
        EXPECT_EQ(r.plan, results[0].plan);
        EXPECT_EQ(r.value, results[0].value);  // bit for bit
        EXPECT_EQ(r.goal_probability, results[0].goal_probability);
        EXPECT_EQ(r.stats.samples, results[0].stats.samples);
        EXPECT_EQ(r.reason, results[0].reason);
      }
    }
  }
}

TEST(Prada, APradaShortensWithoutLosingValue) {
  const auto p = Slippery();
  // From the initial state, 13 sits on 12: a goal two actions away.
  const Task task = testing::Goal(p.v(), p.state, "on(13 16)");
  PlannerParameters params;
  auto prada = MakePlanner(p.v(), p.rules, params);
  params.kind = PlannerKind::kAPrada;
  auto aprada = MakePlanner(p.v(), p.rules, params);
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const PlanResult a = MustPlan(*prada, p.state, task, seed);
    const PlanResult b = MustPlan(*aprada, p.state, task, seed);
    ASSERT_TRUE(a.action && b.action);
    EXPECT_LE(b.plan.size(), a.plan.size());
    EXPECT_GE(b.value, a.value);
    EXPECT_EQ(ToString(p.v(), *b.action), "grab(13)");
  }
}

TEST(Prada, GoalsBeyondTheHorizonAreReachedBySearch) {
  const auto p = Slippery();
  // 15 must go on 11, under 12 and 13: about ten actions.
  const Task task = testing::Goal(p.v(), p.state, "on(15 11) on(16 15)");
  PradaPlanner planner(p.v(), p.rules, PlannerParameters{});
  const PlanResult r = MustPlan(planner, p.state, task, 1);
  ASSERT_TRUE(r.action) << r.reason;
  EXPECT_NE(r.reason.find("found by search"), std::string::npos) << r.reason;
  EXPECT_GT(r.plan.size(), 4u);
  ASSERT_OK_AND_ASSIGN(PlanEvaluation e, EvaluatePlan(p.v(), p.rules, p.state, r.plan, task, 0.95));
  EXPECT_GT(e.success_probability, 0.0);
  // Without the search, the heuristic still picks a first step towards the goal.
  PlannerParameters no_search;
  no_search.search_expansions = 0;
  PradaPlanner heuristic(p.v(), p.rules, no_search);
  const PlanResult h = MustPlan(heuristic, p.state, task, 1);
  ASSERT_TRUE(h.action);
  EXPECT_NE(h.reason.find("closest to it"), std::string::npos) << h.reason;
  // With neither, there is no action, and the reason says why.
  no_search.heuristic_fallback = false;
  PradaPlanner plain(p.v(), p.rules, no_search);
  const PlanResult n = MustPlan(plain, p.state, task, 1);
  EXPECT_FALSE(n.action);
  EXPECT_NE(n.reason.find("none of the 500 sampled action sequences of 4 steps"), std::string::npos) << n.reason;
}

TEST(Prada, NothingToDo) {
  const auto p = Slippery();
  PradaPlanner planner(p.v(), p.rules, PlannerParameters{});
  const PlanResult done = MustPlan(planner, p.state, testing::Goal(p.v(), p.state, "on(12 11)"), 1);
  EXPECT_FALSE(done.action);
  EXPECT_EQ(done.reason, "the goal already holds");
  PradaPlanner none(p.v(), RuleSet{}, PlannerParameters{});
  const PlanResult r = MustPlan(none, p.state, testing::Goal(p.v(), p.state, "on(16 15)"), 1);
  EXPECT_FALSE(r.action);
  EXPECT_EQ(r.reason, "no rule applies to any action in this state");
  // The table can never be put on a block: no relaxed plan reaches that.
  const PlanResult u = MustPlan(planner, p.state, testing::Goal(p.v(), p.state, "on(10 16)"), 1);
  EXPECT_FALSE(u.action);
  EXPECT_NE(u.reason.find("relaxed plan fails"), std::string::npos) << u.reason;
}

TEST(Prada, TimeBudgetRunsAtLeastOneBatch) {
  const auto p = LibpradaDemo();
  PlannerParameters params;
  params.budget_ms = 5;
  PradaPlanner planner(p.v(), p.rules, params);
  const PlanResult r = MustPlan(planner, p.state, testing::Goal(p.v(), p.state, kDemoGoal), 1);
  EXPECT_GE(r.stats.samples, 16);
  EXPECT_GE(r.stats.seconds, 0.6 * 0.005);  // sampling takes 60 % of the budget; here a plan is found
  EXPECT_TRUE(r.action);
}

TEST(Prada, HintsAreTriedFirst) {
  const auto p = Slippery();
  const Task task = testing::Goal(p.v(), p.state, "on(15 11) on(16 15)");
  PradaPlanner planner(p.v(), p.rules, PlannerParameters{});
  const PlanResult first = MustPlan(planner, p.state, task, 1);
  ASSERT_GT(first.plan.size(), 4u);
  // Given its own plan back, the planner keeps to it (and needs no search).
  auto again = planner.Plan(p.state, task, 2, first.plan);
  ASSERT_OK(again);
  EXPECT_EQ(again->plan, first.plan);
  EXPECT_EQ(again->reason, "");
}

TEST(Uct, FindsANearGoalDeterministically) {
  const auto p = Slippery();
  const Task task = testing::Goal(p.v(), p.state, "on(16 15) on(15 14)");  // 15 is on 14 already
  PlannerParameters params;
  params.kind = PlannerKind::kUct;
  UctPlanner planner(p.v(), p.rules, params);
  const PlanResult a = MustPlan(planner, p.state, task, 3);
  const PlanResult b = MustPlan(planner, p.state, task, 3);
  ASSERT_TRUE(a.action) << a.reason;
  EXPECT_EQ(ToString(p.v(), *a.action), "grab(16)");
  EXPECT_EQ(Format(p.v(), a.plan), "grab(16) puton(15)");
  EXPECT_EQ(a.value, b.value);
  EXPECT_EQ(a.plan, b.plan);
  EXPECT_EQ(a.stats.samples, 500);
  // Q(grab(16)) ≈ γ² · 0.78 · 0.7, with failed attempts retried within the horizon.
  EXPECT_GT(a.value, 0.95 * 0.95 * 0.78 * 0.7 * 0.8);
  EXPECT_GT(a.goal_probability, 0.5);
}

TEST(Planners, BadParametersAreNamed) {
  PlannerParameters p;
  p.horizon = 0;
  EXPECT_EQ(ValidateParameters(p).error().field(), "horizon");
  p = PlannerParameters{};
  p.discount = 1.5;
  EXPECT_EQ(ValidateParameters(p).error().message(), "discount must be in (0, 1]");
  p = PlannerParameters{};
  p.max_horizon = 2;
  EXPECT_EQ(ValidateParameters(p).error().field(), "max_horizon");
  EXPECT_EQ(ParsePlannerKind("a-prada"), PlannerKind::kAPrada);
  EXPECT_FALSE(ParsePlannerKind("sst"));
}

}  // namespace
}  // namespace rulelab::plan
