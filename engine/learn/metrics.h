// Learning metrics beyond the training score (issue 14), for experiments and sessions:
//  - held-out log-likelihood: the mean, per experience, of the score's log-likelihood
//    (score.h) of experiences the learner never saw, e.g. from separate trajectories of the
//    same world (engine/world/held_out.h). Any world has it;
//  - variational distance to the truth: where the world's true dynamics are known (a rules
//    world: its true rules and its noise model, RulesWorld::Distribution), the mean over fixed
//    held-out (state, action) pairs of ½ Σ |P(s') − Q(s')| between the true next-state
//    distribution P and the learned prediction Q (Pasula et al. 2007, §6). Q's noise outcome
//    says "some state I do not name", so it is one bin, matched against the true
//    probability of the states Q does not name. (Comparing with the true rules' own noise
//    bin instead, as MeanVariationalDistance in prediction.h does, charges a learner that
//    names what the world's noise does, and one that cannot tell noise that changes nothing
//    from no change.)
// Both judge a rule set as it stands: the default rule keeps the rule set's own noise
// probability (it is not refitted to the held-out data).
//
// HeldOutMetrics prepares the held-out experiences once (derived pre-states, and the true
// rules' predictions), so that judging a rule set after every learning step costs only
// coverage and outcome application. Immutable after Make: Evaluate may run on several
// threads at once.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "engine/core/result.h"
#include "engine/logic/prediction.h"

namespace rulelab::learn {

struct LearningMetrics {
  size_t experiences = 0;
  double held_out_log_likelihood = 0;          // mean per experience
  std::optional<double> variational_distance;  // only with true rules
};

// The true next-state distribution for an action in a state (e.g. RulesWorld::Distribution).
using TrueDistribution = std::function<Result<Prediction>(const State& pre, const GroundAtom& action)>;

// ½ Σ |P(s') − Q(s')| with Q's noise as the bin of the states Q does not name (above).
double VariationalDistanceToTruth(const Prediction& truth, const Prediction& learned);

class HeldOutMetrics {
 public:
  // REQUIRES: the vocabulary outlives the result. Fails on an experience that does not fit
  // the vocabulary, or when `truth` fails on one. `truth`, when given, is the world's true
  // next-state distribution; it is asked once per held-out experience, here.
  static Result<HeldOutMetrics> Make(const Vocabulary& vocabulary, const std::vector<Experience>& held_out,
                                     const TrueDistribution& truth, const ScoreParameters& score);

  LearningMetrics Evaluate(const RuleSet& rules) const;
  size_t size() const { return items_.size(); }

 private:
  struct Item {
    PreparedExperience prepared;  // derived pre-state, primitive post-state and change
    State pre;                    // the pre-state (primitives, objects unified)
    Prediction truth;             // the true next-state distribution (when known)
  };
  const Vocabulary* vocabulary_ = nullptr;
  ScoreParameters score_;
  bool has_truth_ = false;
  std::vector<Item> items_;
};

}  // namespace rulelab::learn
