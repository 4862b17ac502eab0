// libPRADA's reward description files (relational::Reward::read / ::write in libPRADA's
// plan.cpp), so that tasks move between rulelab and libPRADA unchanged.
//
//   # comments start with '#'; blank lines are skipped
//   1                      the reward type: 0 one literal, 1 a list of literals,
//   on(66 69)              2 maximise a function
//   on(69 67)              then the literal(s), one per line (rulelab also takes several per line)
//
// Type 0 (LiteralReward) is one positive literal; type 1 (LiteralListReward) a conjunction,
// whose literals may be negated; both become a kGoal task. Type 2 (MaximizeReward) names a
// function atom such as sum_height() and becomes a kMaximize task. libPRADA's own writer puts
// the number of literals on a line before a type-1 list, which its reader then fails on; the
// reader here accepts that count line when it equals the number of literals that follow, and
// the writer leaves it out so that libPRADA can read what rulelab writes. libPRADA's writer
// also repeats the type after a type-2 literal; that line is accepted too. Types 3 and 4
// (NotTheseStatesReward, DisjunctionReward) are not supported: an error says so.
#pragma once

#include <string>
#include <string_view>

#include "engine/plan/task.h"

namespace rulelab::plan {

// Parses a reward description; literals are checked against `v` and `state` as ParseGoal does.
// `source` prefixes error locations ("reward.dat:3: ...").
Result<Task> ParseRewardFile(const Vocabulary& v, const State& state, std::string_view text,
                             const std::string& source);
Result<Task> ReadRewardFile(const Vocabulary& v, const State& state, const std::string& path);

// The task in libPRADA's format: type 0 for a goal of one positive literal, type 1 for any
// other goal, type 2 for kMaximize. kLiteralReward has no libPRADA form: kUnsupported.
Result<std::string> WriteRewardFile(const Vocabulary& v, const Task& task);

}  // namespace rulelab::plan
