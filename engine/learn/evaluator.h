// Evaluating one rule on the dataset: which experiences it covers (with their bindings),
// its learned outcomes, and its share of the score. Evaluations are cached by the rule's
// normalised action and context, so the search never pays twice for the same rule, and are
// brought up to date lazily when the dataset grows (only new experiences are scanned) or
// when weights change (only the outcomes are refitted).
#pragma once

#include <chrono>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/core/bitset.h"
#include "engine/learn/dataset.h"
#include "engine/learn/outcomes.h"
#include "engine/learn/statistics.h"

namespace rulelab::learn {

struct RuleEvaluation {
  Rule rule;                                 // action, context, learned outcomes and noise
  Bitset coverage;                           // experiences the rule covers
  Bitset matched;                            // experiences with at least one predicate binding
  // An upper bound on the matched experiences with two or more bindings; 0 means none, and
  // then every specialisation's coverage follows from `covered` alone.
  size_t ambiguous = 0;
  std::vector<CoveredExperience> covered;    // ascending experience index
  std::vector<double> log_likelihoods;       // per covered experience, unweighted
  std::vector<bool> noise_only;              // per covered experience: no outcome explains it
  double log_likelihood = 0;                 // Σ w_e log P(e) over `covered`
  double changed_weight = 0;                 // weight of covered experiences that changed
  double unchanged_weight = 0;
  int penalty = 0;                           // PEN(r): context + outcome literals
  size_t scanned = 0;                        // experiences [0, scanned) have been examined
  // The dataset epoch up to which the fit is known to be current. Cache bookkeeping, not part
  // of the evaluation's value: advancing it (when no covered weight changed) changes nothing.
  mutable uint64_t epoch = 0;
};

using EvaluationPtr = std::shared_ptr<const RuleEvaluation>;

class RuleEvaluator {
 public:
  RuleEvaluator(const Dataset& data, const OutcomeParameters& parameters, PhaseProfile* profile)
      : data_(data), parameters_(parameters), profile_(profile) {}

  // The evaluation of `rule` (normalised here); nullptr when it covers no experience.
  // `within`, when given, is a set of experiences that contains every experience the rule can
  // match (e.g. the `matched` set of a rule this one specialises); only those are scanned.
  EvaluationPtr Evaluate(Rule rule, const Bitset* within = nullptr);

  // The evaluation of `parent`'s rule with `literal` added to its context. When the parent has
  // no ambiguous match and the literal introduces at most one new variable, the coverage is
  // derived from the parent's covered experiences (a literal can only filter bindings, and a
  // new reference must be unique given them) instead of rescanning the data.
  EvaluationPtr Specialize(const RuleEvaluation& parent, const Literal& literal);
  // The same with several literals added at once; the same fast path applies when together
  // they introduce at most one new variable.
  EvaluationPtr Specialize(const RuleEvaluation& parent, std::span<const Literal> literals);

  // Brings an evaluation up to date with the dataset (new experiences, changed weights).
  EvaluationPtr Refresh(const EvaluationPtr& e);

  // Drops cached evaluations that nothing else holds, when there are more than `limit`.
  void Trim(size_t limit);
  size_t cache_size() const { return cache_.size(); }
  void Clear() { cache_.clear(); }

  const Dataset& data() const { return data_; }
  const OutcomeParameters& parameters() const { return parameters_; }

 private:
  void Scan(RuleEvaluation& ev, size_t from, const Bitset* within);
  void FitOutcomes(RuleEvaluation& ev);

  const Dataset& data_;
  OutcomeParameters parameters_;
  PhaseProfile* profile_;
  FitCache fits_;
  std::unordered_map<std::string, std::shared_ptr<RuleEvaluation>> cache_;
};

using Clock = std::chrono::steady_clock;
inline double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

}  // namespace rulelab::learn
