#include "engine/learn/operators.h"

#include <algorithm>
#include <set>
#include <span>

#include "engine/learn/rule_edit.h"

namespace rulelab::learn {

bool SearchContext::InFocus(const RuleEvaluation& r) const {
  if (!focus) return true;
  for (uint32_t i : *focus) {
    if (data.at(i).action.symbol == r.rule.action.symbol) return true;
  }
  return false;
}

bool SearchContext::InFocus(uint32_t experience) const {
  return !focus || std::find(focus->begin(), focus->end(), experience) != focus->end();
}

Hypothesis Candidate::Apply(const Hypothesis& h) const {
  Hypothesis base = drop >= 0 ? h.Without(static_cast<size_t>(drop)) : h;
  return add.empty() ? base : base.Integrate(add);
}

namespace {

constexpr double kImprovement = 1e-9;

bool IsAggregate(SymbolKind k) {
  return k == SymbolKind::kCount || k == SymbolKind::kSum || k == SymbolKind::kAvg || k == SymbolKind::kMax;
}

// How a literal over a rule's existing variables splits the rule's covered experiences.
// `exact` says whether these counts decide the specialised rule's coverage: they do unless
// some matched experience has several bindings (which the literal might make unique).
struct Split {
  size_t holds = 0;
  size_t fails = 0;
  bool exact = false;
};

bool LiteralHolds(const PreparedExperience& e, const Literal& l, const Binding& b) {
  if (l.is_function_literal()) return ComparisonHolds(e.pre, l, b);
  int idx[kMaxArity];
  const bool holds = ResolveArgs(e.pre, l, b, idx) && e.pre.Holds(l.symbol, idx);
  return holds == (l.relation == Relation::kTrue);
}

Split SplitCovered(const Dataset& data, const RuleEvaluation& r, const Literal& l) {
  Split s;
  s.exact = r.ambiguous == 0;
  for (const auto& c : r.covered) {
    (LiteralHolds(data.at(c.index), l, c.binding) ? s.holds : s.fails) += 1;
  }
  return s;
}

// A specialisation that provably covers the same experiences or none is not worth evaluating.
bool Pointless(const Split& s) { return s.exact && (s.holds == 0 || s.fails == 0); }

Literal Negated(Literal l) {
  l.relation = l.relation == Relation::kTrue ? Relation::kFalse : Relation::kTrue;
  return l;
}

// Whether the context already says something about this function atom.
bool ContextConstrains(const Rule& r, SymbolId f, const std::vector<int>& vars) {
  const Literal probe = PredicateLiteral(f, vars, true);
  for (const Literal& c : r.context) {
    if (c.symbol == f && c.args == probe.args) return true;
  }
  return false;
}

std::vector<SymbolId> StateSymbols(const Vocabulary& v, bool functions) {
  std::vector<SymbolId> out;
  for (size_t s = 0; s < v.size(); ++s) {
    const Symbol& sym = v.at(static_cast<SymbolId>(s));
    if (sym.is_action() || sym.is_function() != functions) continue;
    out.push_back(static_cast<SymbolId>(s));
  }
  return out;
}

// ---- ExplainExperiences ---------------------------------------------------------------------

std::vector<Literal> ContextOver(const Facts& pre, const std::vector<int>& local_of_var, const std::vector<int>& vars,
                                 bool negations) {
  const Vocabulary& v = pre.vocabulary();
  std::vector<Literal> context;
  int idx[kMaxArity];
  for (size_t s = 0; s < v.size(); ++s) {
    const Symbol& sym = v.at(static_cast<SymbolId>(s));
    if (sym.is_action() || IsAggregate(sym.kind)) continue;
    ForEachVariableTuple(vars, sym.arity, [&](const std::vector<int>& tuple) {
      for (size_t i = 0; i < tuple.size(); ++i) idx[i] = local_of_var[static_cast<size_t>(tuple[i])];
      if (sym.is_function()) {
        if (const double* value = pre.Value(static_cast<SymbolId>(s), idx)) {
          context.push_back(Comparison(static_cast<SymbolId>(s), tuple, Relation::kEqual, *value));
        }
      } else {
        const bool holds = pre.Holds(static_cast<SymbolId>(s), idx);
        if (holds || negations) context.push_back(PredicateLiteral(static_cast<SymbolId>(s), tuple, holds));
      }
    });
  }
  return context;
}

class ExplainExperiences : public SearchOperator {
 public:
  const char* name() const override { return "ExplainExperiences"; }

