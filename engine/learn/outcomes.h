// LearnOutcomes (Pasula et al. 2007, §5.1.1): the outcomes of one rule and their
// probabilities, given the experiences the rule covers.
//
// Candidates are the covered experiences' primitive changes, written over the rule's
// variables by inverting the covering binding (a change involving an object the rule does
// not name cannot be expressed and is left to noise). A function change becomes "f(Z)+=d"
// when the context holds "f(Z)=?", else "f(Z)=v". Then a greedy search over the outcome set
// with the moves merge-two-compatible-outcomes and remove-outcome, each judged by the exact
// maximum log-likelihood (fit.h) minus α · (literals in the NEW outcome set); every move of a
// step is scored and the best strictly improving one is taken (libPRADA tries one random move
// per step and charges the penalty of the old set).
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/learn/dataset.h"
#include "engine/learn/fit.h"
#include "engine/logic/coverage.h"
#include "engine/logic/rule.h"

namespace rulelab::learn {

struct CoveredExperience {
  uint32_t index = 0;  // into the Dataset
  Binding binding;     // the rule's unique covering binding
};

struct OutcomeParameters {
  double alpha = 0.5;
  double p_min = 1e-10;
  double fit_tolerance = 1e-10;
  double min_noise = 1e-6;  // the noise probability of a learned rule is at least this
  // At most this many candidate outcomes enter the search (the most weighty); the rest of
  // the change sets are left to the noise outcome. 64 keeps explanation sets in one word.
  int max_candidates = 64;
};

struct OutcomeModel {
  std::vector<Outcome> outcomes;  // by decreasing probability; noise separate
  double noise = 0;
  double log_likelihood = 0;      // Σ_e w_e log P(e) over the covered experiences
  int literals = 0;               // Σ over outcomes of their literals
  int merges = 0;                 // accepted moves, for the statistics
  int removals = 0;
  double fit_seconds = 0;         // time spent fitting probabilities
};

// Probability fits remembered by their explanation patterns. LearnOutcomes fits the same
// small problems again and again (on libPRADA's scale data nine calls in ten repeat an
// earlier one: rules with different contexts cover the same experiences, and outcome sets
// differing by an outcome that explains nothing give the same patterns). A fit is a function
// of its patterns, so the cache changes speed, never results. Holds at most `capacity` fits
// (then starts afresh, so memory stays bounded). Not thread-safe: one per evaluator.
class FitCache {
 public:
  explicit FitCache(size_t capacity = 1 << 12) : capacity_(capacity) {}
  // FitProbabilities(k, patterns, p_min, min_noise, tolerance), from the cache when seen.
  // REQUIRES: the same p_min, min_noise and tolerance on every call.
  const FitResult& Fit(int k, const std::vector<ExplanationPattern>& patterns, double p_min, double min_noise,
                       double tolerance);
  size_t size() const { return fits_.size(); }
  long long hits() const { return hits_; }

 private:
  size_t capacity_;
  std::unordered_map<std::string, FitResult> fits_;
  std::string key_;  // scratch
  long long hits_ = 0;
};

// REQUIRES: every binding covers its experience under `rule` (action and context).
// `fits` (optional) remembers probability fits across calls.
OutcomeModel LearnOutcomes(const Rule& rule, const Dataset& data, const std::vector<CoveredExperience>& covered,
                           const OutcomeParameters& parameters, FitCache* fits = nullptr);

// The change of experience `e` under binding `b`, written over the rule's variables; false
// when some changed object is not bound by any variable (or a value became undefined).
bool VariabilisedChange(const Rule& rule, const PreparedExperience& e, const Binding& b, std::vector<Literal>* out);

}  // namespace rulelab::learn
