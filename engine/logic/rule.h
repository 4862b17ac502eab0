// Noisy indeterministic deictic (NID) rules and rule sets (Pasula et al. 2007, §4.1;
// docs/design.md §2.1).
//
// A Rule is a value type: an action with variables, a context of literals and function
// comparisons over the action's variables and deictic references, outcomes with
// probabilities, and the probability of the noise outcome. A RuleSet holds the rules plus
// the parameters of its default rule, which are always recomputed from the data (score.h).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/logic/state.h"

namespace rulelab {

// A rule argument: a variable (0, 1, ... written X Y Z V W U) or a constant object.
class Term {
 public:
  constexpr Term() = default;
  static constexpr Term Var(int v) { return Term(-(v + 1)); }
  static constexpr Term Object(ObjectId o) { return Term(o); }
  constexpr bool is_var() const { return raw_ < 0; }
  constexpr int var() const { return -raw_ - 1; }   // REQUIRES: is_var()
  constexpr ObjectId object() const { return raw_; }  // REQUIRES: !is_var()
  auto operator<=>(const Term&) const = default;
  bool operator==(const Term&) const = default;
  constexpr int32_t raw() const { return raw_; }

 private:
  constexpr explicit Term(int32_t raw) : raw_(raw) {}
  int32_t raw_ = 0;
};

// How a literal relates its atom to a truth value or number.
enum class Relation : uint8_t {
  kTrue,          // p(X)      context: holds;          outcome: becomes true
  kFalse,         // -p(X)     context: does not hold;  outcome: becomes false
  kEqual,         // f(X)=3    context: equals 3;       outcome: is set to 3
  kLess,          // f(X)<3    context only
  kLessEqual,     // f(X)<=3   context only
  kGreater,       // f(X)>3    context only
  kGreaterEqual,  // f(X)>=3   context only
  kAnyValue,      // f(X)=?    context only: f(X) has a value, which += outcomes change
  kIncrement,     // f(X)+=2   outcome only
};

bool IsComparison(Relation r);  // kEqual..kAnyValue: a function literal in a context

// A literal of a rule: a symbol over terms with a relation (and a number for functions).
struct Literal {
  SymbolId symbol = 0;
  uint8_t arity = 0;
  std::array<Term, kMaxArity> args{};
  Relation relation = Relation::kTrue;
  double value = 0;  // for kEqual..kGreaterEqual and kIncrement

  bool is_function_literal() const { return relation != Relation::kTrue && relation != Relation::kFalse; }
  bool positive() const { return relation != Relation::kFalse; }
  auto operator<=>(const Literal&) const = default;
  bool operator==(const Literal&) const = default;
};

// A set of changes with its probability. An empty change list is the no-change outcome.
struct Outcome {
  std::vector<Literal> changes;  // kTrue, kFalse, kEqual (set) or kIncrement
  double probability = 0;
  bool operator==(const Outcome&) const = default;
};

struct Rule {
  Literal action;                 // an action symbol over variables (kTrue)
  std::vector<Literal> context;   // in canonical order (see Canonicalize)
  std::vector<Outcome> outcomes;  // without the noise outcome
  double noise_probability = 0;

  // 1 + the largest variable used anywhere in the rule.
  int NumVariables() const;
  // Variables of the context that are not arguments of the action: the deictic references.
  std::vector<int> DeicticReferences() const;
  // PEN(r) of Pasula et al. 2007: literals in the context plus literals in all outcomes.
  int Penalty() const;
  bool operator==(const Rule&) const = default;
};

// The default rule is implicit: every experience covered by no rule or by two or more
// falls to it; its noise probability is recomputed from those experiences (score.h).
struct RuleSet {
  std::vector<Rule> rules;
  double default_noise_probability = 0.5;  // p_noise of the default rule; p_nochange = 1 - it
  bool operator==(const RuleSet&) const = default;
};

// Checks that a rule means something: its action is an action symbol; context literals are
// predicates (true/false) or function comparisons; outcomes change only primitives, with
// true/false, "=" or "+="; every outcome variable is bound by the action or the context;
// probabilities lie in [0, 1] and sum to 1 within `tolerance`; arities match.
Status ValidateRule(const Vocabulary& v, const Rule& rule, double tolerance = 1e-6);

// Sorts a context (positive predicates, then function literals, then negated predicates,
// each by symbol and arguments, as libPRADA writes them) and an outcome's changes (positive
// before negative), removing duplicates, so that equal rules compare and print equally.
void Canonicalize(Rule& rule);
void CanonicalizeLiterals(std::vector<Literal>& literals);  // the same for one literal list
bool CanonicalLess(const Literal& a, const Literal& b);      // the order Canonicalize uses

// A rule as the thesis writes it: the action and context on one line, then one line per
// outcome with its probability, the noise outcome last:
//   grab(X) : on(X Y) clear(X)
//     0.79  inhand(X) -on(X Y) -upright(X)
//     0.21  <noise>
std::string FormatRule(const Vocabulary& v, const Rule& rule);
// The rule set, rules separated by blank lines, the default rule last.
std::string FormatRuleSet(const Vocabulary& v, const RuleSet& rules);

// The thesis's notation of a term ("X", "61"), a literal ("-on(X Y)") and a conjunction
// ("on(X Y) clear(X)"); whole rules are FormatRule's.
std::string ToString(const Vocabulary& v, const Term& t);
std::string ToString(const Vocabulary& v, const Literal& l);
std::string ToString(const Vocabulary& v, const std::vector<Literal>& ls);  // space-separated

}  // namespace rulelab
