#include "engine/logic/score.h"

#include <algorithm>
#include <cmath>

namespace rulelab {

Result<PreparedExperience> Prepare(const Vocabulary& vocabulary, Experience experience) {
  experience.UnifyObjects();
  PreparedExperience p;
  p.action = experience.action;
  p.weight = experience.weight;
  p.change = Difference(experience.pre, experience.post);
  p.num_changes = p.change.size();
  RULELAB_ASSIGN_OR_RETURN(p.pre, Facts::Derive(vocabulary, experience.pre));
  RULELAB_ASSIGN_OR_RETURN(p.post, Facts::Primitives(vocabulary, experience.post));
  return p;
}

Result<std::vector<PreparedExperience>> PrepareAll(const Vocabulary& vocabulary,
                                                   const std::vector<Experience>& experiences) {
  std::vector<PreparedExperience> out;
  out.reserve(experiences.size());
  for (size_t i = 0; i < experiences.size(); ++i) {
    auto p = Prepare(vocabulary, experiences[i]);
    if (!p.ok()) return p.error().WithContext("experience " + std::to_string(i));
    out.push_back(std::move(p).value());
  }
  return out;
}

double DefaultNoiseProbability(double changed_weight, double total_weight) {
  if (total_weight <= 0) return 0.5;
  return std::clamp(changed_weight / total_weight, kDefaultNoiseMin, kDefaultNoiseMax);
}

double RuleLikelihood(const Rule& rule, const Binding& b, const PreparedExperience& e,
                      double p_min, int* first_outcome) {
  double p = rule.noise_probability * p_min;
  if (first_outcome) *first_outcome = -1;
  for (size_t o = 0; o < rule.outcomes.size(); ++o) {
    if (Explains(rule.outcomes[o], b, e.pre, e.post, e.num_changes)) {
      p += rule.outcomes[o].probability;
      if (first_outcome && *first_outcome < 0) *first_outcome = static_cast<int>(o);
    }
  }
  return p;
}

RuleSetScore ScoreRuleSet(const RuleSet& rules, const std::vector<PreparedExperience>& experiences,
                          const ScoreParameters& parameters) {
  RuleSetScore s;
  const size_t num_rules = rules.rules.size();
  s.covered_weight.assign(num_rules + 1, 0.0);
  s.covered_count.assign(num_rules + 1, 0);
  s.experiences.resize(experiences.size());
  std::vector<ContextMatcher> matchers;
  matchers.reserve(num_rules);
  for (const Rule& r : rules.rules) matchers.emplace_back(r);

  // Pass 1: coverage, and the likelihood under each uniquely covering rule.
  double default_weight = 0, default_changed = 0;
  for (size_t i = 0; i < experiences.size(); ++i) {
    const PreparedExperience& e = experiences[i];
    ExperienceScore& es = s.experiences[i];
    Binding binding;
    for (size_t r = 0; r < num_rules; ++r) {
      Binding b;
      if (matchers[r].Covers(e.pre, e.action, &b)) {
        if (es.num_covering++ == 0) {
          es.rule = static_cast<int>(r);
          binding = b;
        }
      }
    }
    if (es.num_covering != 1) {
      es.rule = -1;
      default_weight += e.weight;
      if (e.changed()) default_changed += e.weight;
      continue;
    }
    es.likelihood = RuleLikelihood(rules.rules[static_cast<size_t>(es.rule)], binding, e,
                                   parameters.p_min, &es.outcome);
  }
  // Pass 2: the default rule, whose parameters depend on all of its experiences.
  s.default_noise_probability = DefaultNoiseProbability(default_changed, default_weight);
  const double p_noise = s.default_noise_probability;
  for (size_t i = 0; i < experiences.size(); ++i) {
    const PreparedExperience& e = experiences[i];
    ExperienceScore& es = s.experiences[i];
    if (es.rule < 0) {
      es.outcome = e.changed() ? -1 : 0;
      es.likelihood = e.changed() ? p_noise * parameters.p_min_default
                                  : (1 - p_noise) * kDefaultNoChangeFactor * parameters.p_min_default;
    }
    es.log_likelihood = std::log(es.likelihood);
    s.log_likelihood += e.weight * es.log_likelihood;
    const size_t slot = es.rule < 0 ? num_rules : static_cast<size_t>(es.rule);
    s.covered_weight[slot] += e.weight;
    s.covered_count[slot] += 1;
  }
  int pen = 0;
  for (const Rule& r : rules.rules) pen += r.Penalty();
  s.penalty = parameters.alpha * pen;
  s.score = s.log_likelihood - s.penalty;
  return s;
}

}  // namespace rulelab