  void Propose(SearchContext& ctx, const Hypothesis& h, std::vector<Candidate>& out) override {
    std::set<std::string> proposed;
    for (uint32_t i : h.Unexplained(ctx.data)) {
      if (!ctx.InFocus(i)) continue;
      Rule rule = MostSpecificRule(ctx.data, i, ctx.parameters);
      Normalize(rule);
      if (!proposed.insert(ContextKey(rule)).second) continue;
      EvaluationPtr ev = ctx.evaluator.Evaluate(rule);
      if (!ev || !ev->coverage.Test(i)) continue;
      if (ctx.parameters.explain_trim) ev = Trim(ctx, h, ev, i);
      out.push_back({{ev}, -1});
    }
  }

 private:
  // Pasula's step 4: drop context literals one at a time while the score of the rule set
  // with this rule integrated rises, keeping the explained experience covered. Negated
  // literals are tried first (they are the most numerous and the least informative).
  static EvaluationPtr Trim(SearchContext& ctx, const Hypothesis& h, EvaluationPtr ev, uint32_t keep) {
    double score = h.Integrate({ev}).Score(ctx.data, ctx.score);
    bool improved = true;
    while (improved) {
      improved = false;
      for (size_t j = ev->rule.context.size(); j-- > 0;) {
        if (j >= ev->rule.context.size()) continue;
        Rule shorter = WithoutLiteral(ev->rule, j);
        if (!ctx.Admits(shorter)) continue;
        EvaluationPtr cand = ctx.evaluator.Evaluate(std::move(shorter));
        if (!cand || !cand->coverage.Test(keep)) continue;
        const double s = h.Integrate({cand}).Score(ctx.data, ctx.score);
        if (s > score + kImprovement) {
          ev = cand;
          score = s;
          improved = true;
        }
      }
    }
    return ev;
  }
};

// ---- generalisation -------------------------------------------------------------------------

class DropContextLiterals : public SearchOperator {
 public:
  const char* name() const override { return "DropContextLiterals"; }
  void Propose(SearchContext& ctx, const Hypothesis& h, std::vector<Candidate>& out) override {
    for (const EvaluationPtr& r : h.rules()) {
      if (!ctx.InFocus(*r)) continue;
      for (size_t j = 0; j < r->rule.context.size(); ++j) {
        Rule shorter = WithoutLiteral(r->rule, j);
        if (!ctx.Admits(shorter)) continue;
        if (EvaluationPtr ev = ctx.evaluator.Evaluate(std::move(shorter))) out.push_back({{ev}, -1});
      }
    }
  }
};

class DropReferences : public SearchOperator {
 public:
  const char* name() const override { return "DropReferences"; }
  void Propose(SearchContext& ctx, const Hypothesis& h, std::vector<Candidate>& out) override {
    for (const EvaluationPtr& r : h.rules()) {
      if (!ctx.InFocus(*r)) continue;
      for (int var : r->rule.DeicticReferences()) {
        Rule smaller = WithoutVariable(r->rule, var);
        if (!ctx.Admits(smaller)) continue;
        if (EvaluationPtr ev = ctx.evaluator.Evaluate(std::move(smaller))) out.push_back({{ev}, -1});
      }
    }
  }
};

class DropRules : public SearchOperator {
 public:
  const char* name() const override { return "DropRules"; }
  void Propose(SearchContext& ctx, const Hypothesis& h, std::vector<Candidate>& out) override {
    for (size_t i = 0; i < h.size(); ++i) {
      if (ctx.InFocus(*h.rules()[i])) out.push_back({{}, static_cast<int>(i)});
    }
  }
};

// ---- specialisation by predicate literals ---------------------------------------------------

// Calls f(literal) for every positive predicate literal over the rule's variables that the
// context does not already mention (either sign).
template <class F>
void ForEachAbsentPredicate(const Vocabulary& v, const Rule& rule, F&& f) {
  const std::vector<int> vars = RuleVariables(rule);
  for (SymbolId s : StateSymbols(v, false)) {
    ForEachVariableTuple(vars, v.at(s).arity, [&](const std::vector<int>& tuple) {
      const Literal l = PredicateLiteral(s, tuple, true);
      if (ContextHas(rule, l) || ContextHas(rule, Negated(l))) return;
      f(l);
    });
  }
}

class SplitOnLiterals : public SearchOperator {
 public:
  const char* name() const override { return "SplitOnLiterals"; }
  void Propose(SearchContext& ctx, const Hypothesis& h, std::vector<Candidate>& out) override {
    for (const EvaluationPtr& r : h.rules()) {
      if (!ctx.InFocus(*r)) continue;
      ForEachAbsentPredicate(ctx.data.vocabulary(), r->rule, [&](const Literal& l) {
        if (Pointless(SplitCovered(ctx.data, *r, l))) return;
        EvaluationPtr yes = ctx.evaluator.Specialize(*r, l);
        EvaluationPtr no = ctx.evaluator.Specialize(*r, Negated(l));
        if (yes && no) out.push_back({{yes, no}, -1});
      });
    }
  }
};

class AddLiterals : public SearchOperator {
 public:
  const char* name() const override { return "AddLiterals"; }
  void Propose(SearchContext& ctx, const Hypothesis& h, std::vector<Candidate>& out) override {
    for (const EvaluationPtr& r : h.rules()) {
      if (!ctx.InFocus(*r)) continue;
      ForEachAbsentPredicate(ctx.data.vocabulary(), r->rule, [&](const Literal& pos) {
        for (const Literal& l : {pos, Negated(pos)}) {
          if (Pointless(SplitCovered(ctx.data, *r, l))) continue;
          if (EvaluationPtr ev = ctx.evaluator.Specialize(*r, l)) out.push_back({{ev}, -1});
        }
      });
    }
  }
};

class AddReferences : public SearchOperator {
 public:
  const char* name() const override { return "AddReferences"; }
  void Propose(SearchContext& ctx, const Hypothesis& h, std::vector<Candidate>& out) override {
    const Vocabulary& v = ctx.data.vocabulary();
    for (const EvaluationPtr& r : h.rules()) {
      if (!ctx.InFocus(*r)) continue;
      const int fresh = FreshVariable(r->rule);
      if (fresh < 0 || fresh >= MaxVariables(ctx.parameters.language)) continue;
      // libPRADA describes a new reference by a positive literal only (its AddReferences).
      const bool negations = ctx.parameters.language == RuleLanguage::kExtended;
      std::vector<int> vars = RuleVariables(r->rule);
      vars.push_back(fresh);
      for (SymbolId s : StateSymbols(v, false)) {
        if (v.at(s).arity == 0) continue;
        ForEachVariableTuple(vars, v.at(s).arity, [&](const std::vector<int>& tuple) {
          if (std::find(tuple.begin(), tuple.end(), fresh) == tuple.end()) return;
          // A reference may also be described by a negated literal: "the one object that is
          // not upright" (libPRADA forbids these; under unique binding they are well defined).
          for (bool positive : {true, false}) {
            if (!positive && !negations) continue;
            const Literal l = PredicateLiteral(s, tuple, positive);
            if (EvaluationPtr ev = ctx.evaluator.Specialize(*r, l)) {
              out.push_back({{ev}, -1});
            }
          }
        });
      }
    }
  }
};

// A new reference that one positive literal cannot single out ("a block", of which there are
// many) may be singled out by a second literal ("the block that is not upright"). Pasula's
// AddReferences adds one literal, and a greedy search never takes the first step alone, since
// a rule whose reference is ambiguous everywhere covers nothing. This operator adds both at
// once: a positive literal that introduces the reference, and one more literal over it (either
// sign) that leaves exactly one object in some experience where the first literal alone left
// several. Under the prada language this reaches references libPRADA's language can state but
// its search cannot find (issue 14).
//
// Such a rule replaces its parent and covers a subset of its experiences, so it can only pay
// when the parent gives some experience only its noise probability and the new rule either
// leaves that experience out or names one of its changed objects. Pairs that do neither are
// not evaluated (the dearest part is learning each candidate's outcomes).
class AddNarrowedReferences : public SearchOperator {
 public:
  const char* name() const override { return "AddNarrowedReferences"; }
  void Propose(SearchContext& ctx, const Hypothesis& h, std::vector<Candidate>& out) override {
    const Vocabulary& v = ctx.data.vocabulary();
    for (const EvaluationPtr& r : h.rules()) {
      if (!ctx.InFocus(*r)) continue;
      if (std::find(r->noise_only.begin(), r->noise_only.end(), true) == r->noise_only.end()) continue;
      const int fresh = FreshVariable(r->rule);
      if (fresh < 0 || fresh >= MaxVariables(ctx.parameters.language)) continue;
      std::vector<int> vars = RuleVariables(r->rule);
      vars.push_back(fresh);
      std::vector<Literal> over_fresh;  // positive literals over the fresh variable
      for (SymbolId s : StateSymbols(v, false)) {
        if (v.at(s).arity == 0) continue;
        ForEachVariableTuple(vars, v.at(s).arity, [&](const std::vector<int>& tuple) {
          if (std::find(tuple.begin(), tuple.end(), fresh) != tuple.end()) over_fresh.push_back(PredicateLiteral(s, tuple, true));
        });
      }
      std::set<std::pair<Literal, Literal>> proposed;
      for (const Literal& first : over_fresh) {
        // Per covered experience where `first` leaves two or more objects: those objects.
        const std::vector<std::vector<int>> ambiguous = Candidates(ctx, *r, first, fresh);
        if (ambiguous.empty()) continue;
        for (const Literal& pos : over_fresh) {
          for (const Literal& second : {pos, Negated(pos)}) {
            if (second == first || !SinglesOut(ctx, *r, ambiguous, second, fresh)) continue;
            const auto key = CanonicalLess(first, second) ? std::pair{first, second} : std::pair{second, first};
            if (!proposed.insert(key).second) continue;
            const Literal pair[] = {first, second};
            if (!MayPay(ctx, *r, pair, fresh)) continue;
            if (EvaluationPtr ev = ctx.evaluator.Specialize(*r, pair)) out.push_back({{ev}, -1});
          }
        }
      }
    }
  }

