// The syntax tree of a PPDDL 1.0 domain or problem (Younes & Littman 2004; the grammar that
// the IPPC's reference simulator, mdpsim, parses), for the subset rulelab reads and writes.
//
// A tree keeps names as they were spelled (PPDDL is case-insensitive: lookups compare
// lowercased names; ppddl_check.h does them) and the 1-based line and column of every node, so
// that later stages can point at the construct they refuse. Numbers keep their text ("2/5",
// "0.4") so that writing a parsed tree reproduces it. The tree is plain data; positions are part
// of no stage except error messages (the writer ignores them).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace rulelab::ppddl {

struct Pos {
  int line = 0;
  int column = 0;
  bool operator==(const Pos&) const = default;
};

// A type as written after '-': one name, or (either a b ...). Empty means `object`.
struct Type {
  std::vector<std::string> names;
  bool either = false;  // written as (either ...), even with one name
  bool operator==(const Type&) const = default;
};

// A parameter, a quantified variable, a constant or an object with its type.
struct TypedName {
  std::string name;  // variables include the '?'
  Type type;
  Pos pos;
};

// A term of an atom: a variable (?x) or a constant/object name.
struct Term {
  std::string name;
  bool variable = false;
  Pos pos;
};

enum class FormulaKind { kAtom, kEqual, kNot, kAnd, kOr, kImply, kExists, kForall };

struct Formula {
  FormulaKind kind = FormulaKind::kAnd;
  Pos pos;
  std::string predicate;              // kAtom
  std::vector<Term> terms;            // kAtom (its arguments), kEqual (the two sides)
  std::vector<Formula> children;      // kNot: 1; kAnd, kOr: any; kImply: 2; kExists, kForall: 1
  std::vector<TypedName> variables;   // kExists, kForall
};

// A probability as written: "0.4", ".4", "2/5", "1".
struct Number {
  std::string text;
  double value = 0;
};

enum class EffectKind { kAdd, kDelete, kAnd, kWhen, kForall, kProbabilistic };

struct Effect {
  EffectKind kind = EffectKind::kAnd;
  Pos pos;
  std::string predicate;              // kAdd, kDelete
  std::vector<Term> terms;            // kAdd, kDelete
  std::vector<Formula> condition;     // kWhen: exactly one
  std::vector<Effect> children;       // kAnd: any; kWhen, kForall: 1; kProbabilistic: one per outcome
  std::vector<Number> probabilities;  // kProbabilistic: one per child
  std::vector<TypedName> variables;   // kForall
};

struct Requirement {
  std::string name;  // with the colon: ":typing"
  Pos pos;
};

struct TypeDeclaration {
  std::string name;
  Type parent;  // empty: object
  Pos pos;
};

struct PredicateDeclaration {
  std::string name;
  std::vector<TypedName> parameters;
  Pos pos;
};

struct Action {
  std::string name;
  Pos pos;
  std::vector<TypedName> parameters;
  std::optional<Formula> precondition;
  std::optional<Effect> effect;
};

struct Domain {
  std::string source;  // the file (or label) it was read from, for error locations
  std::string name;
  Pos pos;
  std::vector<Requirement> requirements;
  std::vector<TypeDeclaration> types;
  std::vector<TypedName> constants;
  std::vector<PredicateDeclaration> predicates;
  std::vector<Action> actions;
};

// A ground atom of :init.
struct InitAtom {
  std::string predicate;
  std::vector<Term> terms;
  Pos pos;
};

// (:metric maximize (reward)) and the like: the direction and the fluent's name.
struct Metric {
  bool maximize = true;
  std::string fluent;
  Pos pos;
};

struct Problem {
  std::string source;
  std::string name;
  std::string domain;  // the name after :domain
  Pos pos;
  Pos domain_pos;
  std::vector<Requirement> requirements;
  std::vector<TypedName> objects;
  std::vector<InitAtom> init;
  std::optional<Formula> goal;
  std::optional<Number> goal_reward;
  Pos goal_reward_pos;
  std::optional<Metric> metric;
};

// Everything one file defines, in file order (IPPC files often hold a domain and a problem).
struct Document {
  std::vector<Domain> domains;
  std::vector<Problem> problems;
};

// "file:line:column" of a node.
std::string Where(const std::string& source, const Pos& pos);
// PPDDL names compare case-insensitively; this is the key they are compared by.
std::string Lower(const std::string& name);

}  // namespace rulelab::ppddl
