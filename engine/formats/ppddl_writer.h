// Writing PPDDL syntax trees (ppddl_ast.h) as text that mdpsim and ppddl_parser.h read.
//
// The layout is fixed (two-space indentation, one section per line, long formulas and
// effects broken over lines), names and numbers are written as stored, and positions are
// ignored, so for any tree T that ParseDocument produced,
//   WriteDomain(Parse(WriteDomain(T))) == WriteDomain(T)   (likewise for problems).
#pragma once

#include <string>

#include "engine/formats/ppddl_ast.h"

namespace rulelab::ppddl {

std::string WriteDomain(const Domain& domain);
std::string WriteProblem(const Problem& problem);
// One formula or effect on one line, e.g. "(and (on ?x ?y) (not (clear ?y)))".
std::string WriteFormula(const Formula& formula);
std::string WriteEffect(const Effect& effect);

}  // namespace rulelab::ppddl
