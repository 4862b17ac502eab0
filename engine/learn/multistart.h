// A stronger search from scratch (issue 14): several searches from the default rule, each
// with its own seed for the operator choice, on worker threads; the best final score wins,
// ties going to the earlier start. Greedy rule-set search (Pasula et al. 2007, Fig. 2) lands
// in very different local optima from seed to seed (libPRADA's README shows the same), so
// the best of a few independent starts is much more reliable than any one of them.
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

#include "engine/learn/search.h"

namespace rulelab::learn {

struct MultiStartParameters {
  int starts = 1;   // searches from the default rule (1: the single search of Pasula et al.)
  int threads = 0;  // threads for them, the caller's included (0: one per core)
};

// The generator seed of start k >= 1.
uint64_t StartSeed(uint64_t seed, int start);

class MultiStartSearch {
 public:
  // REQUIRES: `data` outlives this object and is not changed while Run runs.
  MultiStartSearch(const Dataset& data, const OutcomeParameters& outcomes, MultiStartParameters parameters);
  ~MultiStartSearch();

  // Searches from the empty hypothesis. Start 0 uses `context` (its evaluator and data) and
  // `rng`; the winner's rules are returned as evaluations of context.evaluator. Operator and
  // phase statistics of every start are added to `stats` and `profile`; stats->initial_score
  // and final_score are the winner's.
  Hypothesis Run(SearchContext& context, const RuleSearch& search, const SearchParameters& p, Rng& rng, uint64_t seed,
                 SearchStatistics* stats, PhaseProfile* profile);

  // Drops cached evaluations of the extra starts, as RuleEvaluator::Trim does.
  void Trim(size_t limit);
  const MultiStartParameters& parameters() const { return parameters_; }

 private:
  struct Start;
  const Dataset& data_;
  OutcomeParameters outcomes_;
  MultiStartParameters parameters_;
  std::vector<std::unique_ptr<Start>> starts_;  // starts 1, 2, ...
};

}  // namespace rulelab::learn
