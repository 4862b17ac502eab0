// Greedy best-first search on the most likely outcomes, guided by h_add: how PRADA finds a
// plan when its goal lies beyond the horizon (rulelab's addition; docs/planning.md).
//
// Each ground action that a rule uniquely covers in a state (GroundModel::CoveringRule) leads to
// the state its covering rule's most probable outcome produces (ties: the first outcome); an
// action whose most probable outcome changes nothing is not a step. States are expanded in the
// order of their parent's h_add (lazy evaluation, as Fast Downward's lazy search; ties: fewer
// actions, then first found), each state once, until a state where the task is done is popped
// or `max_expansions` states were expanded. The plan found is a candidate PRADA then values on
// beliefs like any sampled sequence; it is not trusted for being found.
#pragma once

#include <chrono>
#include <optional>
#include <vector>

#include "engine/plan/heuristic.h"

namespace rulelab::plan {

// The ground actions (indices into m.actions()) from `start` to a state where `task` is done,
// or nullopt when none was found within the limits (expansions, plan length, and the deadline:
// for a planner with a time budget). Fails only on a state that does not fit.
Result<std::optional<std::vector<int>>> SearchPlan(
    const GroundModel& m, const BeliefProgram& program, const AdditiveHeuristic& h, const State& start,
    const Task& task, int max_expansions, int max_length,
    std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max());

}  // namespace rulelab::plan
