// libPRADA's experience files (SASAS): state, action, state, action, ..., state, one per line.
//
//   # t=0                                   comments and blank lines are skipped
//   table(60) block(65) on(65 60) size(65)=3 clear(65) inhandNil()
//   grab(65)
//   table(60) block(65) inhand(65) size(65)=3 ...
//
// A line whose first literal is an action is an action line; any other is a state line.
// Two state lines in a row start a new trajectory (rulelab's extension, so that sets of
// experiences that are not one chain can be written too). Derived literals listed in a
// state line are not stored: they are kept aside so that `rulelab check` can compare them
// with the recomputed ones.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/core/result.h"
#include "engine/logic/state.h"

namespace rulelab::prada {

// A state line as read: the primitive state plus the derived literals the file listed.
struct StateLine {
  size_t line = 0;  // 0-based line index in the file
  State state;
  std::vector<GroundAtom> listed_derived_atoms;
  std::vector<FunctionValue> listed_derived_values;
};

struct ExperienceFile {
  std::vector<StateLine> states;     // in file order
  std::vector<Experience> experiences;
  std::vector<size_t> pre_state;     // experiences[i] goes from states[pre_state[i]] ...
  std::vector<size_t> action_line;   // ... by the action on this 0-based line
};

// Parses one state line (objects: the ids its literals mention).
Result<StateLine> ParseStateLine(const Vocabulary& v, std::string_view line, const std::string& where);
// Parses an action such as "grab(65)".
Result<GroundAtom> ParseAction(const Vocabulary& v, std::string_view text, const std::string& where);

// `source` names the input in errors (usually the file path).
Result<ExperienceFile> ParseExperiences(const Vocabulary& v, std::string_view text,
                                        const std::string& source);
Result<ExperienceFile> ReadExperiences(const Vocabulary& v, const std::string& path);

// Writes experiences as SASAS with "# t=k" comments, chaining consecutive experiences whose
// post-state equals the next pre-state; only primitive literals are written. Weights are not
// part of the format: an experience of weight w is written once (use JSON to keep weights).
std::string WriteExperiences(const Vocabulary& v, const std::vector<Experience>& experiences);

}  // namespace rulelab::prada
