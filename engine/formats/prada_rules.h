// libPRADA's rules files.
//
//   #rules = 2
//   # Rule #0  (1 out of 2)
//   ACTION:
//     default()
//   CONTEXT:
//     --
//   OUTCOMES:
//     0.5 <no-change>
//     0.5 <noise>
//
//   # Rule #1  (2 out of 2)
//   ACTION:
//     grab(X)
//   CONTEXT:
//     on(X Y) clear(X) size(X)<=2 f(Y)=?
//   OUTCOMES:
//     0.79 inhand(X) -on(X Y) f(Y)+=1
//     0.21 <noise>
//
// Variables are X Y Z V W U (then A B C ...); numbers are objects. The default rule is
// recognised by its action default() and read into RuleSet::default_noise_probability.
// Every variable of an outcome must appear in the action or the context; outcomes change
// only primitive symbols; probabilities lie in [0, 1] and sum to 1 within 1e-6 per rule.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/core/result.h"
#include "engine/logic/rule.h"

namespace rulelab::prada {

Result<RuleSet> ParseRules(const Vocabulary& v, std::string_view text, const std::string& source);
Result<RuleSet> ReadRules(const Vocabulary& v, const std::string& path);

// libPRADA's layout, default rule first; probabilities written in shortest round-trip form.
// ParseRules(WriteRules(r)) == r for a canonical rule set (see Canonicalize in rule.h).
std::string WriteRules(const Vocabulary& v, const RuleSet& rules);

// A rule that libPRADA's reader would refuse, and why. libPRADA itself cannot run here; these
// are the constraints of its reader (RuleSet::read, Rule::read, Literal::get and
// Rule::sanityCheck in its rules.cpp and literals.cpp), checked on the rules as WriteRules
// writes them:
//  - variables are X Y Z V W U (rulelab names a seventh one A, which libPRADA cannot read);
//  - objects are numbers 10..99 (below 10 it reads a variable; above 99 it halts);
//  - no deictic reference occurs only in negated literals (sanityCheck halts on them).
// WriteRules' own layout (default rule first, negated literals last, no duplicate literals,
// probabilities summing to 1) meets the rest.
struct PradaReaderProblem {
  size_t rule = 0;  // 1-based, the "Rule #k" of WriteRules' numbering (0 is the default rule)
  std::string message;
};
std::vector<PradaReaderProblem> PradaReaderProblems(const Vocabulary& v, const RuleSet& rules);

}  // namespace rulelab::prada
