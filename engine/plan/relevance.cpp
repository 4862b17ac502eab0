#include "engine/plan/relevance.h"

#include <algorithm>

#include "engine/core/tuples.h"

namespace rulelab::plan {

namespace {

enum Want : uint8_t { kWantTrue = 1, kWantFalse = 2, kWantEither = 3 };

// The atoms wanted so far, by flat index, with the values wanted.
class Wants {
 public:
  explicit Wants(const GroundModel& m) : m_(m), want_(m.belief_size(), 0) {}

  // Wants s(idx) with `want`; a derived atom passes its want on to what it is read from.
  void Add(SymbolId s, const int* idx, uint8_t want) {
    const uint32_t k = m_.Index(s, idx);
    if ((want_[k] & want) == want) return;
    want_[k] |= want;
    const Symbol& sym = m_.vocabulary().at(s);
    if (!sym.is_derived()) return;
    const Definition& d = sym.definition;
    switch (sym.kind) {
      case SymbolKind::kConjunction:
      case SymbolKind::kCount:
      case SymbolKind::kFunctionDifference: {
        std::vector<int> vars(static_cast<size_t>(std::max(d.num_vars, 1)), 0);
        std::copy(idx, idx + sym.arity, vars.begin());
        const int free = d.num_vars - sym.arity;
        ForEachTuple(m_.num_objects(), free, [&](const int* f) {
          std::copy(f, f + free, vars.begin() + sym.arity);
          for (const DefinitionLiteral& l : d.body) {
            int lidx[kMaxArity];
            for (int i = 0; i < l.arity; ++i) lidx[i] = vars[static_cast<size_t>(l.vars[static_cast<size_t>(i)])];
            uint8_t w = kWantEither;
            if (sym.kind == SymbolKind::kConjunction && want != kWantEither) {
              w = (want == kWantTrue) == l.positive ? kWantTrue : kWantFalse;
            }
            Add(l.symbol, lidx, w);
          }
        });
        if (sym.kind == SymbolKind::kFunctionDifference) {
          AddAll(d.minuend, kWantEither);
          AddAll(d.subtrahend, kWantEither);
        }
        break;
      }
      case SymbolKind::kTransClosure: AddAll(d.base, want); break;
      default: AddAll(d.base, kWantEither); break;
    }
  }

  void AddAll(SymbolId s, uint8_t want) {
    ForEachTuple(m_.num_objects(), m_.table(s).arity, [&](const int* idx) { Add(s, idx, want); });
  }

  // Whether a change sets an atom to a value wanted now.
  bool Wanted(const GroundLiteral& c) const {
    const uint8_t w = want_[c.index];
    if (c.relation == Relation::kTrue) return w & kWantTrue;
    if (c.relation == Relation::kFalse) return w & kWantFalse;
    return w != 0;
  }

 private:
  const GroundModel& m_;
  std::vector<uint8_t> want_;
};

void AddLiteral(Wants& wants, const GroundLiteral& l) {
  int idx[kMaxArity];
  for (int i = 0; i < l.arity; ++i) idx[i] = l.idx[static_cast<size_t>(i)];
  const uint8_t w = l.relation == Relation::kTrue ? kWantTrue : l.relation == Relation::kFalse ? kWantFalse : kWantEither;
  wants.Add(l.symbol, idx, w);
}

}  // namespace

std::vector<int> RelevanceLevels(const GroundModel& m, const Task& task, int max_level) {
  Wants wants(m);
  if (task.kind == TaskKind::kMaximize) {
    int idx[kMaxArity];
    bool ok = true;
    for (int i = 0; i < task.function.arity; ++i) {
      idx[i] = m.IndexOf(task.function.args[static_cast<size_t>(i)]);
      ok = ok && idx[i] >= 0;
    }
    if (ok) wants.Add(task.function.symbol, idx, kWantEither);
  } else {
    for (const GoalLiteral& l : task.literals) {
      int idx[kMaxArity];
      bool ok = true;
      for (int i = 0; i < l.atom.arity; ++i) {
        idx[i] = m.IndexOf(l.atom.args[static_cast<size_t>(i)]);
        ok = ok && idx[i] >= 0;
      }
      if (ok) wants.Add(l.atom.symbol, idx, l.positive ? kWantTrue : kWantFalse);
    }
  }
  std::vector<int> rule_level(m.rules().size(), 0);
  for (int level = 1; level <= max_level; ++level) {
    std::vector<size_t> found;
    for (size_t g = 0; g < m.rules().size(); ++g) {
      if (rule_level[g] != 0) continue;
      for (const GroundOutcome& o : m.rules()[g].outcomes) {
        if (o.probability > 0 &&
            std::any_of(o.changes.begin(), o.changes.end(), [&](const GroundLiteral& c) { return wants.Wanted(c); })) {
          found.push_back(g);
          break;
        }
      }
    }
    if (found.empty()) break;
    // The contexts of this level's rules are wanted from the next level on.
    for (size_t g : found) {
      rule_level[g] = level;
      for (const GroundLiteral& l : m.rules()[g].context) AddLiteral(wants, l);
      for (const GroundLiteral& l : m.rules()[g].comparisons) AddLiteral(wants, l);
    }
  }
  std::vector<int> levels(m.actions().size(), 0);
  for (size_t a = 0; a < m.actions().size(); ++a) {
    for (uint32_t g : m.actions()[a].ground_rules) {
      const int l = rule_level[g];
      if (l > 0 && (levels[a] == 0 || l < levels[a])) levels[a] = l;
    }
  }
  return levels;
}

}  // namespace rulelab::plan
