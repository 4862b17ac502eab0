// Shared plumbing of the rulelab subcommands: loading inputs or failing with a clear
// message, and the exit codes (0 success, 1 a failure while running, 2 bad input).
#pragma once

#include <cstdio>
#include <string>

#include "engine/core/result.h"
#include "engine/formats/prada_experiences.h"
#include "engine/formats/prada_rules.h"
#include "engine/formats/prada_symbols.h"

namespace rulelab::cli {

inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

// Thrown by the helpers below and caught in main(): carries the message and the exit code.
struct Exit {
  int code;
  std::string message;
};

template <class T>
T OrExit(Result<T> r, int code = kExitBadInput) {
  if (!r.ok()) throw Exit{code, r.error().message()};
  return std::move(r).value();
}
inline void OrExit(const Status& s, int code = kExitBadInput) {
  if (!s.ok()) throw Exit{code, s.error().message()};
}

Vocabulary LoadSymbols(const std::string& path);
prada::ExperienceFile LoadExperiences(const Vocabulary& v, const std::string& path);
RuleSet LoadRules(const Vocabulary& v, const std::string& path);
// The first state line of a file (libPRADA's experience format: comments and blank lines
// skipped); exits naming the file when it has none.
State LoadState(const Vocabulary& v, const std::string& path);
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace rulelab::cli
