#include "engine/logic/prediction.h"

#include <cmath>

namespace rulelab {

const State* Prediction::MostLikely() const {
  const State* best = nullptr;
  double p = -1;
  for (const auto& [s, q] : successors) {
    if (q > p) {
      p = q;
      best = &s;
    }
  }
  return best;
}

bool Prediction::Contains(const State& s) const {
  for (const auto& [t, q] : successors) {
    if (t == s) return true;
  }
  return false;
}

double Prediction::Probability(const State& s) const {
  for (const auto& [t, q] : successors) {
    if (t == s) return q;
  }
  return 0;
}

namespace {

void AddSuccessor(Prediction& p, State s, double q) {
  for (auto& [t, r] : p.successors) {
    if (t == s) {
      r += q;
      return;
    }
  }
  p.successors.emplace_back(std::move(s), q);
}

}  // namespace

Prediction Predict(const RuleSet& rules, const State& pre, const Facts& facts, const GroundAtom& action) {
  Prediction p;
  int covering = 0;
  Binding binding;
  for (size_t r = 0; r < rules.rules.size(); ++r) {
    Binding b;
    if (ContextMatcher(rules.rules[r]).Covers(facts, action, &b)) {
      if (covering++ == 0) {
        p.rule = static_cast<int>(r);
        binding = b;
      }
    }
  }
  if (covering != 1) {
    p.rule = -1;
    p.noise = rules.default_noise_probability;
    AddSuccessor(p, pre, 1 - rules.default_noise_probability);
    return p;
  }
  const Rule& rule = rules.rules[static_cast<size_t>(p.rule)];
  for (const Outcome& o : rule.outcomes) AddSuccessor(p, ApplyOutcome(pre, facts, o, binding), o.probability);
  p.noise = rule.noise_probability;
  return p;
}

Result<Prediction> Predict(const Vocabulary& v, const RuleSet& rules, const State& pre, const GroundAtom& action) {
  State s = pre;
  for (int i = 0; i < action.arity; ++i) s.AddObject(action.args[static_cast<size_t>(i)]);
  RULELAB_ASSIGN_OR_RETURN(Facts facts, Facts::Derive(v, s));
  return Predict(rules, s, facts, action);
}

double VariationalDistance(const Prediction& p, const Prediction& q) {
  double d = std::fabs(p.noise - q.noise);
  for (const auto& [s, a] : p.successors) d += std::fabs(a - q.Probability(s));
  for (const auto& [s, b] : q.successors) {
    if (!p.Contains(s)) d += b;
  }
  return 0.5 * d;
}

Result<double> MeanVariationalDistance(const Vocabulary& v, const RuleSet& p, const RuleSet& q,
                                       const std::vector<Experience>& experiences) {
  if (experiences.empty()) return 0.0;
  double total = 0;
  for (const Experience& e : experiences) {
    RULELAB_ASSIGN_OR_RETURN(Prediction a, Predict(v, p, e.pre, e.action));
    RULELAB_ASSIGN_OR_RETURN(Prediction b, Predict(v, q, e.pre, e.action));
    total += VariationalDistance(a, b);
  }
  return total / static_cast<double>(experiences.size());
}

Result<HeldOutEvaluation> EvaluateHeldOut(const Vocabulary& v, const RuleSet& rules,
                                          const std::vector<Experience>& experiences, const ScoreParameters& p) {
  HeldOutEvaluation out;
  out.experiences = experiences.size();
  if (experiences.empty()) return out;
  std::vector<ContextMatcher> matchers;
  for (const Rule& r : rules.rules) matchers.emplace_back(r);
  double ll = 0;
  size_t right = 0;
  for (size_t i = 0; i < experiences.size(); ++i) {
    RULELAB_ASSIGN_OR_RETURN(PreparedExperience e, Prepare(v, experiences[i]));
    Experience unified = experiences[i];
    unified.UnifyObjects();
    int covering = 0;
    size_t rule = 0;
    Binding binding;
    for (size_t r = 0; r < matchers.size(); ++r) {
      Binding b;
      if (matchers[r].Covers(e.pre, e.action, &b) && covering++ == 0) {
        rule = r;
        binding = b;
      }
    }
    double likelihood;
    if (covering == 1) {
      ++out.covered_by_rules;
      likelihood = RuleLikelihood(rules.rules[rule], binding, e, p.p_min);
    } else {
      const double noise = rules.default_noise_probability;
      likelihood = e.changed() ? noise * p.p_min_default : (1 - noise) * kDefaultNoChangeFactor * p.p_min_default;
    }
    ll += std::log(likelihood);
    const Prediction prediction = Predict(rules, unified.pre, e.pre, e.action);
    const State* best = prediction.MostLikely();
    if (best && best->atoms() == unified.post.atoms() && best->values() == unified.post.values()) ++right;
  }
  out.mean_log_likelihood = ll / static_cast<double>(experiences.size());
  out.accuracy = static_cast<double>(right) / static_cast<double>(experiences.size());
  return out;
}

}  // namespace rulelab
