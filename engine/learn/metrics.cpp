#include "engine/learn/metrics.h"

#include <cmath>

namespace rulelab::learn {

double VariationalDistanceToTruth(const Prediction& truth, const Prediction& learned) {
  double d = 0, unnamed = truth.noise;
  for (const auto& [s, q] : learned.successors) d += std::fabs(truth.Probability(s) - q);
  for (const auto& [s, p] : truth.successors) {
    if (!learned.Contains(s)) unnamed += p;
  }
  return 0.5 * (d + std::fabs(unnamed - learned.noise));
}

Result<HeldOutMetrics> HeldOutMetrics::Make(const Vocabulary& vocabulary, const std::vector<Experience>& held_out,
                                            const TrueDistribution& truth, const ScoreParameters& score) {
  HeldOutMetrics m;
  m.vocabulary_ = &vocabulary;
  m.score_ = score;
  m.has_truth_ = static_cast<bool>(truth);
  m.items_.reserve(held_out.size());
  for (size_t i = 0; i < held_out.size(); ++i) {
    Experience e = held_out[i];
    e.UnifyObjects();
    Item item;
    item.pre = e.pre;
    auto prepared = Prepare(vocabulary, std::move(e));
    if (!prepared.ok()) return prepared.error().WithContext("held-out experience " + std::to_string(i));
    item.prepared = std::move(prepared).value();
    if (truth) {
      auto t = truth(item.pre, item.prepared.action);
      if (!t.ok()) return t.error().WithContext("held-out experience " + std::to_string(i));
      item.truth = std::move(t).value();
    }
    m.items_.push_back(std::move(item));
  }
  return m;
}

LearningMetrics HeldOutMetrics::Evaluate(const RuleSet& rules) const {
  LearningMetrics out;
  out.experiences = items_.size();
  if (items_.empty()) {
    if (has_truth_) out.variational_distance = 0.0;
    return out;
  }
  std::vector<ContextMatcher> matchers;
  matchers.reserve(rules.rules.size());
  for (const Rule& r : rules.rules) matchers.emplace_back(r);
  double ll = 0, vd = 0;
  for (const Item& item : items_) {
    const PreparedExperience& e = item.prepared;
    int covering = 0;
    size_t rule = 0;
    Binding binding;
    for (size_t r = 0; r < matchers.size() && covering < 2; ++r) {
      Binding b;
      if (matchers[r].Covers(e.pre, e.action, &b) && covering++ == 0) {
        rule = r;
        binding = b;
      }
    }
    double likelihood;
    if (covering == 1) {
      likelihood = RuleLikelihood(rules.rules[rule], binding, e, score_.p_min);
    } else {
      const double noise = rules.default_noise_probability;
      likelihood = e.changed() ? noise * score_.p_min_default
                               : (1 - noise) * kDefaultNoChangeFactor * score_.p_min_default;
    }
    ll += std::log(likelihood);
    if (has_truth_) vd += VariationalDistanceToTruth(item.truth, Predict(rules, item.pre, e.pre, e.action));
  }
  const double n = static_cast<double>(items_.size());
  out.held_out_log_likelihood = ll / n;
  if (has_truth_) out.variational_distance = vd / n;
  return out;
}

}  // namespace rulelab::learn
