// The learner: Pasula et al. (2007) rule learning in the six settings of the thesis
// (mode batch/incremental × reduction none/exact/abstract), in the style of ML libraries:
// parameters are a plain struct; Fit(experiences) learns from scratch; Update(experience)
// adds one experience and continues from the current rule set.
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
//  - reduction (reduction.h): exact or abstract duplicates of a stored experience add their
//    weight to it (`weighted`, the default) or are dropped (the thesis's unweighted variant).
//
// Not thread-safe; one learner per thread of work. Deterministic: the same parameters
// (seed included) and the same calls give the same rules and scores, bit for bit, and a
// learner restored from Save() continues exactly as the saved one would have.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/rng.h"
#include "engine/learn/multistart.h"
#include "engine/learn/reduction.h"
#include "engine/learn/search.h"

namespace rulelab::learn {

enum class LearningMode : uint8_t { kBatch, kIncremental };

struct IncrementalParameters {
  int full_search_interval = 10;  // focused searches between searches of every rule
  bool restart_on_doubling = true;  // also search from scratch when the experiences seen grow
  double restart_growth = 2.0;      // ... by this factor (2: when they double)
  size_t min_restart_size = 16;     // ... from this many on
};

struct LearnerParameters {
  LearningMode mode = LearningMode::kBatch;
  Reduction reduction = Reduction::kNone;
  bool weighted = true;              // keep duplicate counts as weights
  ScoreParameters score;             // α 0.5, p_min 1e-10, p_min_default 1e-11
  SearchParameters search;           // step cap 10000 operator applications
  OperatorParameters operators;      // rule language: operators.language
  MultiStartParameters multistart;   // every search from scratch: the best of this many starts
  IncrementalParameters incremental;
  double fit_tolerance = 1e-10;      // KKT tolerance of the probability fit (fit.h)
  double min_noise = 1e-6;           // floor of a learned rule's noise probability
  uint64_t seed = 1;                 // seeds the operator choice
  size_t max_cached_rules = 100000;  // rule evaluations kept between searches
};

// The six settings by the thesis's names: "batch", "incremental", "batch+exact",
// "batch+abstract", "incremental+exact", "incremental+abstract".
std::string SettingName(LearningMode mode, Reduction reduction);
std::optional<std::pair<LearningMode, Reduction>> ParseSetting(const std::string& name);
std::vector<std::string> AllSettingNames();

// Statistics of the last Fit or Update: per operator and per phase.
struct LearnStatistics {
  SearchStatistics search;
  PhaseProfile phases;
  double seconds = 0;
  bool searched_from_scratch = false;
};

// Everything a learner needs to continue exactly where it was (Save / Restore).
struct LearnerState {
  LearnerParameters parameters;
  std::vector<Experience> experiences;  // as stored: reduced, with weights
  uint64_t experiences_seen = 0;        // before reduction
  uint64_t updates = 0;
  uint64_t searches = 0;                // focused searches so far (incremental)
  size_t last_restart_size = 0;       // experiences seen at the last search from scratch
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

  // Learns from scratch on `experiences` (replacing anything learned before). On an error
  // (an experience that does not fit the vocabulary) nothing changes.
  Status Fit(const std::vector<Experience>& experiences);
  // Adds one experience and learns as the mode says. On an error nothing changes.
  Status Update(const Experience& experience);

  LearnerState Save() const;
  // REQUIRES: the vocabulary outlives the learner. Fails on a state that does not fit it.
  static Result<std::unique_ptr<Learner>> Restore(const Vocabulary& vocabulary, const LearnerState& state);

  const LearnerParameters& parameters() const { return parameters_; }
  const Vocabulary& vocabulary() const { return *vocabulary_; }
  // The current rule set, default rule parameters recomputed from the data.
  RuleSet rules() const;
  // The score of the rules on the stored experiences (with weights: on all experiences seen).
  double score() const;
  size_t experiences_stored() const { return data_->size(); }
  uint64_t experiences_seen() const { return seen_; }
  const LearnStatistics& statistics() const { return statistics_; }
  const Dataset& dataset() const { return *data_; }
  // The stored experiences with their weights (in storage order).
  std::vector<Experience> StoredExperiences() const { return stored_; }

 private:
  // Adds an experience to the store: where it landed, whether it is new, whether the data
  // changed at all (a dropped duplicate changes nothing).
  struct Stored {
    size_t index = 0;
    bool is_new = false;
    bool data_changed = false;
  };
  Result<Stored> Store(const Experience& e);
  bool ExplainedByOutcome(size_t index) const;
  void BeginStatistics();
  void EndStatistics(Clock::time_point t0);
  Hypothesis SearchFrom(Hypothesis start, const std::vector<uint32_t>* focus);
  Hypothesis SearchFromScratch();
  void Relearn(const Stored& stored);

  const Vocabulary* vocabulary_;
  LearnerParameters parameters_;
  Rng rng_;
  std::unique_ptr<Dataset> data_;
  std::unique_ptr<RuleEvaluator> evaluator_;
  std::unique_ptr<MultiStartSearch> multistart_;
  ExperienceIndex index_;
  std::vector<Experience> stored_;
  RuleSearch search_;
  Hypothesis hypothesis_;
  LearnStatistics statistics_;
  PhaseProfile profile_;
  uint64_t seen_ = 0;
  uint64_t updates_ = 0;
  uint64_t searches_ = 0;
  size_t last_restart_size_ = 0;
};

}  // namespace rulelab::learn