 private:
  // For each covered experience where `l` holds for two or more objects as `fresh` (never an
  // action argument), those objects, tagged by the position in r.covered (first element).
  static std::vector<std::vector<int>> Candidates(const SearchContext& ctx, const RuleEvaluation& r, const Literal& l,
                                                  int fresh) {
    std::vector<std::vector<int>> out;
    for (size_t k = 0; k < r.covered.size(); ++k) {
      const PreparedExperience& e = ctx.data.at(r.covered[k].index);
      Binding b = r.covered[k].binding;
      std::vector<int> objects = {static_cast<int>(k)};
      for (int o = 0; o < e.pre.num_objects(); ++o) {
        if (IsActionObject(e, o)) continue;
        b.object[static_cast<size_t>(fresh)] = static_cast<int16_t>(o);
        if (LiteralHolds(e, l, b)) objects.push_back(o);
      }
      if (objects.size() >= 3) out.push_back(std::move(objects));
    }
    return out;
  }

  // Whether `l` holds for exactly one of the objects in one of the ambiguous experiences.
  static bool SinglesOut(const SearchContext& ctx, const RuleEvaluation& r, const std::vector<std::vector<int>>& ambiguous,
                         const Literal& l, int fresh) {
    for (const std::vector<int>& objects : ambiguous) {
      const CoveredExperience& c = r.covered[static_cast<size_t>(objects[0])];
      const PreparedExperience& e = ctx.data.at(c.index);
      Binding b = c.binding;
      int holds = 0;
      for (size_t i = 1; i < objects.size() && holds < 2; ++i) {
        b.object[static_cast<size_t>(fresh)] = static_cast<int16_t>(objects[i]);
        holds += LiteralHolds(e, l, b);
      }
      if (holds == 1) return true;
    }
    return false;
  }

