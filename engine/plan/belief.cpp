#include "engine/plan/belief.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/tuples.h"
#include "engine/plan/compiled_body.h"
#include "engine/plan/symbols.h"

namespace rulelab::plan {

namespace {

double ClampToRange(const Symbol& s, double v) {
  if (s.range != SymbolRange::kIntegerSet || s.range_values.empty()) return v;
  const auto [lo, hi] = std::minmax_element(s.range_values.begin(), s.range_values.end());
  return std::clamp(v, static_cast<double>(*lo), static_cast<double>(*hi));
}

// A definition body over beliefs, by levels of free variables as Facts evaluates it.
class BodyBelief {
 public:
  BodyBelief(const CompiledBody& body, int num_objects, const Belief& b) : c_(body), n_(num_objects), b_(b) {}
  int* vars() { return vars_; }

  double Exists(int level) {
    const double p = LevelProbability(level);
    if (p == 0 || level == c_.num_free) return p;
    double none = 1;
    int& v = vars_[c_.arity + level];
    for (v = 0; v < n_ && none > 0; ++v) none *= 1 - Exists(level + 1);
    return p * (1 - none);
  }
  double All(int level) {
    double p = LevelProbability(level);
    if (p == 0 || level == c_.num_free) return p;
    int& v = vars_[c_.arity + level];
    for (v = 0; v < n_ && p > 0; ++v) p *= All(level + 1);
    return p;
  }
  double Count(int level) {
    const double p = LevelProbability(level);
    if (p == 0 || level == c_.num_free) return p;
    double total = 0;
    int& v = vars_[c_.arity + level];
    for (v = 0; v < n_; ++v) total += Count(level + 1);
    return p * total;
  }

 private:
  double LevelProbability(int level) const {
    double p = 1;
    for (const CompiledLiteral& l : c_.at_level[static_cast<size_t>(level)]) {
      const double q = b_[l.Index(vars_)];
      p *= l.positive ? q : 1 - q;
      if (p == 0) return 0;
    }
    return p;
  }

  const CompiledBody& c_;
  int n_;
  const Belief& b_;
  int vars_[kMaxVariables] = {};
};

}  // namespace

BeliefProgram::BeliefProgram(const GroundModel& model, const Task& task, Scope scope) : model_(&model), task_(task) {
  const Vocabulary& v = model.vocabulary();
  std::vector<SymbolId> roots = TaskSymbols(task);
  for (const GroundRule& g : model.rules()) {
    for (const GroundLiteral& l : g.context) roots.push_back(l.symbol);
    for (const GroundLiteral& l : g.comparisons) roots.push_back(l.symbol);
  }
  const std::vector<bool> needed = WithDependencies(v, roots);
  for (SymbolId s : v.derivation_order()) {
    if (!needed[s] && scope == Scope::kNeeded) continue;
    derive_.push_back(s);
    if (v.at(s).kind == SymbolKind::kConjunction || v.at(s).kind == SymbolKind::kCount) bodies_.emplace_back(model, s);
  }
  if (task.kind == TaskKind::kMaximize) {
    if (auto i = model.Index(task.function)) {
      function_ = *i;
      const TableLayout& t = model.table(task.function.symbol);
      function_defined_ = t.defined + (*i - t.base);
    }
  } else {
    for (const GoalLiteral& l : task.literals) {
      if (auto i = model.Index(l.atom)) literals_.push_back({*i, l.positive});
    }
  }
}

Belief BeliefProgram::FromState(const State& state) const {
  const GroundModel& m = *model_;
  Belief b(m.belief_size(), 0.0);
  for (const GroundAtom& a : state.atoms()) {
    if (auto i = m.Index(a)) b[*i] = 1;
  }
  for (const FunctionValue& f : state.values()) {
    if (auto i = m.Index(f.atom)) {
      const TableLayout& t = m.table(f.atom.symbol);
      b[*i] = f.value;
      b[t.defined + (*i - t.base)] = 1;
    }
  }
  Derive(b);
  return b;
}

void BeliefProgram::Derive(Belief& b) const {
  const Vocabulary& v = model_->vocabulary();
  std::vector<SymbolId> most_likely;
  size_t body = 0;
  for (SymbolId s : derive_) {
    switch (v.at(s).kind) {
      case SymbolKind::kConjunction:
      case SymbolKind::kCount: DeriveConjunction(bodies_[body++], b); break;
      case SymbolKind::kTransClosure: DeriveTransClosure(s, b); break;
      case SymbolKind::kSum:
      case SymbolKind::kAvg:
      case SymbolKind::kMax: DeriveAggregate(s, b); break;
      case SymbolKind::kFunctionDifference: most_likely.push_back(s); break;
      default: break;
    }
  }
  if (!most_likely.empty()) DeriveOnMostLikely(most_likely, b);
}

void BeliefProgram::DeriveConjunction(const CompiledBody& c, Belief& b) const {
  const Symbol& sym = model_->vocabulary().at(c.symbol);
  const TableLayout& t = model_->table(c.symbol);
  BodyBelief body(c, model_->num_objects(), b);
  uint32_t k = 0;
  const bool count = sym.kind == SymbolKind::kCount, all = sym.definition.quantifier == Quantifier::kAll;
  ForEachTuple(model_->num_objects(), sym.arity, [&](const int* idx) {
    std::copy(idx, idx + sym.arity, body.vars());
    if (count) {
      b[t.base + k] = body.Count(0);
      b[t.defined + k] = 1;
    } else {
      b[t.base + k] = all ? body.All(0) : body.Exists(0);
    }
    ++k;
  });
}

void BeliefProgram::DeriveTransClosure(SymbolId s, Belief& b) const {
  const Symbol& sym = model_->vocabulary().at(s);
  const uint32_t base = model_->table(sym.definition.base).base;
  const uint32_t out = model_->table(s).base;
  const size_t n = static_cast<size_t>(model_->num_objects());
  // R ← 1 − (1 − B(i,j)) Π_k (1 − B(i,k) R(k,j)), over the few k with B(i,k) > 0.
  std::vector<double> r(b.begin() + base, b.begin() + base + static_cast<long>(n * n));
  std::vector<double> next(n * n);
  std::vector<std::vector<size_t>> successors(n);
  for (size_t i = 0; i < n; ++i) {
    for (size_t k = 0; k < n; ++k) {
      if (b[base + i * n + k] > 0) successors[i].push_back(k);
    }
  }
  for (size_t round = 0; round < n; ++round) {
    double change = 0;
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < n; ++j) {
        double none = 1 - b[base + i * n + j];
        for (size_t k : successors[i]) none *= 1 - b[base + i * n + k] * r[k * n + j];
        next[i * n + j] = 1 - none;
        change = std::max(change, std::fabs(next[i * n + j] - r[i * n + j]));
      }
    }
    r.swap(next);
    if (change < 1e-12) break;
  }
  std::copy(r.begin(), r.end(), b.begin() + out);
}

