// What a rule set predicts for a state and action: a distribution over next states.
//
// The covering rule's outcomes each produce one successor (outcomes producing the same one
// add up); its noise outcome is one more bin, "some other state". An action covered by no
// rule or by several falls to the default rule: no change with 1 − p_noise, noise otherwise.
// This is the distribution `rulelab evaluate` and the ground-truth tests compare:
//   most likely next state  the successor with the largest probability (noise never wins);
//   variational distance    ½ Σ |P(s') − Q(s')| over the successors of both and the noise bin.
#pragma once

#include <vector>

#include "engine/logic/coverage.h"
#include "engine/logic/rule.h"
#include "engine/logic/score.h"

namespace rulelab {

struct Prediction {
  std::vector<std::pair<State, double>> successors;  // distinct states with their probability
  double noise = 0;                                  // the "some other state" bin
  int rule = -1;                                     // covering rule, -1 for the default rule
  // The most probable successor (the pre-state under the default rule with no successors).
  const State* MostLikely() const;
  double Probability(const State& s) const;  // 0 for states not predicted explicitly
  bool Contains(const State& s) const;
};

// REQUIRES: `facts` derived from `pre` by Facts::Derive.
Prediction Predict(const RuleSet& rules, const State& pre, const Facts& facts, const GroundAtom& action);
Result<Prediction> Predict(const Vocabulary& v, const RuleSet& rules, const State& pre, const GroundAtom& action);

double VariationalDistance(const Prediction& p, const Prediction& q);

// A rule set judged on held-out experiences. The default rule keeps the rule set's own
// parameters (it is not refitted to the test data).
struct HeldOutEvaluation {
  size_t experiences = 0;
  double mean_log_likelihood = 0;  // per experience, the score's likelihood (score.h)
  double accuracy = 0;             // fraction whose most likely predicted next state is right
  size_t covered_by_rules = 0;     // experiences with a unique covering rule
};
// The mean variational distance between two rule sets' predictions over the (pre, action)
// pairs of `experiences` (Pasula et al. 2007, §6, with noise as one bin).
Result<double> MeanVariationalDistance(const Vocabulary& v, const RuleSet& p, const RuleSet& q,
                                       const std::vector<Experience>& experiences);

Result<HeldOutEvaluation> EvaluateHeldOut(const Vocabulary& v, const RuleSet& rules,
                                          const std::vector<Experience>& experiences, const ScoreParameters& p);

}  // namespace rulelab
