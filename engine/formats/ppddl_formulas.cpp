#include "engine/formats/ppddl_formulas.h"

#include <algorithm>
#include <cstring>

namespace rulelab::ppddl {

namespace {

bool Occurs(const Conj& c, int var) {
  for (const Lit& l : c.lits) {
    for (const Arg& a : l.args) {
      if (a.variable && a.var == var) return true;
    }
  }
  return false;
}

// a ∧ b, with duplicates removed and a literal next to its negation giving false.
Conj And(Conj a, const Conj& b) {
  if (a.falsum || b.falsum) return Conj::False();
  for (const Lit& l : b.lits) {
    if (std::find(a.lits.begin(), a.lits.end(), l.Negated()) != a.lits.end()) return Conj::False();
    if (std::find(a.lits.begin(), a.lits.end(), l) == a.lits.end()) a.lits.push_back(l);
  }
  return a;
}

}  // namespace

FormulaTranslator::FormulaTranslator(Vocabulary& vocabulary,
                                     const std::map<std::string, ObjectId>& object_ids,
                                     std::map<std::string, SymbolId> predicate_symbols,
                                     std::map<std::string, SymbolId> type_symbols, std::optional<SymbolId> equality,
                                     std::string source)
    : vocabulary_(vocabulary),
      object_ids_(object_ids),
      predicates_(std::move(predicate_symbols)),
      types_(std::move(type_symbols)),
      equality_(equality),
      source_(std::move(source)) {}

Result<Arg> FormulaTranslator::Resolve(const Term& t, const Env& env) const {
  const std::string l = Lower(t.name);
  if (t.variable) {
    for (auto it = env.rbegin(); it != env.rend(); ++it) {
      if (it->first == l) return it->second;
    }
    return Error::Semantic(Where(source_, t.pos) + ": free variable '" + t.name + "'");
  }
  auto o = object_ids_.find(l);
  if (o == object_ids_.end()) return Error::Semantic(Where(source_, t.pos) + ": undeclared object '" + t.name + "'");
  Arg a;
  a.object = o->second;
  return a;
}

Result<Conj> FormulaTranslator::AtomConj(const std::string& predicate, const std::vector<Arg>& args, const Pos& pos) {
  auto p = predicates_.find(Lower(predicate));
  if (p == predicates_.end()) return Error::Semantic(Where(source_, pos) + ": undeclared predicate '" + predicate + "'");
  return Conj{false, {Lit{p->second, args, true}}};
}

Conj FormulaTranslator::Equality(const Arg& a, const Arg& b) const {
  if (a == b) return Conj{};
  if (!a.variable && !b.variable) return Conj::False();
  // Equality is symmetric: one order of the arguments, so that equal(x y) and equal(y x)
  // are recognised as one condition.
  return Conj{false, {Lit{*equality_, {std::min(a, b), std::max(a, b)}, true}}};
}

Result<Conj> FormulaTranslator::TypeOf(const Arg& v, const Type& t, const Pos& pos) {
  const std::vector<std::string> simple = Signature::Simple(t);
  if (simple.empty()) return Conj{};
  Conj negations;
  for (const auto& name : simple) {
    auto s = types_.find(name);
    if (s == types_.end()) return Error::Semantic(Where(source_, pos) + ": undeclared type '" + name + "'");
    if (simple.size() == 1) return Conj{false, {Lit{s->second, {v}, true}}};
    negations = And(negations, Conj{false, {Lit{s->second, {v}, false}}});
  }
  return Negate(negations, pos);  // (either a b): not (not a and not b)
}

Result<Lit> FormulaTranslator::AsLiteral(const Conj& c, const Pos& pos) {
  if (c.lits.size() == 1) return c.lits.front();
  return Derive(c, {}, Quantifier::kExists, pos);
}

Result<Conj> FormulaTranslator::Negate(const Conj& c, const Pos& pos) {
  if (c.falsum) return Conj{};
  if (c.lits.empty()) return Conj::False();
  RULELAB_ASSIGN_OR_RETURN(Lit l, AsLiteral(c, pos));
  return Conj{false, {l.Negated()}};
}

Result<Conj> FormulaTranslator::Translate(const Formula& f, Env& env) {
  switch (f.kind) {
    case FormulaKind::kAtom: {
      std::vector<Arg> args;
      for (const Term& t : f.terms) {
        RULELAB_ASSIGN_OR_RETURN(Arg a, Resolve(t, env));
        args.push_back(a);
      }
      return AtomConj(f.predicate, args, f.pos);
    }
    case FormulaKind::kEqual: {
      RULELAB_ASSIGN_OR_RETURN(Arg a, Resolve(f.terms[0], env));
      RULELAB_ASSIGN_OR_RETURN(Arg b, Resolve(f.terms[1], env));
      if (!equality_ && !(a == b) && (a.variable || b.variable)) {
        return Error::Internal(Where(source_, f.pos) + ": equality used but no equality symbol was made");
      }
      return Equality(a, b);
    }
    case FormulaKind::kAnd: {
      Conj out;
      for (const Formula& c : f.children) {
        RULELAB_ASSIGN_OR_RETURN(Conj part, Translate(c, env));
        out = And(std::move(out), part);
        if (out.falsum) return out;
      }
      return out;
    }
    case FormulaKind::kNot: {
      RULELAB_ASSIGN_OR_RETURN(Conj c, Translate(f.children.front(), env));
      return Negate(c, f.pos);
    }
    case FormulaKind::kOr: {
      Conj none;  // not f1 and not f2 ...
      for (const Formula& c : f.children) {
        RULELAB_ASSIGN_OR_RETURN(Conj part, Translate(c, env));
        RULELAB_ASSIGN_OR_RETURN(Conj negated, Negate(part, c.pos));
        none = And(std::move(none), negated);
        if (none.falsum) return Conj{};
      }
      return Negate(none, f.pos);
    }
    case FormulaKind::kImply: {
      RULELAB_ASSIGN_OR_RETURN(Conj a, Translate(f.children[0], env));
      RULELAB_ASSIGN_OR_RETURN(Conj b, Translate(f.children[1], env));
      RULELAB_ASSIGN_OR_RETURN(Conj not_b, Negate(b, f.children[1].pos));
      return Negate(And(a, not_b), f.pos);  // not (a and not b)
    }
    case FormulaKind::kExists: return Quantified(f, env, true);
    case FormulaKind::kForall: return Quantified(f, env, false);
  }
  return Error::Internal("unknown formula kind");
}

Result<Conj> FormulaTranslator::NegatedConj(const Formula& f, Env& env) {
  switch (f.kind) {
    case FormulaKind::kNot: return Translate(f.children.front(), env);
    case FormulaKind::kImply: {  // not (a → b) = a ∧ not b
      RULELAB_ASSIGN_OR_RETURN(Conj a, Translate(f.children[0], env));
      RULELAB_ASSIGN_OR_RETURN(Conj b, Translate(f.children[1], env));
      RULELAB_ASSIGN_OR_RETURN(Conj not_b, Negate(b, f.children[1].pos));
      return And(a, not_b);
    }
    case FormulaKind::kOr: {  // not (a ∨ b) = not a ∧ not b
      Conj out;
      for (const Formula& c : f.children) {
        RULELAB_ASSIGN_OR_RETURN(Conj part, Translate(c, env));
        RULELAB_ASSIGN_OR_RETURN(Conj negated, Negate(part, c.pos));
        out = And(std::move(out), negated);
        if (out.falsum) return out;
      }
      return out;
    }
    default: {
      RULELAB_ASSIGN_OR_RETURN(Conj c, Translate(f, env));
      return Negate(c, f.pos);
    }
  }
}

Result<Conj> FormulaTranslator::Quantified(const Formula& f, Env& env, bool exists) {
  const size_t frame = env.size();
  std::vector<int> bound;
  Conj types;
  for (const TypedName& v : f.variables) {
    Arg a;
    a.variable = true;
    a.var = NewVariable();
    bound.push_back(a.var);
    RULELAB_ASSIGN_OR_RETURN(Conj t, TypeOf(a, v.type, v.pos));
    types = And(std::move(types), t);
    env.emplace_back(Lower(v.name), a);
  }
  auto result = exists ? Exists(f, env, bound, types) : Forall(f, env, bound, types);
  env.resize(frame);
  return result;
}

bool FormulaTranslator::Mentions(const Conj& c, const std::vector<int>& bound) {
  return std::any_of(bound.begin(), bound.end(), [&](int v) { return Occurs(c, v); });
}

// E v: types ∧ body. A body that does not mention the bound variables holds or fails whatever
// they are (there is at least one object).
Result<Conj> FormulaTranslator::Exists(const Formula& f, Env& env, const std::vector<int>& bound, const Conj& types) {
  RULELAB_ASSIGN_OR_RETURN(Conj body, Translate(f.children.front(), env));
  const Conj c = And(types, body);
  if (c.falsum || c.lits.empty() || !Mentions(c, bound)) return c;
  RULELAB_ASSIGN_OR_RETURN(Lit l, Derive(c, bound, Quantifier::kExists, f.pos));
  return Conj{false, {l}};
}

// forall distributes over and, so each conjunct g of the body is quantified on its own:
//   a literal l, untyped:  All v: l
//   anything else:         not E v: types ∧ (not g)
// with (not g) pushed one level in (not (or a b) = not a ∧ not b, ...), so that the derived
// symbol takes only g's free variables, not those g's parts are quantified over.
Result<Conj> FormulaTranslator::Forall(const Formula& f, Env& env, const std::vector<int>& bound, const Conj& types) {
  std::vector<const Formula*> conjuncts;
  auto flatten = [&](auto&& self, const Formula& g) -> void {
    if (g.kind == FormulaKind::kAnd) {
      for (const Formula& c : g.children) self(self, c);
    } else {
      conjuncts.push_back(&g);
    }
  };
  flatten(flatten, f.children.front());
  Conj out;
  for (const Formula* g : conjuncts) {
    const bool literal = g->kind == FormulaKind::kAtom || g->kind == FormulaKind::kEqual ||
                         (g->kind == FormulaKind::kNot && (g->children[0].kind == FormulaKind::kAtom ||
                                                           g->children[0].kind == FormulaKind::kEqual));
    if (literal && types.lits.empty()) {
      RULELAB_ASSIGN_OR_RETURN(Conj c, Translate(*g, env));
      if (c.falsum) return Conj::False();
      if (!c.lits.empty() && Mentions(c, bound)) {
        RULELAB_ASSIGN_OR_RETURN(Lit d, Derive(c, bound, Quantifier::kAll, g->pos));
        c = Conj{false, {d}};
      }
      out = And(std::move(out), c);
    } else {
      RULELAB_ASSIGN_OR_RETURN(Conj negated, NegatedConj(*g, env));
      if (negated.falsum) continue;  // g holds whatever v is
      if (!Mentions(negated, bound)) {
        RULELAB_ASSIGN_OR_RETURN(Conj c, Negate(negated, g->pos));
        out = And(std::move(out), c);
        continue;
      }
      const Conj inner = And(types, negated);
      if (inner.falsum) continue;
      RULELAB_ASSIGN_OR_RETURN(Lit d, Derive(inner, bound, Quantifier::kExists, g->pos));
      out = And(std::move(out), Conj{false, {d.Negated()}});
    }
    if (out.falsum) return out;
  }
  return out;
}

std::string FormulaTranslator::FreshName(const std::string& stem) {
  while (true) {
    const std::string name = stem + "-" + std::to_string(next_name_++);
    bool taken = false;
    for (const Symbol& s : vocabulary_.symbols()) taken = taken || Lower(s.name) == name;
    if (!taken) return name;
  }
}

Result<Lit> FormulaTranslator::Derive(const Conj& c, const std::vector<int>& bound, Quantifier q, const Pos& pos) {
  // The symbol's arguments: free variables and constants in order of first occurrence; then
  // the bound variables that occur.
  std::vector<Arg> params;
  std::vector<int> quantified;
  for (const Lit& l : c.lits) {
    for (const Arg& a : l.args) {
      const bool is_bound = a.variable && std::find(bound.begin(), bound.end(), a.var) != bound.end();
      if (is_bound) {
        if (std::find(quantified.begin(), quantified.end(), a.var) == quantified.end()) quantified.push_back(a.var);
      } else if (std::find(params.begin(), params.end(), a) == params.end()) {
        params.push_back(a);
      }
    }
  }
  if (params.size() > static_cast<size_t>(kMaxArity)) {
    return Error::Unsupported(Where(source_, pos) + ": this formula has " + std::to_string(params.size()) +
                              " free variables and constants; rulelab's derived symbols take at most " +
                              std::to_string(kMaxArity));
  }
  if (params.size() + quantified.size() > static_cast<size_t>(kMaxVariables)) {
    return Error::Unsupported(Where(source_, pos) + ": this formula uses more than " + std::to_string(kMaxVariables) +
                              " variables");
  }
  Definition d;
  d.quantifier = q;
  d.quantifier_written = !quantified.empty();
  d.num_vars = static_cast<int>(params.size() + quantified.size());
  auto index_of = [&](const Arg& a) -> int8_t {
    if (a.variable) {
      auto it = std::find(quantified.begin(), quantified.end(), a.var);
      if (it != quantified.end()) return static_cast<int8_t>(params.size() + static_cast<size_t>(it - quantified.begin()));
    }
    return static_cast<int8_t>(std::find(params.begin(), params.end(), a) - params.begin());
  };
  std::string key = std::to_string(static_cast<int>(q)) + "/" + std::to_string(params.size()) + "/" +
                    std::to_string(d.num_vars) + ":";
  for (const Lit& l : c.lits) {
    DefinitionLiteral dl;
    dl.symbol = l.symbol;
    dl.arity = static_cast<uint8_t>(l.args.size());
    dl.positive = l.positive;
    key += (l.positive ? "+" : "-") + std::to_string(l.symbol) + "(";
    for (size_t i = 0; i < l.args.size(); ++i) {
      dl.vars[i] = index_of(l.args[i]);
      key += std::to_string(dl.vars[i]) + " ";
    }
    key += ")";
    d.body.push_back(dl);
  }
  auto found = derived_.find(key);
  SymbolId id;
  if (found != derived_.end()) {
    id = found->second;
  } else {
    Symbol s;
    s.name = FreshName(!quantified.empty() ? (q == Quantifier::kAll ? "forall" : "exists") : "and");
    s.arity = static_cast<int>(params.size());
    s.kind = SymbolKind::kConjunction;
    s.definition = d;
    auto added = vocabulary_.Add(s);
    if (!added.ok()) return added.error().WithContext(Where(source_, pos));
    id = added.value();
    derived_.emplace(key, id);
  }
  return Lit{id, params, true};
}

}  // namespace rulelab::ppddl
