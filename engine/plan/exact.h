// The exact value of a fixed action sequence under NID rules, by enumerating outcomes: the slow,
// obviously correct reference that PRADA's approximation is tested against, and the judge of
// recommendations (is rulelab's plan at least as good as libPRADA's?).
//
// From the state, each action is predicted by Predict (engine/logic/prediction.h: the
// learner's coverage, the default rule where no rule or several rules cover): every outcome
// gives one successor with its probability, identical successors are merged. The noise outcome
// (a rule's, or the default rule's) names no successor: its branch is dropped and counts as a
// failure. The results are therefore what the rules guarantee whatever noise does:
//   success_probability  P(the task is done at some step 0..T) — the agent stops there, so
//                        what later actions do to a branch that got there does not count;
//   value                Σ_{t=0..T} γ^t E[R(s_t)] with the actions carried on after success
//                        (PRADA's objective, evaluated exactly; dropped branches give 0);
//   noise_probability    the probability mass dropped to noise.
#pragma once

#include <vector>

#include "engine/logic/rule.h"
#include "engine/plan/task.h"

namespace rulelab::plan {

struct PlanEvaluation {
  double success_probability = 0;
  double value = 0;
  double noise_probability = 0;
  size_t max_branches = 0;  // the most distinct (state, done) branches at any step
};

// Fails when a state does not fit the vocabulary, or when more than `branch_limit` distinct
// branches would have to be followed at one step.
Result<PlanEvaluation> EvaluatePlan(const Vocabulary& v, const RuleSet& rules, const State& state,
                                    const std::vector<GroundAtom>& actions, const Task& task, double discount,
                                    size_t branch_limit = 1 << 16);

}  // namespace rulelab::plan
