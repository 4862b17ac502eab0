// `--set key=value` for the learner benchmarks: one LearnerParameters field by name, so that
// each part of the search can be switched on and off from the command line.
#pragma once

#include <cstdlib>
#include <string>

#include "engine/learn/learner.h"

namespace rulelab::bench {

// Returns false for an unknown key or a missing '='.
inline bool ApplyLearnerOption(learn::LearnerParameters& p, const std::string& kv) {
  const size_t eq = kv.find('=');
  if (eq == std::string::npos) return false;
  const std::string k = kv.substr(0, eq);
  const std::string value = kv.substr(eq + 1);
  const double x = std::atof(value.c_str());
  if (k == "language") {
    const auto l = learn::ParseRuleLanguage(value);
    if (!l) return false;
    p.operators.language = *l;
  } else if (k == "explain_negations") p.operators.explain_negations = x != 0;
  else if (k == "explain_trim") p.operators.explain_trim = x != 0;
  else if (k == "max_explain_references") p.operators.max_explain_references = static_cast<int>(x);
  else if (k == "min_noise") p.min_noise = x;
  else if (k == "max_steps") p.search.max_steps = static_cast<int>(x);
  else if (k == "max_tier") p.search.max_tier = static_cast<int>(x);
  else if (k == "starts") p.multistart.starts = static_cast<int>(x);
  else if (k == "curriculum") p.multistart.curriculum = x != 0;
  else if (k == "threads") p.multistart.threads = static_cast<int>(x);
  else if (k == "full_search_interval") p.incremental.full_search_interval = static_cast<int>(x);
  else if (k == "restart_growth") p.incremental.restart_growth = x;
  else if (k == "restart") p.incremental.restart_on_doubling = x != 0;
  else if (k == "p_min") p.score.p_min = x;
  else if (k == "p_min_default") p.score.p_min_default = x;
  else return false;
  return true;
}

}  // namespace rulelab::bench
