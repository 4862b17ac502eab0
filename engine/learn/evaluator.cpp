#include "engine/learn/evaluator.h"

#include <cmath>

#include "engine/learn/rule_edit.h"

namespace rulelab::learn {

void RuleEvaluator::Scan(RuleEvaluation& ev, size_t from, const Bitset* within) {
  const auto t0 = Clock::now();
  const size_t n = data_.size();
  ev.coverage.Resize(n);
  ev.matched.Resize(n);
  const ContextMatcher matcher(ev.rule);
  for (uint32_t i : data_.WithAction(ev.rule.action.symbol)) {
    if (i < from) continue;
    if (within && i < within->size() && !within->Test(i)) continue;
    const PreparedExperience& e = data_.at(i);
    Binding b;
    ++profile_->coverage_tests;
    const auto m = matcher.Classify(e.pre, e.action, &b);
    if (m == ContextMatcher::Match::kNone) continue;
    ev.matched.Set(i);
    if (m == ContextMatcher::Match::kAmbiguous) ++ev.ambiguous;
    if (m != ContextMatcher::Match::kCovers) continue;
    ev.coverage.Set(i);
    ev.covered.push_back({i, b});
  }
  ev.scanned = n;
  profile_->coverage_seconds += SecondsSince(t0);
}

void RuleEvaluator::FitOutcomes(RuleEvaluation& ev) {
  const auto t0 = Clock::now();
  OutcomeModel model = LearnOutcomes(ev.rule, data_, ev.covered, parameters_);
  ev.rule.outcomes = std::move(model.outcomes);
  ev.rule.noise_probability = model.noise;
  ev.penalty = ev.rule.Penalty();
  ev.log_likelihoods.resize(ev.covered.size());
  ev.noise_only.assign(ev.covered.size(), false);
  ev.log_likelihood = 0;
  ev.changed_weight = ev.unchanged_weight = 0;
  for (size_t k = 0; k < ev.covered.size(); ++k) {
    const PreparedExperience& e = data_.at(ev.covered[k].index);
    int outcome = -1;
    const double ll = std::log(RuleLikelihood(ev.rule, ev.covered[k].binding, e, parameters_.p_min, &outcome));
    ev.log_likelihoods[k] = ll;
    ev.noise_only[k] = outcome < 0;
    ev.log_likelihood += e.weight * ll;
    (e.changed() ? ev.changed_weight : ev.unchanged_weight) += e.weight;
  }
  ev.epoch = data_.epoch();
  profile_->fitting_seconds += model.fit_seconds;
  profile_->outcome_seconds += SecondsSince(t0);
}

EvaluationPtr RuleEvaluator::Evaluate(Rule rule, const Bitset* within) {
  Normalize(rule);
  std::string key = ContextKey(rule);
  auto it = cache_.find(key);
  if (it != cache_.end()) {
    ++profile_->cache_hits;
    EvaluationPtr fresh = Refresh(it->second);
    return fresh && !fresh->covered.empty() ? fresh : nullptr;
  }
  auto ev = std::make_shared<RuleEvaluation>();
  ev->rule = std::move(rule);
  ++profile_->rules_evaluated;
  Scan(*ev, 0, within);
  if (!ev->covered.empty()) FitOutcomes(*ev);
  cache_.emplace(std::move(key), ev);
  return ev->covered.empty() ? nullptr : ev;
}

EvaluationPtr RuleEvaluator::Refresh(const EvaluationPtr& e) {
  if (e->scanned == data_.size() && e->epoch == data_.epoch()) return e;
  // Cached entries are owned by the cache; update the one behind `e` in place when it is
  // ours, so every holder sees the same, current evaluation.
  auto it = cache_.find(ContextKey(e->rule));
  std::shared_ptr<RuleEvaluation> ev;
  if (it != cache_.end() && it->second.get() == e.get()) {
    ev = it->second;
  } else {
    ev = std::make_shared<RuleEvaluation>(*e);
  }
  const size_t before = ev->covered.size();
  Scan(*ev, ev->scanned, nullptr);
  if (ev->covered.size() != before || ev->epoch != data_.epoch() || ev->covered.empty()) {
    if (!ev->covered.empty()) FitOutcomes(*ev);
  }
  ev->epoch = data_.epoch();
  return ev;
}

void RuleEvaluator::Trim(size_t limit) {
  if (cache_.size() <= limit) return;
  std::erase_if(cache_, [](const auto& kv) { return kv.second.use_count() == 1; });
}

}  // namespace rulelab::learn
