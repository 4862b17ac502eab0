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
#include "engine/learn/parameters.h"
#include "engine/learn/statistics.h"

namespace rulelab::learn {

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
