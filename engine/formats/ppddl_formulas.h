// PPDDL formulas as conjunctions of rulelab literals (the import's first half; ppddl_model.h).
//
// A rule context is a conjunction of literals, so every formula is turned into one:
//   atom p(t...)            the literal p(t...)            (a type t of a variable: t(?x))
//   (= a b)                 equal(a b), over the static predicate the import adds; two
//                           constants are decided at once
//   (and f...)              the literals of all parts
//   (not f)                 the negated literal when f is one literal; otherwise a derived
//                           conjunction symbol d(free...) <-- f, negated
//   (or f...), (imply a b)  not (and (not f)...), (or (not a) b)
//   (exists (?v - t) f)     d(free...) <-- E v  t(v) f       (a conjunction symbol, quantifier E)
//   (forall (?v) f)         for each conjunct g of f: d(free...) <-- All v  g  when g is a
//                           literal and v untyped; else not d(free...), d <-- E v  t(v) (not g)
//                           (forall distributes over and; conjuncts without v stay as they are)
// where free... are the formula's free variables and the constants it mentions (a derived
// symbol's definition names only variables), at most kMaxArity of them. Identical definitions
// share one symbol. Existential variables never become deictic references: those must be
// unique in a NID rule (coverage.h), which PPDDL's exists does not ask for.
#pragma once

#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/formats/ppddl_ast.h"
#include "engine/formats/ppddl_check.h"
#include "engine/logic/rule.h"

namespace rulelab::ppddl {

// An argument while translating: a variable (an id unique within one translation) or an object.
struct Arg {
  bool variable = false;
  int var = 0;
  ObjectId object = 0;
  auto operator<=>(const Arg&) const = default;
};

struct Lit {
  SymbolId symbol = 0;
  std::vector<Arg> args;
  bool positive = true;
  auto operator<=>(const Lit&) const = default;
  Lit Negated() const {
    Lit l = *this;
    l.positive = !l.positive;
    return l;
  }
};

// A conjunction of literals, or false. The empty conjunction is true.
struct Conj {
  bool falsum = false;
  std::vector<Lit> lits;
  static Conj False() { return Conj{true, {}}; }
};

// Variables in scope while translating: lowercased name → its argument, innermost last.
using Env = std::vector<std::pair<std::string, Arg>>;

class FormulaTranslator {
 public:
  // REQUIRES: `vocabulary` already holds the predicates and types the formulas use; derived
  // symbols are added to it. `object_ids` maps lowercased object names to ids.
  FormulaTranslator(Vocabulary& vocabulary,
                    const std::map<std::string, ObjectId>& object_ids,
                    std::map<std::string, SymbolId> predicate_symbols, std::map<std::string, SymbolId> type_symbols,
                    std::optional<SymbolId> equality, std::string source);

  // The conjunction a formula stands for, under `env` (its free variables).
  Result<Conj> Translate(const Formula& f, Env& env);
  // The literals saying that variable `v` has type `t` (none for object).
  Result<Conj> TypeOf(const Arg& v, const Type& t, const Pos& pos);
  // One literal equivalent to `c` (a derived symbol when c has several); REQUIRES !c.falsum and
  // c non-empty.
  Result<Lit> AsLiteral(const Conj& c, const Pos& pos);
  // not c, as a conjunction.
  Result<Conj> Negate(const Conj& c, const Pos& pos);
  // The literal of an atom or an equality between two arguments (may be decided: true/false).
  Result<Conj> AtomConj(const std::string& predicate, const std::vector<Arg>& args, const Pos& pos);
  Conj Equality(const Arg& a, const Arg& b) const;
  // A fresh variable id; ids below `n` are then never handed out (they are a rule's own).
  int NewVariable() { return next_var_++; }
  void ReserveVariables(int n) { next_var_ = std::max(next_var_, n); }
  // The argument a term stands for under `env`.
  Result<Arg> Resolve(const Term& t, const Env& env) const;
  std::optional<SymbolId> equality() const { return equality_; }
  // The file that error locations name.
  void set_source(std::string source) { source_ = std::move(source); }

 private:
  Result<Conj> Quantified(const Formula& f, Env& env, bool exists);
  Result<Conj> Exists(const Formula& f, Env& env, const std::vector<int>& bound, const Conj& types);
  Result<Conj> Forall(const Formula& f, Env& env, const std::vector<int>& bound, const Conj& types);
  // not f as a conjunction, with the negation pushed one level in.
  Result<Conj> NegatedConj(const Formula& f, Env& env);
  static bool Mentions(const Conj& c, const std::vector<int>& bound);
  // A conjunction symbol for `c` quantifying `bound` (only those that occur) with `q`; the
  // literal over its free variables and constants.
  Result<Lit> Derive(const Conj& c, const std::vector<int>& bound, Quantifier q, const Pos& pos);
  std::string FreshName(const std::string& stem);

  Vocabulary& vocabulary_;
  const std::map<std::string, ObjectId>& object_ids_;
  std::map<std::string, SymbolId> predicates_;
  std::map<std::string, SymbolId> types_;
  std::optional<SymbolId> equality_;
  std::string source_;
  std::map<std::string, SymbolId> derived_;  // definition key → symbol
  int next_var_ = 0;
  int next_name_ = 1;
};

}  // namespace rulelab::ppddl
