// libPRADA's symbols files: one symbol per line.
//
//   name arity kind range [values]  [<-- definition]
//   grab 1 action binary
//   size 1 primitive integer_set [1,2,3,4]
//   clear 1 conjunction binary  <-- All Y  -on(Y X)
//   above 2 transclosure binary  <-- + on
//   height 1 count integers  <-- Num Y  aboveNotable(X Y)
//   sum_height 0 sum integers  <--  Sum height
//   scaleTowerDiff 1 function_difference integers <-- numAbove(Y) numAbove(Z) scalePart1(Y X) scalePart2(Z X)
//
// Lines starting with '#' and blank lines are skipped. A definition may refer only to
// symbols declared on earlier lines.
#pragma once

#include <string>
#include <string_view>

#include "engine/core/result.h"
#include "engine/logic/vocabulary.h"

namespace rulelab::prada {

Result<Vocabulary> ParseSymbols(std::string_view text, const std::string& source);
Result<Vocabulary> ReadSymbols(const std::string& path);

// One line per symbol in the syntax above; ParseSymbols(WriteSymbols(v)) == v.
std::string WriteSymbols(const Vocabulary& v);
// The definition part of one symbol's line (after "<-- "), e.g. "All Y -on(Y X)".
std::string WriteDefinition(const Vocabulary& v, const Symbol& s);

}  // namespace rulelab::prada
