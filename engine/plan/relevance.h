// Goal relevance of ground actions by regression over the ground rules: rulelab's proposal for
// PRADA's action sampling (docs/planning.md, "Sampling"), not part of libPRADA.
//
// Level 0 is the task's literals with the values it wants (a derived literal stands for the
// atoms its definition reads: for a conjunction with the polarity that makes it true or false,
// for counts, sums and closures in either direction). A ground rule is relevant at level k when
// one of its outcomes sets an atom wanted at level k − 1 to the wanted value; its context
// literals are then wanted at level k. An action's level is the least level of its ground rules
// (0: not relevant within `max_level`). Planning for H more steps, an action of level
// 1 ≤ k ≤ H can still help reach the goal; others cannot, under the rules' non-noise outcomes.
#pragma once

#include <vector>

#include "engine/plan/grounding.h"
#include "engine/plan/task.h"

namespace rulelab::plan {

// levels[a] for every action a of m.actions().
std::vector<int> RelevanceLevels(const GroundModel& m, const Task& task, int max_level);

}  // namespace rulelab::plan
