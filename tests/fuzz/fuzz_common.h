// Shared by the fuzz targets: the desktop vocabulary and data they parse against, and a check
// that turns a broken invariant into a crash libFuzzer records.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/formats/prada_experiences.h"
#include "engine/formats/prada_rules.h"
#include "engine/formats/prada_symbols.h"
#include "engine/logic/score.h"

// Aborts (a crash for libFuzzer) when `cond` is false.
#define FUZZ_CHECK(cond)                                                                \
  do {                                                                                  \
    if (!(cond)) {                                                                      \
      std::fprintf(stderr, "FUZZ_CHECK failed: %s (%s:%d)\n", #cond, __FILE__, __LINE__); \
      std::abort();                                                                     \
    }                                                                                   \
  } while (0)

namespace rulelab::fuzz {

inline std::string DataPath(const std::string& relative) {
  return std::string(RULELAB_SOURCE_DIR) + "/data/libprada/" + relative;
}

template <class T>
T OrDie(Result<T> r) {
  if (!r.ok()) {
    std::fprintf(stderr, "fuzz setup failed: %s\n", r.error().message().c_str());
    std::abort();
  }
  return std::move(r).value();
}

// data/libprada/desktop/symbols.dat, read once.
inline const Vocabulary& Desktop() {
  static const Vocabulary v = OrDie(prada::ReadSymbols(DataPath("desktop/symbols.dat")));
  return v;
}

// The first experiences of data/libprada/desktop/data.dat, prepared once: a small fixed set
// on which fuzzed rule sets are scored (coverage and explanation on real states).
inline const std::vector<PreparedExperience>& DesktopExperiences() {
  static const std::vector<PreparedExperience> prepared = [] {
    prada::ExperienceFile f = OrDie(prada::ReadExperiences(Desktop(), DataPath("desktop/data.dat")));
    f.experiences.resize(8);
    return OrDie(PrepareAll(Desktop(), f.experiences));
  }();
  return prepared;
}

// libPRADA's rules learned from the desktop data, read once.
inline const RuleSet& DesktopRules() {
  static const RuleSet rules = OrDie(prada::ReadRules(Desktop(), DataPath("desktop/libprada_learned_rules.dat")));
  return rules;
}

// Bounds the work one input may cause in matching and derivation (these are exponential in
// the number of variables; the fuzzer looks for crashes, not for slow inputs).
inline bool SmallRules(const RuleSet& rs) {
  for (const Rule& r : rs.rules) {
    if (r.NumVariables() > 6) return false;
  }
  return true;
}

}  // namespace rulelab::fuzz