  // Whether the rule with both literals leaves out an experience the parent explains only by
  // noise, or covers one and binds the new reference to an object that changed in it.
  static bool MayPay(const SearchContext& ctx, const RuleEvaluation& r, std::span<const Literal> pair, int fresh) {
    for (size_t k = 0; k < r.covered.size(); ++k) {
      if (!r.noise_only[k]) continue;
      const PreparedExperience& e = ctx.data.at(r.covered[k].index);
      Binding b = r.covered[k].binding;
      int found = 0, object = -1;
      for (int o = 0; o < e.pre.num_objects() && found < 2; ++o) {
        if (IsActionObject(e, o)) continue;
        b.object[static_cast<size_t>(fresh)] = static_cast<int16_t>(o);
        if (LiteralHolds(e, pair[0], b) && LiteralHolds(e, pair[1], b)) {
          ++found;
          object = o;
        }
      }
      if (found != 1 || Changed(e, e.pre.object(object))) return true;
    }
    return false;
  }

  static bool Changed(const PreparedExperience& e, ObjectId o) {
    auto names = [&](const GroundAtom& a) { return std::find(a.args.begin(), a.args.begin() + a.arity, o) != a.args.begin() + a.arity; };
    for (const GroundAtom& a : e.change.added) {
      if (names(a)) return true;
    }
    for (const GroundAtom& a : e.change.deleted) {
      if (names(a)) return true;
    }
    for (const auto& vc : e.change.values) {
      if (names(vc.atom)) return true;
    }
    return false;
  }

