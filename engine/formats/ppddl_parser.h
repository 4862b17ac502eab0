// Reading PPDDL 1.0 text into a syntax tree (ppddl_ast.h).
//
// The grammar is mdpsim's (hlsyounes/mdpsim, parser.yy) for the constructs rulelab supports:
// domains with :requirements, :types, :constants, :predicates and :action (parameters,
// precondition, effect); formulas with and, or, not, imply, exists, forall and =; effects
// with and, not, when, forall and probabilistic (nested); problems with :domain,
// :requirements, :objects, :init (ground atoms), :goal, :goal-reward and :metric. Sections
// may come in any order, each at most once.
//
// Constructs outside the subset are refused where they appear, naming them: numeric
// fluents (:functions, assign/increase/..., comparisons, (= (f) 3) in :init), probabilistic
// initial states, :derived, durative actions. Also refused here: unbalanced parentheses (the
// error points at the '(' that is never closed), outcome probabilities outside [0, 1] or adding
// up to more than 1, and nesting deeper than kMaxDepth. Declarations, arities, types and
// requirements are checked afterwards by ppddl_check.h.
//
// Every error reads "source:line:column: what is wrong".
#pragma once

#include <string>
#include <string_view>

#include "engine/core/result.h"
#include "engine/formats/ppddl_ast.h"

namespace rulelab::ppddl {

inline constexpr int kMaxDepth = 256;

// Every domain and problem defined in `text`, in order; `source` names the text in errors and
// is stored in each tree.
Result<Document> ParseDocument(std::string_view text, const std::string& source);

// Reads and parses a file (the path is the source).
Result<Document> ReadDocument(const std::string& path);

}  // namespace rulelab::ppddl
