// The rule-set search (Pasula et al. 2007, Fig. 2; the thesis's Algorithms 2 and 3).
//
// Repeat: choose an operator, let it propose candidate rule sets, score them all, and move to
// the best one if it strictly improves the score. Operators are drawn at random (seeded)
// with probability proportional to a prior weight plus a bonus for each of the recent
// accepted steps it made, as in libPRADA, but only among operators that have not yet failed
// since the last improvement. So the search stops exactly when no operator can improve the
// rule set: a local optimum with respect to every operator (libPRADA's loop could stop early,
// its bonus never applies before 20 successes, and it keeps sampling failed operators).
//
// Operators come in two tiers (a variable-neighbourhood descent): the second tier's wider and
// dearer neighbourhoods (AddNarrowedReferences) are tried only at a local optimum of the
// first tier, and any improvement returns the search to the first tier. So a search ends
// where the first-tier search would have ended, or higher.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/core/rng.h"
#include "engine/learn/operators.h"

namespace rulelab::learn {

struct SearchParameters {
  int max_steps = 10000;       // operator applications per search
  double success_bonus = 2.0;  // added to an operator's weight per recent success
  int success_window = 20;     // how many recent accepted steps count as recent
  int max_tier = 2;            // 1: the first tier of operators only
};

struct OperatorStatistics {
  std::string name;
  double weight = 0;
  long long applied = 0;     // times chosen
  long long candidates = 0;  // rule sets proposed
  long long accepted = 0;    // times its best candidate was taken
  double seconds = 0;        // proposing and scoring
};

struct SearchStatistics {
  std::vector<OperatorStatistics> operators;
  int steps = 0;
  int accepted = 0;
  bool hit_step_cap = false;
  double initial_score = 0;
  double final_score = 0;
  int starts = 1;      // searches run (multistart.h)
  int best_start = 0;  // the one whose result was kept
};

// The default prior weight of each operator, and its tier (1 or 2).
double DefaultOperatorWeight(const std::string& name);
int DefaultOperatorTier(const std::string& name);

class RuleSearch {
 public:
  RuleSearch();  // every operator, default weights and tiers
  // Operators with their weights, all in the first tier.
  RuleSearch(std::vector<std::unique_ptr<SearchOperator>> operators, std::vector<double> weights);

  // Searches from `start`; returns the best hypothesis found. Statistics accumulate into
  // `stats` (which must have been made by MakeStatistics() or be empty).
  Hypothesis Run(SearchContext& ctx, Hypothesis start, const SearchParameters& p, Rng& rng,
                 SearchStatistics* stats) const;

  SearchStatistics MakeStatistics() const;

 private:
  std::vector<std::unique_ptr<SearchOperator>> operators_;
  std::vector<double> weights_;
  std::vector<int> tiers_;
};

}  // namespace rulelab::learn
