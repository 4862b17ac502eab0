// The score of a rule set on a weighted experience set (Pasula et al. 2007, §5.1;
// docs/design.md §2.3 and §2.5):
//
//   S(R) = Σ_e w_e · log P(s'_e | s_e, a_e, R)  −  α · Σ_r PEN(r)
//
// A rule that uniquely covers e gives P = Σ_{outcomes explaining e} p_o + p_noise · p_min.
// Experiences covered by no rule or by two or more fall to the default rule, whose noise
// probability is the weighted fraction of them that changed, clamped to [0.05, 0.95]
// (0.5 when it has none); it gives P = p_nochange · 100 · p_min_default for an unchanged
// state and p_noise · p_min_default otherwise. These are libPRADA's semantics; the
// reference data's scores reproduce to 1e-6 (tests/engine/logic/score_test.cpp).
//
// ScoreRuleSet is the slow, obviously correct reference: the learner's incremental scorer
// is tested against it.
#pragma once

#include <vector>

#include "engine/logic/coverage.h"
#include "engine/logic/facts.h"
#include "engine/logic/rule.h"

namespace rulelab {

struct ScoreParameters {
  double alpha = 0.5;             // weight of the complexity penalty per literal
  double p_min = 1e-10;           // likelihood of any change under a rule's noise outcome
  double p_min_default = 1e-11;   // the same under the default rule's noise outcome
};

// Clamp bounds and the no-change factor of the default rule (libPRADA's constants).
inline constexpr double kDefaultNoiseMin = 0.05;
inline constexpr double kDefaultNoiseMax = 0.95;
inline constexpr double kDefaultNoChangeFactor = 100.0;

// An experience in the indexed form reasoning needs: derived pre-state facts, primitive
// post-state facts over the same object indices, and the size of the primitive change.
struct PreparedExperience {
  GroundAtom action;
  Facts pre;
  Facts post;
  StateChange change;  // the primitive changes, from which outcomes are proposed
  size_t num_changes = 0;
  double weight = 1.0;
  bool changed() const { return num_changes > 0; }
};

// REQUIRES: the vocabulary outlives the result. Unifies the object sets of pre and post.
Result<PreparedExperience> Prepare(const Vocabulary& vocabulary, Experience experience);
Result<std::vector<PreparedExperience>> PrepareAll(const Vocabulary& vocabulary,
                                                   const std::vector<Experience>& experiences);

// The default rule's noise probability for the given (weighted) changed / total weights.
double DefaultNoiseProbability(double changed_weight, double total_weight);

// Per experience: which rule took it, and its likelihood.
struct ExperienceScore {
  int rule = -1;              // index into RuleSet::rules, or -1 for the default rule
  int num_covering = 0;       // non-default rules that cover it
  int outcome = -1;           // first explaining outcome; -1: only noise explains it
  double likelihood = 0;
  double log_likelihood = 0;  // unweighted
};

struct RuleSetScore {
  double score = 0;
  double log_likelihood = 0;  // weighted sum
  double penalty = 0;         // α · Σ PEN(r)
  double default_noise_probability = 0.5;
  std::vector<double> covered_weight;   // per rule; the default rule last
  std::vector<int> covered_count;       // per rule; the default rule last
  std::vector<ExperienceScore> experiences;
};

RuleSetScore ScoreRuleSet(const RuleSet& rules, const std::vector<PreparedExperience>& experiences,
                          const ScoreParameters& parameters);

// The likelihood one covering rule gives one experience under binding `b`.
double RuleLikelihood(const Rule& rule, const Binding& b, const PreparedExperience& e,
                      double p_min, int* first_outcome = nullptr);

}  // namespace rulelab
