// A hypothesis of the search: a rule set given as rule evaluations, scored by decomposition.
//
// The score (score.h) decomposes over rules: each rule contributes the log-likelihood of the
// experiences only it covers, and the default rule's contribution depends only on the total
// weight of its changed and unchanged experiences. Search operators integrate new rules the
// way Pasula et al. (2007, Fig. 4) do: a new rule replaces every rule whose coverage it
// shares, so rules stay disjoint and a candidate is scored from per-rule sums alone. (Rules
// may overlap after new experiences arrive in incremental learning; the score then falls
// back to counting coverage per experience, which is exact but slower.)
#pragma once

#include <vector>

#include "engine/learn/evaluator.h"
#include "engine/logic/score.h"

namespace rulelab::learn {

// The default rule's log-likelihood for the given weights of changed and unchanged
// experiences (score.h): p_noise = clamp(changed / total), 0.5 when there are none.
double DefaultLogLikelihood(double changed_weight, double unchanged_weight, const ScoreParameters& p);

class Hypothesis {
 public:
  Hypothesis() = default;
  explicit Hypothesis(std::vector<EvaluationPtr> rules) : rules_(std::move(rules)) {}

  const std::vector<EvaluationPtr>& rules() const { return rules_; }
  size_t size() const { return rules_.size(); }

  // Each added rule, in order, replaces the rules whose coverage it intersects.
  Hypothesis Integrate(const std::vector<EvaluationPtr>& added) const;
  Hypothesis Without(size_t rule) const;

  double Score(const Dataset& data, const ScoreParameters& p) const;
  // True when some experience is covered by two or more rules.
  bool HasOverlaps() const;
  // Experiences covered by no rule.
  std::vector<uint32_t> Uncovered(const Dataset& data) const;
  // Experiences no outcome explains: uncovered ones, then those whose covering rule gives
  // them only its noise probability (ascending each). ExplainExperiences works on these.
  std::vector<uint32_t> Unexplained(const Dataset& data) const;

  // The rule set with the default rule's noise probability recomputed from the data.
  RuleSet ToRuleSet(const Dataset& data) const;
  // The same into `out`, reusing its storage (the learner does this after every update).
  void ToRuleSet(const Dataset& data, RuleSet& out) const;

 private:
  std::vector<EvaluationPtr> rules_;
};

}  // namespace rulelab::learn
