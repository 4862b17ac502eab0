// Small edits on rules that the search operators share: adding and dropping context
// literals, fresh variables, and a normal form so that equal rules built in different ways
// are recognised as one (and share one cache entry).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "engine/core/tuples.h"
#include "engine/logic/rule.h"

namespace rulelab::learn {

// Action variables become 0..k-1 in order of the action's arguments; deictic references are
// numbered k, k+1, ... in order of first appearance in the context sorted with all
// references alike, and the context is put in canonical order. Outcomes are dropped: they
// are always re-learned for a changed context.
void Normalize(Rule& rule);
// The same, reporting how variables were renamed: renamed[old] = new (-1: not in the rule).
void Normalize(Rule& rule, std::array<int, kMaxVariables>* renamed);

// A key identifying a normalised rule's action and context (not its outcomes).
std::string ContextKey(const Rule& rule);

// The variables of a rule: action variables, then deictic references, ascending each.
std::vector<int> RuleVariables(const Rule& rule);
std::vector<int> ActionVariables(const Rule& rule);
// Which variables the rule's action and context use.
std::array<bool, kMaxVariables> UsedVariables(const Rule& rule);
// The smallest variable not used by the rule's action or context.
int FreshVariable(const Rule& rule);

bool ContextHas(const Rule& rule, const Literal& l);
// Whether `l` contradicts the context: its complement is there (p vs -p), or it compares the
// same function atom with an incompatible equality.
bool ContradictsContext(const Rule& rule, const Literal& l);

// Normalised copies.
Rule WithLiteral(const Rule& rule, const Literal& l);
Rule WithoutLiteral(const Rule& rule, size_t i);
Rule WithoutVariable(const Rule& rule, int var);  // drops every literal mentioning `var`
Rule WithReplacedLiteral(const Rule& rule, size_t i, const Literal& l);

// Literal constructors.
Literal PredicateLiteral(SymbolId s, std::initializer_list<int> vars, bool positive);
Literal PredicateLiteral(SymbolId s, const std::vector<int>& vars, bool positive);
Literal Comparison(SymbolId f, const std::vector<int>& vars, Relation r, double value);

// Calls f(tuple) for every tuple of `arity` variables drawn (with repetition) from `vars`.
template <class F>
void ForEachVariableTuple(const std::vector<int>& vars, int arity, F&& f) {
  std::vector<int> tuple(static_cast<size_t>(arity), 0);
  ForEachTuple(static_cast<int>(vars.size()), arity, [&](const int* idx) {
    for (int i = 0; i < arity; ++i) tuple[static_cast<size_t>(i)] = vars[static_cast<size_t>(idx[i])];
    f(static_cast<const std::vector<int>&>(tuple));
  });
}

}  // namespace rulelab::learn
