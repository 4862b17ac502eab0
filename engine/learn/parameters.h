// The learner's parameters: plain structs with documented defaults, copied in when a learner
// is made (learner.h). Value types only; the machinery that reads them is private to
// engine/learn.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/logic/score.h"

namespace rulelab::learn {

// Batch relearns from scratch after each experience (the thesis's Algorithm 2); incremental
// continues from the current rules (Algorithm 3, as refined in learner.h).
enum class LearningMode : uint8_t { kBatch, kIncremental };

// Which duplicates of a stored experience are stored once, with a count (the thesis, §4.2):
// none, identical ones (exact), or isomorphic ones under a renaming of objects (abstract).
enum class Reduction : uint8_t { kNone, kExact, kAbstract };
const char* ReductionName(Reduction r);  // "none", "exact", "abstract"
std::optional<Reduction> ParseReduction(const std::string& name);

// The six settings by the thesis's names: "batch", "incremental", "batch+exact",
// "batch+abstract", "incremental+exact", "incremental+abstract".
std::string SettingName(LearningMode mode, Reduction reduction);
std::optional<std::pair<LearningMode, Reduction>> ParseSetting(const std::string& name);
std::vector<std::string> AllSettingNames();

// The rule languages the search may use (rule_language.h says what each admits): extended,
// rulelab's and the default, or prada, exactly libPRADA's candidate restrictions.
enum class RuleLanguage : uint8_t { kExtended, kPrada };
const char* RuleLanguageName(RuleLanguage language);  // "extended", "prada"
std::optional<RuleLanguage> ParseRuleLanguage(const std::string& name);

// The rule-set search (search.h; Pasula et al. 2007, Fig. 2).
struct SearchParameters {
  int max_steps = 10000;       // operator applications per search
  double success_bonus = 2.0;  // added to an operator's weight per recent success
  int success_window = 20;     // how many recent accepted steps count as recent
  int max_tier = 2;            // 1: the first tier of operators only
};

// The search operators (operators.h; Pasula et al. 2007, §5.2).
struct OperatorParameters {
  // ExplainExperiences names at most this many changed objects as deictic references
  // (libPRADA: none at all when 6 or more objects changed).
  int max_explain_references = 5;
  // ExplainExperiences includes negated literals over the objects in the first context.
  bool explain_negations = false;
  // ExplainExperiences trims its rule literal by literal (Pasula's step 4).
  bool explain_trim = true;
  // Which rules the operators may propose (rule_language.h).
  RuleLanguage language = RuleLanguage::kExtended;
};

// Every search from scratch is the best of several (multistart.h).
struct MultiStartParameters {
  int starts = 4;               // searches (1: the single search of Pasula et al.)
  bool curriculum = true;       // start 1 grows its rules on doubling prefixes of the data
  size_t curriculum_first = 8;  // ... from the first this many or more experiences
  int threads = 0;              // threads for the starts, the caller's included (0: one per core)
};

// What incremental learning searches, and when (learner.h).
struct IncrementalParameters {
  int full_search_interval = 10;  // focused searches between searches of every rule
  bool restart_on_doubling = true;  // also search from scratch when the experiences seen grow
  double restart_growth = 1.5;      // ... by this factor (2: when they double; 1.5 closes the gap
                                    // to batch, docs/benchmarks.md)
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

}  // namespace rulelab::learn
