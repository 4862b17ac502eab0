// The search operators of Pasula, Zettlemoyer & Kaelbling (2007, §5.2), each proposing
// alternative rule sets (candidates) derived from the current hypothesis.
//
// A candidate adds rules (integrated as in Fig. 4: each replaces the rules it overlaps) or
// drops one. Operators evaluate the rules they propose (coverage and outcomes, cached) and
// leave out rules that cover nothing and specialisations that cannot change anything.
//
//   ExplainExperiences     a rule for an experience no rule covers: the most specific context
//                          over the action's arguments and the changed objects (as deictic
//                          references), then trimmed literal by literal while the score rises
//   DropContextLiterals    a rule without one context literal
//   DropReferences         a rule without a deictic reference and every literal naming it
//   DropRules              the rule set without one rule
//   SplitOnLiterals        a rule replaced by two: with a literal and with its negation
//   AddLiterals            a rule with one more literal (positive or negated)
//   AddReferences          a rule with a new deictic reference, described by one literal
//   GeneralizeEquality     f(X)=c replaced by f(X)<=c, or by f(X)>=c
//   SplitOnEqualities      a rule replaced by one rule per value c seen of f: f(X)=c
//   SplitOnInequalities    a rule replaced by two: f(X)<=c and f(X)>c
//   ChangeRange            the constant of a comparison replaced by another value seen
//   MakeInterval           a one-sided comparison f(X)<=c given a lower bound f(X)>=c'
//   AbstractEquality       f(X)=c replaced by f(X)=?, so outcomes can say f(X)+=d
//   AddAbstractEquality    f(X)=? added to a rule
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/core/rng.h"
#include "engine/learn/hypothesis.h"
#include "engine/learn/parameters.h"
#include "engine/learn/rule_language.h"

namespace rulelab::learn {

struct SearchContext {
  const Dataset& data;
  RuleEvaluator& evaluator;
  const ScoreParameters& score;
  const OperatorParameters& parameters;
  // When set, a focused search (incremental learning): ExplainExperiences only explains these
  // experiences, and the other operators only change rules of these experiences' actions.
  const std::vector<uint32_t>* focus = nullptr;

  bool InFocus(const RuleEvaluation& r) const;
  bool InFocus(uint32_t experience) const;
  // Whether a candidate rule is in the search's rule language.
  bool Admits(const Rule& rule) const { return InLanguage(rule, parameters.language); }
};

struct Candidate {
  std::vector<EvaluationPtr> add;  // integrated in order
  int drop = -1;                   // index of a rule to remove, or -1
  Hypothesis Apply(const Hypothesis& h) const;
};

class SearchOperator {
 public:
  virtual ~SearchOperator() = default;
  virtual const char* name() const = 0;
  // Appends the candidates derived from `h`; appends nothing when the operator does not apply.
  virtual void Propose(SearchContext& ctx, const Hypothesis& h, std::vector<Candidate>& out) = 0;
};

// Every operator above, in that order.
std::vector<std::unique_ptr<SearchOperator>> MakeAllOperators();
// One operator by name, or nullptr.
std::unique_ptr<SearchOperator> MakeOperator(const std::string& name);

// ExplainExperiences' first rule for experience `index`: Pasula's steps 1 and 2 (exposed for
// tests). Changed objects whose description is not unique, or would take the rule out of the
// rule language, are not made references.
Rule MostSpecificRule(const Dataset& data, size_t index, const OperatorParameters& p);

}  // namespace rulelab::learn
