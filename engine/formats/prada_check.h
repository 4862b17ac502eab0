// `rulelab check`: does the data agree with itself? Compares the derived literals a SASAS
// file lists with the ones rulelab recomputes from the primitives (users want to know when
// their data is off), and summarises the file.
#pragma once

#include <string>
#include <vector>

#include "engine/formats/prada_experiences.h"

namespace rulelab::prada {

struct DerivedMismatch {
  size_t line = 0;         // 0-based line index of the state
  std::string literal;     // e.g. "clear(65)" or "height(65)=2"
  std::string problem;     // "listed but not derived", "derived but not listed", "listed 2, derived 3"
};

struct CheckReport {
  size_t objects = 0;       // distinct objects over all states
  size_t states = 0;
  size_t transitions = 0;
  size_t actions = 0;       // distinct ground actions
  size_t action_symbols = 0;
  size_t unchanged = 0;     // transitions whose primitives did not change
  std::vector<std::string> checked_symbols;  // derived symbols the file lists somewhere
  std::vector<DerivedMismatch> mismatches;
};

// A derived symbol is compared only in files that list it at least once: a file that never
// writes `above` is not wrong for leaving it out. Where a file lists a symbol, the listing is
// taken as closed-world, like the primitives.
Result<CheckReport> Check(const Vocabulary& v, const ExperienceFile& file);

}  // namespace rulelab::prada