void BeliefProgram::DeriveAggregate(SymbolId s, Belief& b) const {
  const Symbol& sym = model_->vocabulary().at(s);
  const TableLayout& base = model_->table(sym.definition.base);
  const TableLayout& t = model_->table(s);
  double sum = 0, weight = 0, max = -std::numeric_limits<double>::infinity();
  for (uint32_t k = 0; k < base.size; ++k) {
    const double d = b[base.defined + k];
    if (d <= 0) continue;
    sum += d * b[base.base + k];
    weight += d;
    if (d >= 0.5) max = std::max(max, b[base.base + k]);
  }
  if (sym.kind == SymbolKind::kSum) {
    b[t.base] = sum;
    b[t.defined] = 1;
  } else if (sym.kind == SymbolKind::kAvg) {
    b[t.base] = weight > 0 ? sum / weight : 0;
    b[t.defined] = weight > 0 ? 1 : 0;
  } else {
    b[t.base] = std::isfinite(max) ? max : 0;
    b[t.defined] = std::isfinite(max) ? 1 : 0;
  }
}

void BeliefProgram::DeriveOnMostLikely(const std::vector<SymbolId>& symbols, Belief& b) const {
  const GroundModel& m = *model_;
  const Vocabulary& v = m.vocabulary();
  std::vector<GroundAtom> atoms;
  std::vector<FunctionValue> values;
  for (SymbolId s : v.PrimitiveSymbols()) {
    const TableLayout& t = m.table(s);
    ForEachTuple(m.num_objects(), t.arity, [&](const int* idx) {
      GroundAtom a;
      a.symbol = s;
      a.arity = static_cast<uint8_t>(t.arity);
      for (int i = 0; i < t.arity; ++i) a.args[static_cast<size_t>(i)] = m.objects()[static_cast<size_t>(idx[i])];
      const uint32_t k = m.Index(s, idx);
      if (!t.function && b[k] >= 0.5) atoms.push_back(a);
      if (t.function && b[t.defined + (k - t.base)] >= 0.5) values.push_back({a, b[k]});
    });
  }
  auto facts = Facts::Derive(v, State(m.objects(), std::move(atoms), std::move(values)));
  if (!facts.ok()) return;  // the model's own objects always fit; nothing to do otherwise
  for (SymbolId s : symbols) {
    const TableLayout& t = m.table(s);
    ForEachTuple(m.num_objects(), t.arity, [&](const int* idx) {
      const uint32_t k = m.Index(s, idx);
      const double* value = facts->Value(s, idx);
      b[k] = value ? *value : 0;
      b[t.defined + (k - t.base)] = value ? 1 : 0;
    });
  }
}

double BeliefProgram::GoalProbability(const Belief& b) const {
  if (task_.kind == TaskKind::kMaximize) return 0;
  if (literals_.size() != task_.literals.size()) return 0;  // a literal over an unknown object
  double p = 1;
  for (const TaskLiteral& l : literals_) p *= l.positive ? b[l.index] : 1 - b[l.index];
  return p;
}

double BeliefProgram::ExpectedLiterals(const Belief& b) const {
  double sum = 0;
  for (const TaskLiteral& l : literals_) sum += l.positive ? b[l.index] : 1 - b[l.index];
  return sum;
}

