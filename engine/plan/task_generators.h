// Built-in task generators: random, solvable task instances drawn from a seed and the world's
// current state (issue 12, item 1).
//
//   tower:N     a tower of N blocks: on(b1 b2) ... on(b(N-1) bN), the N blocks drawn at random
//               among the blocks that are not out; where the vocabulary has `size`, the larger
//               blocks go lower (a big block on a small one falls off in the desk world)
//   clearance   every block and ball that is not out into a box, all lids shut: inClosedBox(X)
//               for each of them and closed(B) for every box (desk world)
//   inbox:X     object X into a box it is not in yet, drawn at random: contains(B X); `inbox`
//               alone draws X among the blocks and balls that are not out (desk world)
//   goal:G      the fixed goal string G
//   a list of goal strings (a world's tasks.json, parsed in api/): one drawn at random
// An instance never holds already: a generator draws again (up to 64 times) and fails, saying
// why, when the state admits none.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/core/rng.h"
#include "engine/plan/task.h"

namespace rulelab::plan {

class TaskGenerator {
 public:
  virtual ~TaskGenerator() = default;
  // A random instance for `state` that is not done in it. Fails when the state has too few
  // objects of the kinds needed, or every instance is already done.
  virtual Result<Task> Draw(const Vocabulary& v, const State& state, Rng& rng) const = 0;
  // The spec it was made from ("tower:3").
  virtual const std::string& spec() const = 0;
};

// tower:N (2 ≤ N ≤ 100), clearance, inbox, inbox:X, goal:<goal>. Fails naming the spec when it
// is malformed or `v` lacks a symbol the task needs.
Result<std::unique_ptr<TaskGenerator>> ParseTaskSpec(const std::string& spec, const Vocabulary& v);
// Draws one of `goals` at random (each parsed against the state when drawn). REQUIRES: not empty.
std::unique_ptr<TaskGenerator> GoalListTasks(std::vector<std::string> goals);

}  // namespace rulelab::plan
