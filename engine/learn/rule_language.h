// The rule languages the search may use (issue 14). The language decides which candidate
// rules the operators propose; the score and the semantics of coverage are the same in both.
//
//  - extended (the default): rulelab's. A deictic reference may be described by negated
//    literals only ("the one object that is not upright"), which unique binding makes well
//    defined, and a rule may use up to kMaxVariables variables.
//  - prada: exactly libPRADA's candidate restrictions (its learn_searchOperators.cpp), so
//    that libPRADA reads every rules file learned under it:
//      * no deictic reference occurs only in negated literals (libPRADA's ExplainExperiences,
//        DropContextLiterals and DropReferences reject such candidates, and its reader's
//        Rule::sanityCheck halts on them);
//      * AddReferences describes a new reference by a positive predicate literal only;
//      * at most six variables, the names libPRADA's reader knows: X Y Z V W U.
#pragma once

#include "engine/learn/parameters.h"  // RuleLanguage, its names
#include "engine/logic/rule.h"

namespace rulelab::learn {

// The number of variables a rule may use in the language.
int MaxVariables(RuleLanguage language);

// Whether `rule` (its action and context) is a rule of the language.
bool InLanguage(const Rule& rule, RuleLanguage language);

}  // namespace rulelab::learn
