// The learner: Pasula et al. (2007) rule learning in the six settings of the thesis
// (mode batch/incremental × reduction none/exact/abstract), in the style of ML libraries:
// parameters are a plain struct; Fit(experiences) learns from scratch; Update(experience)
// adds one experience and continues from the current rule set.
//
// Not thread-safe; one learner per thread of work. Deterministic: the same parameters
// (seed included) and the same calls give the same rules and scores, bit for bit.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/rng.h"
#include "engine/learn/search.h"

namespace rulelab::learn {

struct LearnerParameters {
  ScoreParameters score;             // α 0.5, p_min 1e-10, p_min_default 1e-11
  SearchParameters search;           // step cap 10000 operator applications
  OperatorParameters operators;
  double fit_tolerance = 1e-10;      // KKT tolerance of the probability fit (fit.h)
  double min_noise = 1e-6;           // floor of a learned rule's noise probability
  uint64_t seed = 1;                 // seeds the operator choice
  size_t max_cached_rules = 100000;  // rule evaluations kept between searches
};

// Statistics of the last Fit or Update: per operator and per phase.
struct LearnStatistics {
  SearchStatistics search;
  PhaseProfile phases;
  double seconds = 0;
};

class Learner {
 public:
  // REQUIRES: the vocabulary outlives the learner.
  Learner(const Vocabulary& vocabulary, LearnerParameters parameters);
  ~Learner();
  Learner(const Learner&) = delete;
  Learner& operator=(const Learner&) = delete;

  // Learns from scratch on `experiences` (replacing anything learned before).
  Status Fit(const std::vector<Experience>& experiences);

  const LearnerParameters& parameters() const { return parameters_; }
  const Vocabulary& vocabulary() const { return *vocabulary_; }
  // The current rule set, default rule parameters recomputed from the data.
  RuleSet rules() const;
  double score() const;
  size_t num_experiences() const;
  const LearnStatistics& statistics() const { return statistics_; }
  const Dataset& dataset() const { return *data_; }

 private:
  void Search(bool from_scratch);

  const Vocabulary* vocabulary_;
  LearnerParameters parameters_;
  Rng rng_;
  std::unique_ptr<Dataset> data_;
  std::unique_ptr<RuleEvaluator> evaluator_;
  RuleSearch search_;
  Hypothesis hypothesis_;
  LearnStatistics statistics_;
  PhaseProfile profile_;
};

}  // namespace rulelab::learn