double BeliefProgram::Reward(const Belief& b) const {
  switch (task_.kind) {
    case TaskKind::kGoal: return GoalProbability(b);
    case TaskKind::kLiteralReward: return ExpectedLiterals(b);
    case TaskKind::kMaximize:
      return function_ == kNoIndex ? 0 : b[function_] * b[function_defined_];
  }
  return 0;
}

double LiteralProbability(const Belief& b, const GroundLiteral& l) {
  switch (l.relation) {
    case Relation::kTrue: return b[l.index];
    case Relation::kFalse: return 1 - b[l.index];
    default: return CompareValue(l.relation, b[l.index], l.value) ? b[l.defined] : 0.0;
  }
}

void RuleProbabilities(const GroundModel& m, int action, const Belief& b, double min_probability,
                       std::vector<double>& out) {
  const GroundAction& a = m.actions()[static_cast<size_t>(action)];
  const size_t n = a.ground_rules.size();
  out.assign(n, 0.0);
  // Scratch space kept per thread: this runs for every action at every sampled step.
  thread_local std::vector<double> phi, cover, others;
  phi.assign(n, 0.0);
  cover.assign(a.num_groups(), 0.0);
  for (size_t i = 0; i < n; ++i) {
    const GroundRule& g = m.rules()[a.ground_rules[i]];
    double p = 1;
    for (const GroundLiteral& l : g.context) {
      p *= LiteralProbability(b, l);
      if (p < min_probability) break;
    }
    phi[i] = p < min_probability ? 0 : p;
  }
  for (size_t k = 0; k < a.num_groups(); ++k) {
    const size_t begin = a.group_begin[k], end = a.group_begin[k + 1];
    // u(g) = φ(g) c(g) Π_{g' ≠ g} (1 − φ(g')), by prefix and suffix products.
    double prefix = 1;
    for (size_t i = begin; i < end; ++i) {
      out[i] = prefix;
      prefix *= 1 - phi[i];
    }
    double suffix = 1, sum = 0;
    for (size_t i = end; i-- > begin;) {
      const GroundRule& g = m.rules()[a.ground_rules[i]];
      double c = g.static_comparisons_hold ? 1.0 : 0.0;
      for (const GroundLiteral& l : g.comparisons) c *= LiteralProbability(b, l);
      out[i] = phi[i] * c * out[i] * suffix;
      suffix *= 1 - phi[i];
      sum += out[i];
    }
    cover[k] = sum;
  }
  // apply(g) = u(g) Π_{r' ≠ r} (1 − cover(r')).
  others.assign(a.num_groups(), 1.0);
  double prefix = 1;
  for (size_t k = 0; k < a.num_groups(); ++k) {
    others[k] = prefix;
    prefix *= 1 - cover[k];
  }
  double suffix = 1;
  for (size_t k = a.num_groups(); k-- > 0;) {
    others[k] *= suffix;
    suffix *= 1 - cover[k];
    for (size_t i = a.group_begin[k]; i < a.group_begin[k + 1]; ++i) {
      out[i] *= others[k];
      if (out[i] < min_probability) out[i] = 0;
    }
  }
}

void Propagate(const GroundModel& m, int action, const std::vector<double>& apply, const Belief& b, Belief& next) {
  next = b;
  const GroundAction& a = m.actions()[static_cast<size_t>(action)];
  const Vocabulary& v = m.vocabulary();
  for (size_t i = 0; i < a.ground_rules.size(); ++i) {
    if (apply[i] <= 0) continue;
    const GroundRule& g = m.rules()[a.ground_rules[i]];
    for (const GroundOutcome& o : g.outcomes) {
      const double w = apply[i] * o.probability;
      if (w <= 0) continue;
      for (const GroundLiteral& c : o.changes) {
        switch (c.relation) {
          case Relation::kTrue: next[c.index] += w * (1 - b[c.index]); break;
          case Relation::kFalse: next[c.index] -= w * b[c.index]; break;
          case Relation::kEqual:
            next[c.index] += w * (c.value - b[c.index]);
            next[c.defined] += w * (1 - b[c.defined]);
            break;
          case Relation::kIncrement:
            next[c.index] += w * (ClampToRange(v.at(c.symbol), b[c.index] + c.value) - b[c.index]);
            break;
          default: break;
        }
      }
    }
  }
  // Rounding can push a marginal a hair outside [0, 1].
  for (size_t i = 0; i < a.ground_rules.size(); ++i) {
    if (apply[i] <= 0) continue;
    for (const GroundOutcome& o : m.rules()[a.ground_rules[i]].outcomes) {
      for (const GroundLiteral& c : o.changes) {
        if (c.relation == Relation::kTrue || c.relation == Relation::kFalse) {
          next[c.index] = std::clamp(next[c.index], 0.0, 1.0);
        } else if (c.defined != kNoIndex) {
          next[c.defined] = std::clamp(next[c.defined], 0.0, 1.0);
        }
      }
    }
  }
}

}  // namespace rulelab::plan
