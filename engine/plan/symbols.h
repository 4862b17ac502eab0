// Which symbols a rule set can change, and what a derived symbol is computed from: the facts
// grounding, belief propagation and goal checks need about a vocabulary.
#pragma once

#include <vector>

#include "engine/logic/rule.h"

namespace rulelab::plan {

// The symbols a derived symbol's definition reads directly (body literals, base, minuend,
// subtrahend); empty for primitive and action symbols.
std::vector<SymbolId> DefinitionSymbols(const Vocabulary& v, SymbolId s);

// fluent[s]: a rule outcome changes primitive symbol s, or derived symbol s is defined (directly
// or through other derived symbols) from such a symbol. Every other state symbol is static
// under `rules`: no planned action changes it, so grounding may decide it once per state.
std::vector<bool> FluentSymbols(const Vocabulary& v, const RuleSet& rules);

// needed[s] for every symbol in `roots` and, transitively, everything their definitions read.
std::vector<bool> WithDependencies(const Vocabulary& v, const std::vector<SymbolId>& roots);

}  // namespace rulelab::plan
