// The learner: Pasula et al. (2007) rule learning in the six settings of the thesis
// (mode batch/incremental × reduction none/exact/abstract), in the style of ML libraries:
// parameters are a plain struct (parameters.h); Fit(experiences) learns from scratch;
// Update(experience) adds one experience and continues from the current rule set. Both
// return a LearnReport: the rules, which of them are new, the score, the counts and what
// the call cost.
//
//  - batch (the thesis's Algorithm 2): after each new experience the rule set is searched for
//    again from the default rule alone, with the generator reseeded, so the rules after
//    Update equal those of Fit on the same experiences;
//  - incremental (Algorithm 3): the search starts from the current rule set. The thesis's
//    version fell behind batch because the old rule set biases the search; rulelab's
//    (a) searches only when the experience says something new: it was not stored before, or
//        no outcome of its covering rule explains it and its count has just reached a power
//        of two (more evidence may now pay for a rule). Any other duplicate only refits the
//        probabilities of the rules covering it;
//    (b) that search is focused: ExplainExperiences on the new experience and the other
//        operators on the rules of its action;
//    (c) every `full_search_interval` such searches, one with every operator on every rule;
//    (d) whenever the number of experiences seen doubles, also a search from scratch,
//        keeping the better of the two rule sets.
//  - reduction (the thesis, §4.2): exact or abstract duplicates of a stored experience add
//    their weight to it (`weighted`, the default) or are dropped (the thesis's unweighted
//    variant).
//
// The search machinery (dataset, evaluator, operators, search, reduction) is private to
// engine/learn; users include this header and the value types it names.
//
// Not thread-safe; one learner per thread of work. Deterministic: the same parameters
// (seed included) and the same calls give the same rules and scores, bit for bit, and a
// learner restored from Save() continues exactly as the saved one would have.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/core/result.h"
#include "engine/core/rng.h"
#include "engine/learn/parameters.h"
#include "engine/learn/statistics.h"
#include "engine/logic/rule.h"
#include "engine/logic/state.h"

namespace rulelab::learn {

// What the learner knows after a Fit or Update. A value; the learner keeps its own (report()).
struct LearnReport {
  RuleSet rules;  // the current rule set, the default rule's parameters recomputed from the data
  // Indices into rules.rules of the rules that are new or changed: no rule of the rule set
  // before the call has the same action, context and outcome changes (probabilities aside).
  std::vector<int> changed_rules;
  double score = 0;  // of `rules` on the stored experiences (with weights: on all seen)
  // The score's two parts (score.h): score = log_likelihood - penalty. The log-likelihood is a
  // sum over the experiences seen, so it falls as they accumulate; divided by
  // experiences_seen it is the mean per experience, comparable across steps.
  double log_likelihood = 0;
  double penalty = 0;  // α · Σ PEN(r)
  // Per rule of `rules`: the experiences seen that it covers (duplicates counted with their
  // weight; rules that overlap each count the shared ones). The default rule is not listed.
  std::vector<double> covered;
  uint64_t experiences_seen = 0;   // before reduction
  size_t experiences_stored = 0;   // after reduction
  LearnStatistics statistics;      // of the call
};

// Everything a learner needs to continue exactly where it was (Save / Restore).
struct LearnerState {
  LearnerParameters parameters;
  std::vector<Experience> experiences;  // as stored: reduced, with weights
  uint64_t experiences_seen = 0;        // before reduction
  uint64_t updates = 0;
  uint64_t searches = 0;                // focused searches so far (incremental)
  size_t last_restart_size = 0;         // experiences seen at the last search from scratch
  std::vector<Rule> rules;              // the current rules' actions and contexts, in order
  Rng::State rng{};
};

class Learner {
 public:
  // REQUIRES: the vocabulary outlives the learner.
  Learner(const Vocabulary& vocabulary, LearnerParameters parameters);
  ~Learner();
  Learner(const Learner&) = delete;
  Learner& operator=(const Learner&) = delete;

  // Learns from scratch on `experiences` (replacing anything learned before); the report's
  // changed rules are those not in the rule set before. On an error (an experience that does
  // not fit the vocabulary, named by its index) nothing changes.
  Result<LearnReport> Fit(const std::vector<Experience>& experiences);
  // Adds one experience and learns as the mode says. On an error nothing changes.
  Result<LearnReport> Update(const Experience& experience);

  LearnerState Save() const;
  // REQUIRES: the vocabulary outlives the learner. Fails on a state that does not fit it.
  // The restored learner's report() has its rules, score and counts; no changed rules and
  // no statistics (nothing was learned).
  static Result<std::unique_ptr<Learner>> Restore(const Vocabulary& vocabulary, const LearnerState& state);

  const LearnerParameters& parameters() const;
  const Vocabulary& vocabulary() const;
  // The report of the last successful Fit or Update (fresh: no rules; restored: see Restore).
  // References returned here stay valid until the next Fit or Update.
  const LearnReport& report() const;
  const RuleSet& rules() const { return report().rules; }
  double score() const { return report().score; }
  uint64_t experiences_seen() const { return report().experiences_seen; }
  size_t experiences_stored() const { return report().experiences_stored; }
  // The stored experiences with their weights (in storage order).
  const std::vector<Experience>& StoredExperiences() const;

 private:
  struct Impl;  // the experience store, the search and its state (learner.cpp)
  std::unique_ptr<Impl> impl_;
};

}  // namespace rulelab::learn
