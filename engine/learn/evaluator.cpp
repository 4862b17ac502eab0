#include "engine/learn/evaluator.h"

#include <array>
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
  OutcomeModel model = LearnOutcomes(ev.rule, data_, ev.covered, parameters_, &fits_);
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

EvaluationPtr RuleEvaluator::Specialize(const RuleEvaluation& parent, const Literal& literal) {
  return Specialize(parent, std::span<const Literal>(&literal, 1));
}

EvaluationPtr RuleEvaluator::Specialize(const RuleEvaluation& parent, std::span<const Literal> literals) {
  const Rule& base = parent.rule;
  // Variables of the literals that the parent does not have.
  int fresh = -1, num_fresh = 0;
  bool function_literal = false;
  const std::array<bool, kMaxVariables> used = UsedVariables(base);
  for (const Literal& literal : literals) {
    function_literal = function_literal || literal.is_function_literal();
    for (int i = 0; i < literal.arity; ++i) {
      const Term t = literal.args[static_cast<size_t>(i)];
      if (t.is_var() && !used[static_cast<size_t>(t.var())] && t.var() != fresh) {
        fresh = t.var();
        ++num_fresh;
      }
    }
  }
  Rule rule;  // the action and context: Normalize would drop the outcomes
  rule.action = base.action;
  rule.context.reserve(base.context.size() + literals.size());
  rule.context = base.context;
  rule.context.insert(rule.context.end(), literals.begin(), literals.end());
  if (parent.ambiguous > 0 || num_fresh > 1 || parent.scanned != data_.size() || (function_literal && fresh >= 0)) {
    return Evaluate(std::move(rule), &parent.matched);
  }
  std::array<int, kMaxVariables> renamed;
  Normalize(rule, &renamed);
  std::string key = ContextKey(rule);
  if (auto it = cache_.find(key); it != cache_.end()) {
    ++profile_->cache_hits;
    EvaluationPtr fresh_ev = Refresh(it->second);
    return fresh_ev && !fresh_ev->covered.empty() ? fresh_ev : nullptr;
  }
  const auto t0 = Clock::now();
  auto ev = std::make_shared<RuleEvaluation>();
  ev->rule = std::move(rule);
  ++profile_->rules_evaluated;
  const size_t n = data_.size();
  ev->coverage.Resize(n);
  ev->matched = parent.matched;
  ev->matched.Resize(n);
  int idx[kMaxArity];
  // Whether every added literal holds under `b`.
  auto all_hold = [&](const PreparedExperience& e, const Binding& b) {
    for (const Literal& literal : literals) {
      const bool holds = literal.is_function_literal()
                             ? ComparisonHolds(e.pre, literal, b)
                             : (ResolveArgs(e.pre, literal, b, idx) && e.pre.Holds(literal.symbol, idx)) ==
                                   (literal.relation == Relation::kTrue);
      if (!holds) return false;
    }
    return true;
  };
  for (const CoveredExperience& c : parent.covered) {
    const PreparedExperience& e = data_.at(c.index);
    ++profile_->coverage_tests;
    Binding b = c.binding;
    bool keep = false;
    if (fresh < 0) {
      keep = all_hold(e, b);
    } else {
      // The new reference must have exactly one object (not an action argument).
      ContextMatcher::ActionObjects action_objects;
      for (int i = 0; i < e.action.arity; ++i) {
        const int local = e.pre.IndexOf(e.action.args[static_cast<size_t>(i)]);
        if (local >= 0) action_objects.local[static_cast<size_t>(action_objects.count++)] = local;
      }
      int found = 0, found_object = -1;
      for (int o = 0; o < e.pre.num_objects() && found < 2; ++o) {
        if (action_objects.Contains(o)) continue;
        b.object[static_cast<size_t>(fresh)] = static_cast<int16_t>(o);
        if (all_hold(e, b)) {
          ++found;
          found_object = o;
        }
      }
      if (found == 0) ev->matched.Reset(c.index);
      if (found > 1) ++ev->ambiguous;
      keep = found == 1;
      b.object[static_cast<size_t>(fresh)] = static_cast<int16_t>(found_object);
    }
    if (!keep) {
      if (fresh < 0 && !function_literal) ev->matched.Reset(c.index);
      continue;
    }
    // Translate the binding to the normalised variable numbering.
    Binding nb;
    for (int v = 0; v < kMaxVariables; ++v) {
      if (renamed[static_cast<size_t>(v)] >= 0) nb.object[static_cast<size_t>(renamed[static_cast<size_t>(v)])] = b.object[static_cast<size_t>(v)];
    }
    ev->coverage.Set(c.index);
    ev->covered.push_back({c.index, nb});
  }
  // Experiences the parent matched without covering may match the new rule too (a failing
  // comparison stays failing, but a new reference there might be ambiguous): count them as
  // possibly ambiguous when a reference was added.
  if (fresh >= 0) {
    Bitset others = parent.matched;
    others.AndNot(parent.coverage);
    ev->ambiguous += others.Count();
  }
  ev->scanned = n;
  profile_->coverage_seconds += SecondsSince(t0);
  if (!ev->covered.empty()) FitOutcomes(*ev);
  cache_.emplace(std::move(key), ev);
  return ev->covered.empty() ? nullptr : ev;
}

EvaluationPtr RuleEvaluator::Refresh(const EvaluationPtr& e) {
  if (e->scanned == data_.size() && e->epoch == data_.epoch()) return e;
  if (e->scanned == data_.size() && !data_.WeightsChangedSince(e->epoch, e->coverage)) {
    // Only experiences it does not cover changed weight: the fit still holds.
    e->epoch = data_.epoch();
    return e;
  }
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
  const bool reweighted = data_.WeightsChangedSince(ev->epoch, ev->coverage);
  if ((ev->covered.size() != before || reweighted) && !ev->covered.empty()) FitOutcomes(*ev);
  ev->epoch = data_.epoch();
  return ev;
}

void RuleEvaluator::Trim(size_t limit) {
  if (cache_.size() <= limit) return;
  std::erase_if(cache_, [](const auto& kv) { return kv.second.use_count() == 1; });
}

}  // namespace rulelab::learn
