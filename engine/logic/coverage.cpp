#include "engine/logic/coverage.h"

#include <algorithm>

namespace rulelab {

namespace {

double ClampToRange(const Symbol& s, double v) {
  if (s.range != SymbolRange::kIntegerSet || s.range_values.empty()) return v;
  const auto [lo, hi] = std::minmax_element(s.range_values.begin(), s.range_values.end());
  return std::clamp(v, static_cast<double>(*lo), static_cast<double>(*hi));
}

bool IsVarOf(const Literal& l, int var) {
  for (int i = 0; i < l.arity; ++i) {
    if (l.args[static_cast<size_t>(i)].is_var() && l.args[static_cast<size_t>(i)].var() == var) return true;
  }
  return false;
}

}  // namespace

bool ResolveArgs(const Facts& f, const Literal& l, const Binding& b, int* idx) {
  for (int i = 0; i < l.arity; ++i) {
    const Term t = l.args[static_cast<size_t>(i)];
    if (t.is_var()) {
      idx[i] = b.object[static_cast<size_t>(t.var())];
    } else {
      idx[i] = f.IndexOf(t.object());
    }
    if (idx[i] < 0) return false;
  }
  return true;
}

bool ComparisonHolds(const Facts& pre, const Literal& l, const Binding& b) {
  int idx[kMaxArity];
  if (!ResolveArgs(pre, l, b, idx)) return false;
  const double* v = pre.Value(l.symbol, idx);
  if (!v) return false;
  switch (l.relation) {
    case Relation::kEqual: return *v == l.value;
    case Relation::kLess: return *v < l.value;
    case Relation::kLessEqual: return *v <= l.value;
    case Relation::kGreater: return *v > l.value;
    case Relation::kGreaterEqual: return *v >= l.value;
    case Relation::kAnyValue: return true;
    default: return false;
  }
}

ContextMatcher::ContextMatcher(const Rule& rule) : action_(rule.action), num_vars_(rule.NumVariables()) {
  std::vector<bool> bound(kMaxVariables, false);
  for (int i = 0; i < action_.arity; ++i) {
    if (action_.args[static_cast<size_t>(i)].is_var()) bound[static_cast<size_t>(action_.args[static_cast<size_t>(i)].var())] = true;
  }
  std::vector<Literal> predicates;
  for (const Literal& l : rule.context) {
    if (l.is_function_literal()) {
      comparisons_.push_back(l);
    } else {
      predicates.push_back(l);
    }
  }
  auto all_bound = [&](const Literal& l) {
    for (int i = 0; i < l.arity; ++i) {
      const Term t = l.args[static_cast<size_t>(i)];
      if (t.is_var() && !bound[static_cast<size_t>(t.var())]) return false;
    }
    return true;
  };
  std::vector<bool> used(predicates.size(), false);
  auto take_ready = [&](Step& step) {
    for (size_t i = 0; i < predicates.size(); ++i) {
      if (!used[i] && all_bound(predicates[i])) {
        step.literals.push_back(predicates[i]);
        used[i] = true;
      }
    }
  };
  steps_.emplace_back();
  take_ready(steps_.back());
  // Bind next the reference that the most positive literals over bound variables constrain,
  // so that the search prunes early; ties go to the lower variable.
  std::vector<int> refs = rule.DeicticReferences();
  while (!refs.empty()) {
    size_t best = 0;
    int best_score = -1;
    for (size_t r = 0; r < refs.size(); ++r) {
      int score = 0;
      for (size_t i = 0; i < predicates.size(); ++i) {
        if (used[i] || predicates[i].relation != Relation::kTrue || !IsVarOf(predicates[i], refs[r])) continue;
        bool others_bound = true;
        for (int a = 0; a < predicates[i].arity; ++a) {
          const Term t = predicates[i].args[static_cast<size_t>(a)];
          if (t.is_var() && t.var() != refs[r] && !bound[static_cast<size_t>(t.var())]) others_bound = false;
        }
        if (others_bound) ++score;
      }
      if (score > best_score) {
        best_score = score;
        best = r;
      }
    }
    Step step;
    step.var = refs[best];
    bound[static_cast<size_t>(step.var)] = true;
    refs.erase(refs.begin() + static_cast<long>(best));
    take_ready(step);
    for (size_t i = 0; i < step.literals.size() && step.generator < 0; ++i) {
      const Literal& l = step.literals[i];
      if (l.relation != Relation::kTrue) continue;
      const bool unary = l.arity == 1 && l.args[0].is_var() && l.args[0].var() == step.var;
      const bool binary = l.arity == 2 && l.args[1].is_var() && l.args[1].var() == step.var &&
                          !(l.args[0].is_var() && l.args[0].var() == step.var);
      if (unary || binary) step.generator = static_cast<int>(i);
    }
    steps_.push_back(std::move(step));
  }
}

bool ContextMatcher::BindAction(const Facts& pre, const GroundAtom& action, Binding& b) const {
  if (action.symbol != action_.symbol || action.arity != action_.arity) return false;
  for (int i = 0; i < action_.arity; ++i) {
    const Term t = action_.args[static_cast<size_t>(i)];
    const ObjectId o = action.args[static_cast<size_t>(i)];
    if (t.is_var()) {
      const int local = pre.IndexOf(o);
      if (local < 0) return false;
      int16_t& slot = b.object[static_cast<size_t>(t.var())];
      if (slot >= 0 && slot != local) return false;
      slot = static_cast<int16_t>(local);
    } else if (t.object() != o) {
      return false;
    }
  }
  return true;
}

bool ContextMatcher::StepHolds(const Facts& pre, const Step& step, const Binding& b) const {
  int idx[kMaxArity];
  for (const Literal& l : step.literals) {
    const bool want = l.relation == Relation::kTrue;
    // An atom over an object that is not in the state is false.
    const bool holds = ResolveArgs(pre, l, b, idx) && pre.Holds(l.symbol, idx);
    if (holds != want) return false;
  }
  return true;
}

int ContextMatcher::Search(const Facts& pre, size_t step, Binding& b, Binding* first, int found,
                           int limit, const ActionObjects& action_objects) const {
  if (step == steps_.size()) {
    if (found == 0 && first) *first = b;
    return found + 1;
  }
  const Step& s = steps_[step];
  int16_t& slot = b.object[static_cast<size_t>(s.var)];
  auto try_object = [&](int o) {
    if (!action_objects.Contains(o)) {
      slot = static_cast<int16_t>(o);
      if (StepHolds(pre, s, b)) found = Search(pre, step + 1, b, first, found, limit, action_objects);
    }
    return found < limit;
  };
  if (s.generator >= 0) {
    // Candidates are the true atoms of the generator literal: p(B ·) for the bound B.
    const Literal& g = s.literals[static_cast<size_t>(s.generator)];
    int first_arg = 0;
    if (g.arity == 2) {
      int idx[kMaxArity];
      Literal head = g;
      head.arity = 1;
      if (!ResolveArgs(pre, head, b, idx)) {
        slot = -1;
        return found;
      }
      first_arg = idx[0];
    }
    pre.ForEachSuccessor(g.symbol, first_arg, try_object);
  } else {
    for (int o = 0; o < pre.num_objects(); ++o) {
      if (!try_object(o)) break;
    }
  }
  slot = -1;
  return found;
}

namespace {

ContextMatcher::ActionObjects LocalActionObjects(const Facts& pre, const GroundAtom& action) {
  ContextMatcher::ActionObjects a;
  for (int i = 0; i < action.arity; ++i) {
    const int local = pre.IndexOf(action.args[static_cast<size_t>(i)]);
    if (local >= 0) a.local[static_cast<size_t>(a.count++)] = local;
  }
  return a;
}

}  // namespace

int ContextMatcher::CountDeicticBindings(const Facts& pre, const GroundAtom& action, int limit) const {
  Binding b;
  if (!BindAction(pre, action, b) || !StepHolds(pre, steps_[0], b)) return -1;
  return Search(pre, 1, b, nullptr, 0, limit, LocalActionObjects(pre, action));
}

ContextMatcher::Match ContextMatcher::Classify(const Facts& pre, const GroundAtom& action, Binding* binding) const {
  Binding b;
  if (!BindAction(pre, action, b) || !StepHolds(pre, steps_[0], b)) return Match::kNone;
  if (steps_.size() > 1) {
    Binding unique;
    const int n = Search(pre, 1, b, &unique, 0, 2, LocalActionObjects(pre, action));
    if (n == 0) return Match::kNone;
    if (n > 1) return Match::kAmbiguous;
    b = unique;
  }
  for (const Literal& c : comparisons_) {
    if (!ComparisonHolds(pre, c, b)) return Match::kComparisonFails;
  }
  if (binding) *binding = b;
  return Match::kCovers;
}

bool ContextMatcher::Covers(const Facts& pre, const GroundAtom& action, Binding* binding) const {
  return Classify(pre, action, binding) == Match::kCovers;
}

State ApplyOutcome(const State& pre, const Facts& facts, const Outcome& outcome, const Binding& b) {
  State next = pre;
  for (const Literal& l : outcome.changes) {
    int idx[kMaxArity];
    if (!ResolveArgs(facts, l, b, idx)) continue;
    GroundAtom atom;
    atom.symbol = l.symbol;
    atom.arity = l.arity;
    for (int i = 0; i < l.arity; ++i) atom.args[static_cast<size_t>(i)] = facts.object(idx[i]);
    switch (l.relation) {
      case Relation::kTrue: next.SetAtom(atom, true); break;
      case Relation::kFalse: next.SetAtom(atom, false); break;
      case Relation::kEqual: next.SetValue(atom, l.value); break;
      case Relation::kIncrement:
        if (const double* v = pre.Value(atom)) {
          next.SetValue(atom, ClampToRange(facts.vocabulary().at(l.symbol), *v + l.value));
        }
        break;
      default: break;
    }
  }
  return next;
}

bool Explains(const Outcome& outcome, const Binding& b, const Facts& pre, const Facts& post,
              size_t num_changes) {
  // Count the distinct atoms the outcome actually changes; every atom it names must have
  // its stated post-value. Then it reproduces the post-state iff it changes exactly as many
  // atoms as changed (every atom it changes did change, so the two sets are then equal).
  size_t effective = 0;
  const auto& changes = outcome.changes;
  for (size_t i = 0; i < changes.size(); ++i) {
    const Literal& l = changes[i];
    int idx[kMaxArity];
    if (!ResolveArgs(pre, l, b, idx)) return false;
    bool changed;
    if (l.relation == Relation::kTrue || l.relation == Relation::kFalse) {
      const bool want = l.relation == Relation::kTrue;
      if (post.Holds(l.symbol, idx) != want) return false;
      changed = pre.Holds(l.symbol, idx) != want;
    } else {
      const double* after = post.Value(l.symbol, idx);
      const double* before = pre.Value(l.symbol, idx);
      if (l.relation == Relation::kEqual) {
        if (!after || *after != l.value) return false;
        changed = !before || *before != l.value;
      } else if (l.relation == Relation::kIncrement) {
        // libPRADA (reason::calcSuccessorState): an offset on an undefined value does nothing;
        // on an integer_set function the result is clamped to the declared range.
        if (!before) {
          if (after) return false;
          changed = false;
        } else {
          const double expected = ClampToRange(pre.vocabulary().at(l.symbol), *before + l.value);
          if (!after || *after != expected) return false;
          changed = expected != *before;
        }
      } else {
        return false;  // comparisons do not belong in outcomes
      }
    }
    if (!changed) continue;
    // Two literals may name the same atom under this binding (two variables bound to one
    // object): count it once.
    bool repeated = false;
    for (size_t j = 0; j < i && !repeated; ++j) {
      if (changes[j].symbol != l.symbol) continue;
      int other[kMaxArity];
      if (ResolveArgs(pre, changes[j], b, other) && std::equal(idx, idx + l.arity, other)) repeated = true;
    }
    if (!repeated) ++effective;
  }
  return effective == num_changes;
}

}  // namespace rulelab
