// What one Fit or Update did, per operator and per phase, like a physics engine's step
// profile. Value types only; the learner fills them (learner.h).
#pragma once

#include <string>
#include <vector>

namespace rulelab::learn {

struct OperatorStatistics {
  std::string name;
  double weight = 0;
  long long applied = 0;     // times chosen
  long long candidates = 0;  // rule sets proposed
  long long accepted = 0;    // times its best candidate was taken
  double seconds = 0;        // proposing and scoring
};

// The rule-set search (search.h), summed over the searches of one call.
struct SearchStatistics {
  std::vector<OperatorStatistics> operators;
  int steps = 0;
  int accepted = 0;
  bool hit_step_cap = false;
  double initial_score = 0;
  double final_score = 0;
  int starts = 1;      // searches run (multistart.h)
  int best_start = 0;  // the one whose result was kept
};

// Where the learner's time goes.
struct PhaseProfile {
  double coverage_seconds = 0;          // matching contexts against experiences
  double outcome_seconds = 0;           // LearnOutcomes, fitting included
  double fitting_seconds = 0;           // of which: probability fitting
  double scoring_seconds = 0;           // scoring candidate rule sets
  long long rules_evaluated = 0;        // evaluations computed
  long long cache_hits = 0;             // evaluations reused
  long long coverage_tests = 0;         // (rule, experience) matches tried
};

struct LearnStatistics {
  SearchStatistics search;
  PhaseProfile phases;
  double seconds = 0;                   // the whole call (storing included), but its report
  bool searched_from_scratch = false;
};

}  // namespace rulelab::learn
