// The import's second half (ppddl_model.h): one action schema as NID rules. The precondition
// (with the parameters' types) is every rule's context; the effect is multiplied out over the
// combinations of its `when` conditions, its `forall` effects ground over the objects, its
// `probabilistic` effects as outcomes (docs/ppddl.md, "Multiplying out an effect").
#pragma once

#include <map>
#include <string>
#include <vector>

#include "engine/formats/ppddl_formulas.h"
#include "engine/formats/ppddl_model.h"

namespace rulelab::ppddl {

// The rules of `action` (action symbol `symbol`; parameters are rule variables 0..k-1). Rules
// under which nothing happens are left out (the default rule says the same). Fails, naming
// the action and `source`'s position, beyond `limits`.
Result<std::vector<Rule>> ActionToRules(const Action& action, SymbolId symbol, FormulaTranslator& translator,
                                        const Signature& signature, const std::map<std::string, ObjectId>& object_ids,
                                        const ImportLimits& limits, const std::string& source);

// A translated literal as a rule literal (variables as Term::Var, objects as Term::Object).
Literal ToLiteral(const Lit& l);

}  // namespace rulelab::ppddl
