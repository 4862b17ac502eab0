#include "engine/plan/exact.h"

#include <unordered_map>

#include "engine/logic/prediction.h"

namespace rulelab::plan {

namespace {

struct Branch {
  State state;
  bool done = false;  // the task was done at some earlier step
  double probability = 0;
};

}  // namespace

Result<PlanEvaluation> EvaluatePlan(const Vocabulary& v, const RuleSet& rules, const State& state,
                                    const std::vector<GroundAtom>& actions, const Task& task, double discount,
                                    size_t branch_limit) {
  PlanEvaluation out;
  RULELAB_ASSIGN_OR_RETURN(Facts facts, Facts::Derive(v, state));
  std::vector<Branch> branches{{state, Satisfied(facts, task), 1.0}};
  // Success is counted when a branch first reaches the goal: the agent would stop there, so
  // what the later actions do to it (noise included) does not take it back.
  out.success_probability = branches[0].done ? 1.0 : 0.0;
  out.value = Reward(facts, task);
  out.max_branches = 1;
  double d = 1;
  for (const GroundAtom& action : actions) {
    d *= discount;
    std::vector<Branch> next;
    std::unordered_map<uint64_t, std::vector<size_t>> index;  // (state, done) hash -> branches
    auto add = [&](State s, bool done, double p) {
      const uint64_t key = s.Hash() * 2 + (done ? 1 : 0);
      for (size_t i : index[key]) {
        if (next[i].done == done && next[i].state == s) {
          next[i].probability += p;
          return;
        }
      }
      index[key].push_back(next.size());
      next.push_back({std::move(s), done, p});
    };
    for (const Branch& b : branches) {
      RULELAB_ASSIGN_OR_RETURN(Prediction prediction, Predict(v, rules, b.state, action));
      out.noise_probability += b.probability * prediction.noise;
      for (auto& [s, p] : prediction.successors) {
        if (p > 0) add(s, b.done, b.probability * p);
      }
    }
    if (next.size() > branch_limit) {
      return Error::Unsupported("the exact evaluation needs more than " + std::to_string(branch_limit) +
                                " branches at one step");
    }
    out.max_branches = std::max(out.max_branches, next.size());
    for (Branch& b : next) {
      RULELAB_ASSIGN_OR_RETURN(Facts f, Facts::Derive(v, b.state));
      out.value += d * b.probability * Reward(f, task);
      if (!b.done && Satisfied(f, task)) {
        b.done = true;
        out.success_probability += b.probability;
      }
    }
    branches = std::move(next);
  }
  return out;
}

}  // namespace rulelab::plan