  static bool IsActionObject(const PreparedExperience& e, int local) {
    for (int i = 0; i < e.action.arity; ++i) {
      if (e.pre.IndexOf(e.action.args[static_cast<size_t>(i)]) == local) return true;
    }
    return false;
  }
};

// A rule that would cover experiences now left to the default rule if it were more general,
// but whose generalisation mixes two kinds of experience and scores worse, needs two steps at
// once: generalise, then split on a literal (e.g. "grab(X): on(X Y) clear(X)" split on
// inhandNil()). The greedy search never takes the first step alone. This operator proposes
// the rule without one context literal or one deictic reference, split on a literal over its
// variables, for generalisations that reach experiences no rule covers. (Not in Pasula or
// libPRADA; issue 14.)
class DropAndSplitOnLiterals : public SearchOperator {
 public:
  const char* name() const override { return "DropAndSplitOnLiterals"; }
  void Propose(SearchContext& ctx, const Hypothesis& h, std::vector<Candidate>& out) override {
    Bitset uncovered(ctx.data.size());
    for (uint32_t i : h.Uncovered(ctx.data)) uncovered.Set(i);
    if (uncovered.Count() == 0) return;
    std::set<std::string> generalised;
    for (const EvaluationPtr& r : h.rules()) {
      if (!ctx.InFocus(*r)) continue;
      std::vector<Rule> general;
      for (size_t j = 0; j < r->rule.context.size(); ++j) general.push_back(WithoutLiteral(r->rule, j));
      for (int var : r->rule.DeicticReferences()) general.push_back(WithoutVariable(r->rule, var));
      for (Rule& g : general) {
        if (!ctx.Admits(g) || !generalised.insert(ContextKey(g)).second) continue;
        EvaluationPtr ev = ctx.evaluator.Evaluate(std::move(g));
        if (!ev) continue;
        Bitset reach = ev->coverage;
        reach.Resize(ctx.data.size());
        if (!reach.Intersects(uncovered)) continue;
        ForEachAbsentPredicate(ctx.data.vocabulary(), ev->rule, [&](const Literal& l) {
          if (Pointless(SplitCovered(ctx.data, *ev, l))) return;
          EvaluationPtr yes = ctx.evaluator.Specialize(*ev, l);
          EvaluationPtr no = ctx.evaluator.Specialize(*ev, Negated(l));
          if (yes && no) out.push_back({{yes, no}, -1});
        });
      }
    }
  }
};

// ---- function comparisons -------------------------------------------------------------------

// Calls f(symbol, tuple) for every function atom over the rule's variables.
template <class F>
void ForEachFunctionAtom(const Vocabulary& v, const Rule& rule, F&& f) {
  const std::vector<int> vars = RuleVariables(rule);
  for (SymbolId s : StateSymbols(v, true)) {
    ForEachVariableTuple(vars, v.at(s).arity, [&](const std::vector<int>& tuple) { f(s, tuple); });
  }
}

std::vector<int> LiteralVars(const Literal& l) {
  std::vector<int> vars;
  for (int i = 0; i < l.arity; ++i) vars.push_back(l.args[static_cast<size_t>(i)].var());
  return vars;
}

bool AllVariables(const Literal& l) {
  for (int i = 0; i < l.arity; ++i) {
    if (!l.args[static_cast<size_t>(i)].is_var()) return false;
  }
  return true;
}

class GeneralizeEquality : public SearchOperator {
 public:
  const char* name() const override { return "GeneralizeEquality"; }
  void Propose(SearchContext& ctx, const Hypothesis& h, std::vector<Candidate>& out) override {
    for (const EvaluationPtr& r : h.rules()) {
      if (!ctx.InFocus(*r)) continue;
      for (size_t j = 0; j < r->rule.context.size(); ++j) {
        const Literal& l = r->rule.context[j];
        if (l.relation != Relation::kEqual) continue;
        for (Relation rel : {Relation::kLessEqual, Relation::kGreaterEqual}) {
          Literal g = l;
          g.relation = rel;
          if (EvaluationPtr ev = ctx.evaluator.Evaluate(WithReplacedLiteral(r->rule, j, g))) out.push_back({{ev}, -1});
        }
      }
    }
  }
};

class SplitOnEqualities : public SearchOperator {
 public:
  const char* name() const override { return "SplitOnEqualities"; }
  void Propose(SearchContext& ctx, const Hypothesis& h, std::vector<Candidate>& out) override {
    for (const EvaluationPtr& r : h.rules()) {
      if (!ctx.InFocus(*r)) continue;
      ForEachFunctionAtom(ctx.data.vocabulary(), r->rule, [&](SymbolId f, const std::vector<int>& vars) {
        if (ContextConstrains(r->rule, f, vars)) return;
        Candidate c;
        for (double value : ctx.data.SeenValues(f)) {
          if (EvaluationPtr ev = ctx.evaluator.Specialize(*r, Comparison(f, vars, Relation::kEqual, value))) {
            c.add.push_back(ev);
          }
        }
        if (c.add.size() >= 2) out.push_back(std::move(c));
      });
    }
  }
};

class SplitOnInequalities : public SearchOperator {
 public:
  const char* name() const override { return "SplitOnInequalities"; }
  void Propose(SearchContext& ctx, const Hypothesis& h, std::vector<Candidate>& out) override {
    for (const EvaluationPtr& r : h.rules()) {
      if (!ctx.InFocus(*r)) continue;
      ForEachFunctionAtom(ctx.data.vocabulary(), r->rule, [&](SymbolId f, const std::vector<int>& vars) {
        if (ContextConstrains(r->rule, f, vars)) return;
        const auto& values = ctx.data.SeenValues(f);
        for (size_t k = 0; k + 1 < values.size(); ++k) {
          const Literal le = Comparison(f, vars, Relation::kLessEqual, values[k]);
          if (Pointless(SplitCovered(ctx.data, *r, le))) continue;
          EvaluationPtr low = ctx.evaluator.Specialize(*r, le);
          EvaluationPtr high =
              ctx.evaluator.Specialize(*r, Comparison(f, vars, Relation::kGreater, values[k]));
          if (low && high) out.push_back({{low, high}, -1});
        }
      });
    }
  }
};

class ChangeRange : public SearchOperator {
 public:
  const char* name() const override { return "ChangeRange"; }
  void Propose(SearchContext& ctx, const Hypothesis& h, std::vector<Candidate>& out) override {
    for (const EvaluationPtr& r : h.rules()) {
      if (!ctx.InFocus(*r)) continue;
      for (size_t j = 0; j < r->rule.context.size(); ++j) {
        const Literal& l = r->rule.context[j];
        if (!IsComparison(l.relation) || l.relation == Relation::kAnyValue) continue;
        for (double value : ctx.data.SeenValues(l.symbol)) {
          if (value == l.value) continue;
          Literal changed = l;
          changed.value = value;
          if (EvaluationPtr ev = ctx.evaluator.Evaluate(WithReplacedLiteral(r->rule, j, changed))) {
            out.push_back({{ev}, -1});
          }
        }
      }
    }
  }
};

class MakeInterval : public SearchOperator {
 public:
  const char* name() const override { return "MakeInterval"; }
  void Propose(SearchContext& ctx, const Hypothesis& h, std::vector<Candidate>& out) override {
    for (const EvaluationPtr& r : h.rules()) {
      if (!ctx.InFocus(*r)) continue;
      for (const Literal& l : r->rule.context) {
        const bool upper = l.relation == Relation::kLessEqual || l.relation == Relation::kLess;
        const bool lower = l.relation == Relation::kGreaterEqual || l.relation == Relation::kGreater;
        if (!upper && !lower) continue;
        const std::vector<int> vars = LiteralVars(l);
        // Only one interval per atom: skip when the other bound is there already.
        bool bounded = false;
        for (const Literal& c : r->rule.context) {
          if (&c != &l && c.symbol == l.symbol && c.args == l.args && IsComparison(c.relation)) bounded = true;
        }
        if (bounded) continue;
        for (double value : ctx.data.SeenValues(l.symbol)) {
          if (upper ? value >= l.value : value <= l.value) continue;
          const Literal bound = Comparison(l.symbol, vars, upper ? Relation::kGreaterEqual : Relation::kLessEqual, value);
          if (Pointless(SplitCovered(ctx.data, *r, bound))) continue;
          if (EvaluationPtr ev = ctx.evaluator.Specialize(*r, bound)) {
            out.push_back({{ev}, -1});
          }
        }
      }
    }
  }
};

class AbstractEquality : public SearchOperator {
 public:
  const char* name() const override { return "AbstractEquality"; }
  void Propose(SearchContext& ctx, const Hypothesis& h, std::vector<Candidate>& out) override {
    for (const EvaluationPtr& r : h.rules()) {
      if (!ctx.InFocus(*r)) continue;
      for (size_t j = 0; j < r->rule.context.size(); ++j) {
        const Literal& l = r->rule.context[j];
        if (l.relation != Relation::kEqual || !AllVariables(l)) continue;
        const Literal any = Comparison(l.symbol, LiteralVars(l), Relation::kAnyValue, 0);
        if (EvaluationPtr ev = ctx.evaluator.Evaluate(WithReplacedLiteral(r->rule, j, any))) out.push_back({{ev}, -1});
      }
    }
  }
};

class AddAbstractEquality : public SearchOperator {
 public:
  const char* name() const override { return "AddAbstractEquality"; }
  void Propose(SearchContext& ctx, const Hypothesis& h, std::vector<Candidate>& out) override {
    const Vocabulary& v = ctx.data.vocabulary();
    for (const EvaluationPtr& r : h.rules()) {
      if (!ctx.InFocus(*r)) continue;
      ForEachFunctionAtom(v, r->rule, [&](SymbolId f, const std::vector<int>& vars) {
        if (!v.at(f).is_primitive() || ContextConstrains(r->rule, f, vars)) return;
        // Only worth it when some covered experience changes this atom.
        const Literal any = Comparison(f, vars, Relation::kAnyValue, 0);
        if (EvaluationPtr ev = ctx.evaluator.Specialize(*r, any)) out.push_back({{ev}, -1});
      });
    }
  }
};

}  // namespace

Rule MostSpecificRule(const Dataset& data, size_t index, const OperatorParameters& p) {
  const PreparedExperience& e = data.at(index);
  const Facts& pre = e.pre;
  std::vector<int> var_of(static_cast<size_t>(pre.num_objects()), -1);
  std::vector<int> local_of_var;
  Rule rule;
  rule.action.symbol = e.action.symbol;
  rule.action.arity = e.action.arity;
  rule.action.relation = Relation::kTrue;
  for (int i = 0; i < e.action.arity; ++i) {
    const int local = pre.IndexOf(e.action.args[static_cast<size_t>(i)]);
    if (var_of[static_cast<size_t>(local)] < 0) {
      var_of[static_cast<size_t>(local)] = static_cast<int>(local_of_var.size());
      local_of_var.push_back(local);
    }
    rule.action.args[static_cast<size_t>(i)] = Term::Var(var_of[static_cast<size_t>(local)]);
  }
  const size_t num_action_vars = local_of_var.size();
  // Changed objects, in the order the change lists them, as deictic references.
  std::vector<int> changed;
  auto note = [&](const GroundAtom& a) {
    for (int i = 0; i < a.arity; ++i) {
      const int local = pre.IndexOf(a.args[static_cast<size_t>(i)]);
      if (local >= 0 && var_of[static_cast<size_t>(local)] < 0 &&
          std::find(changed.begin(), changed.end(), local) == changed.end()) {
        changed.push_back(local);
      }
    }
  };
  for (const auto& a : e.change.deleted) note(a);
  for (const auto& a : e.change.added) note(a);
  for (const auto& vc : e.change.values) note(vc.atom);
  if (static_cast<int>(changed.size()) > p.max_explain_references) changed.clear();
  for (int local : changed) {
    if (static_cast<int>(local_of_var.size()) >= MaxVariables(p.language)) break;
    var_of[static_cast<size_t>(local)] = static_cast<int>(local_of_var.size());
    local_of_var.push_back(local);
  }
  // Drop references from the last until the context describes every one uniquely.
  while (true) {
    std::vector<int> vars(local_of_var.size());
    for (size_t v = 0; v < vars.size(); ++v) vars[v] = static_cast<int>(v);
    rule.context = ContextOver(pre, local_of_var, vars, p.explain_negations);
    if (local_of_var.size() == num_action_vars) break;
    if (InLanguage(rule, p.language) && ContextMatcher(rule).Covers(pre, e.action, nullptr)) break;
    local_of_var.pop_back();
  }
  Canonicalize(rule);
  return rule;
}

std::vector<std::unique_ptr<SearchOperator>> MakeAllOperators() {
  std::vector<std::unique_ptr<SearchOperator>> ops;
  ops.push_back(std::make_unique<ExplainExperiences>());
  ops.push_back(std::make_unique<DropContextLiterals>());
  ops.push_back(std::make_unique<DropReferences>());
  ops.push_back(std::make_unique<DropRules>());
  ops.push_back(std::make_unique<SplitOnLiterals>());
  ops.push_back(std::make_unique<AddLiterals>());
  ops.push_back(std::make_unique<AddReferences>());
  ops.push_back(std::make_unique<AddNarrowedReferences>());
  ops.push_back(std::make_unique<DropAndSplitOnLiterals>());
  ops.push_back(std::make_unique<GeneralizeEquality>());
  ops.push_back(std::make_unique<SplitOnEqualities>());
  ops.push_back(std::make_unique<SplitOnInequalities>());
  ops.push_back(std::make_unique<ChangeRange>());
  ops.push_back(std::make_unique<MakeInterval>());
  ops.push_back(std::make_unique<AbstractEquality>());
  ops.push_back(std::make_unique<AddAbstractEquality>());
  return ops;
}

std::unique_ptr<SearchOperator> MakeOperator(const std::string& name) {
  for (auto& op : MakeAllOperators()) {
    if (name == op->name()) return std::move(op);
  }
  return nullptr;
}

}  // namespace rulelab::learn
