// A stronger search from scratch (issue 14): several searches from the default rule, each
// with its own seed for the operator choice, on worker threads; the best final score wins,
// ties going to the earlier start, and is polished with the second tier of operators.
// Greedy rule-set search (Pasula et al. 2007, Fig. 2) lands in very different local optima
// from seed to seed (libPRADA's README shows the same), so the best of a few independent
// starts is much more reliable than any one of them.
//
// Start 1 is a curriculum (when `curriculum` is set): a search on the first n/2^m experiences
// from the default rule, then one on twice as many from the rules it found, and so on up to
// all n, the way incremental learning (the thesis's Algorithm 3) grows its rules, but as a
// function of the data alone. Rules grown that way often beat any search from scratch on all
// the data (incremental beat batch by 2.6 % to 16 % before this; issue 14).
//
// Determinism: start 0 is the single search the learner always ran (the caller's generator
// and rule evaluator); start k >= 1 has its own generator, seeded from (seed, k), and its own
// evaluator, kept from call to call. A rule evaluation is a pure function of the rule and the
// data, so each start's result depends only on the data, the parameters and k: never on the
// number of threads or on which thread ran it.
//
// Not thread-safe itself: one MultiStartSearch per learner.
#pragma once

#include <memory>
#include <vector>

#include "engine/learn/parameters.h"  // MultiStartParameters
#include "engine/learn/search.h"

namespace rulelab::learn {

// The generator seed of start k >= 1.
uint64_t StartSeed(uint64_t seed, int start);

class MultiStartSearch {
 public:
  // REQUIRES: `data` outlives this object and is not changed while Run runs.
  MultiStartSearch(const Dataset& data, const OutcomeParameters& outcomes, MultiStartParameters parameters);
  ~MultiStartSearch();

  // Searches from the empty hypothesis. Every start uses the first tier of operators (search.h);
  // the winner is then polished by a search with every tier (p.max_tier). Start 0 and the
  // polish use `context` (its evaluator and data) and `rng`; the result's rules are
  // evaluations of context.evaluator. Operator and
  // phase statistics of every start are added to `stats` and `profile`; stats->initial_score
  // and final_score are the winner's.
  Hypothesis Run(SearchContext& context, const RuleSearch& search, const SearchParameters& p, Rng& rng, uint64_t seed,
                 SearchStatistics* stats, PhaseProfile* profile);

  // Drops cached evaluations of the extra starts, as RuleEvaluator::Trim does.
  void Trim(size_t limit);
  const MultiStartParameters& parameters() const { return parameters_; }

 private:
  struct Start;
  // The rules start 1 grows on prefixes of the data, to search from on all of it.
  Hypothesis Curriculum(Start& s, const SearchContext& context, const SearchParameters& p, Rng& rng);
  const Dataset& data_;
  OutcomeParameters outcomes_;
  MultiStartParameters parameters_;
  std::vector<std::unique_ptr<Start>> starts_;  // starts 1, 2, ...
};

}  // namespace rulelab::learn
