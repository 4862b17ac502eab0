#include "engine/learn/hypothesis.h"

#include <algorithm>
#include <cmath>

namespace rulelab::learn {

double DefaultLogLikelihood(double changed, double unchanged, const ScoreParameters& p) {
  changed = std::max(0.0, changed);
  unchanged = std::max(0.0, unchanged);
  const double noise = DefaultNoiseProbability(changed, changed + unchanged);
  double ll = 0;
  if (changed > 0) ll += changed * std::log(noise * p.p_min_default);
  if (unchanged > 0) ll += unchanged * std::log((1 - noise) * kDefaultNoChangeFactor * p.p_min_default);
  return ll;
}

Hypothesis Hypothesis::Integrate(const std::vector<EvaluationPtr>& added) const {
  std::vector<EvaluationPtr> rules = rules_;
  for (const EvaluationPtr& a : added) {
    std::erase_if(rules, [&](const EvaluationPtr& r) { return r->coverage.Intersects(a->coverage); });
    rules.push_back(a);
  }
  return Hypothesis(std::move(rules));
}

Hypothesis Hypothesis::Without(size_t rule) const {
  std::vector<EvaluationPtr> rules = rules_;
  rules.erase(rules.begin() + static_cast<long>(rule));
  return Hypothesis(std::move(rules));
}

bool Hypothesis::HasOverlaps() const {
  for (size_t i = 0; i < rules_.size(); ++i) {
    for (size_t j = i + 1; j < rules_.size(); ++j) {
      if (rules_[i]->coverage.Intersects(rules_[j]->coverage)) return true;
    }
  }
  return false;
}

double Hypothesis::Score(const Dataset& data, const ScoreParameters& p) const {
  double ll = 0, changed = data.changed_weight(), unchanged = data.total_weight() - data.changed_weight();
  int penalty = 0;
  for (const EvaluationPtr& r : rules_) penalty += r->penalty;
  if (!HasOverlaps()) {
    for (const EvaluationPtr& r : rules_) {
      ll += r->log_likelihood;
      changed -= r->changed_weight;
      unchanged -= r->unchanged_weight;
    }
  } else {
    // Count covering rules per experience; experiences covered twice fall to the default rule.
    std::vector<uint8_t> count(data.size(), 0);
    for (const EvaluationPtr& r : rules_) {
      for (const auto& c : r->covered) count[c.index] = static_cast<uint8_t>(std::min(2, count[c.index] + 1));
    }
    for (const EvaluationPtr& r : rules_) {
      for (size_t k = 0; k < r->covered.size(); ++k) {
        const uint32_t i = r->covered[k].index;
        if (count[i] != 1) continue;
        const PreparedExperience& e = data.at(i);
        ll += e.weight * r->log_likelihoods[k];
        (e.changed() ? changed : unchanged) -= e.weight;
      }
    }
  }
  return ll + DefaultLogLikelihood(changed, unchanged, p) - p.alpha * penalty;
}

std::vector<uint32_t> Hypothesis::Uncovered(const Dataset& data) const {
  Bitset covered(data.size());
  for (const EvaluationPtr& r : rules_) {
    Bitset c = r->coverage;
    c.Resize(data.size());
    covered |= c;
  }
  std::vector<uint32_t> out;
  for (size_t i = 0; i < data.size(); ++i) {
    if (!covered.Test(i)) out.push_back(static_cast<uint32_t>(i));
  }
  return out;
}

std::vector<uint32_t> Hypothesis::Unexplained(const Dataset& data) const {
  std::vector<uint32_t> out = Uncovered(data);
  std::vector<uint32_t> noise;
  for (const EvaluationPtr& r : rules_) {
    for (size_t k = 0; k < r->covered.size(); ++k) {
      if (r->noise_only[k]) noise.push_back(r->covered[k].index);
    }
  }
  std::sort(noise.begin(), noise.end());
  noise.erase(std::unique(noise.begin(), noise.end()), noise.end());
  out.insert(out.end(), noise.begin(), noise.end());
  return out;
}

RuleSet Hypothesis::ToRuleSet(const Dataset& data) const {
  RuleSet rs;
  ToRuleSet(data, rs);
  return rs;
}

void Hypothesis::ToRuleSet(const Dataset& data, RuleSet& rs) const {
  rs.rules.resize(rules_.size());
  std::vector<uint8_t> count(data.size(), 0);
  for (size_t k = 0; k < rules_.size(); ++k) {
    const RuleEvaluation& r = *rules_[k];
    rs.rules[k] = r.rule;
    for (const auto& c : r.covered) count[c.index] = static_cast<uint8_t>(std::min(2, count[c.index] + 1));
  }
  double changed = 0, total = 0;
  for (size_t i = 0; i < data.size(); ++i) {
    if (count[i] == 1) continue;
    total += data.weight(i);
    if (data.at(i).changed()) changed += data.weight(i);
  }
  rs.default_noise_probability = DefaultNoiseProbability(changed, total);
}

}  // namespace rulelab::learn
