// Planning tasks (issue 12, item 1): what the agent is asked to achieve, as plain data.
//
// A task is a reward over states (Lang & Toussaint 2010, §2; libPRADA's Reward classes):
//   kGoal           a conjunction of ground literals, primitive or derived, positive or negated
//                   (on(62 61) on(63 62), inClosedBox(64), -out(61)); reward 1 in a state where
//                   all hold, else 0; the task is done when they hold;
//   kLiteralReward  the same literals, but each satisfied literal pays 1 (partial credit); done
//                   when all hold;
//   kMaximize       the value of a numeric symbol (sum_height()); never done.
// The discount and the horizon belong to the planner (PlannerParameters), as in libPRADA.
// Goal strings use libPRADA's literal syntax; ParseGoal checks them against a vocabulary and a
// state and names the offending literal in every error.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/core/result.h"
#include "engine/logic/facts.h"
#include "engine/logic/rule.h"

namespace rulelab::plan {

// One literal of a goal: a ground atom of a state symbol (primitive or derived predicate) that
// must hold (positive) or must not hold (negated).
struct GoalLiteral {
  GroundAtom atom;
  bool positive = true;
  auto operator<=>(const GoalLiteral&) const = default;
  bool operator==(const GoalLiteral&) const = default;
};

enum class TaskKind : uint8_t { kGoal, kLiteralReward, kMaximize };
const char* TaskKindName(TaskKind kind);  // "goal", "literals", "maximize"

struct Task {
  TaskKind kind = TaskKind::kGoal;
  std::vector<GoalLiteral> literals;  // kGoal, kLiteralReward: sorted, without duplicates
  GroundAtom function;                // kMaximize: a function atom of arity 0..kMaxArity
  std::string name;                   // how it was made ("tower:3", a goal string); for records
  bool operator==(const Task&) const = default;
};

// Parses a goal such as "on(62 61) on(63 62) -out(61)" (spaces or commas between arguments)
// against `v` and the objects of `state`. Fails naming the literal for: a syntax error, an
// unknown symbol, an action symbol, a function symbol (use a kMaximize task), a comparison, the
// wrong number of arguments, an argument that is not an object of the state, and literals that
// contradict each other (on(1 2) -on(1 2)). An empty goal is an error. Duplicates are merged.
Result<std::vector<GoalLiteral>> ParseGoal(const Vocabulary& v, const State& state, std::string_view text);
// A kGoal task from a goal string (name = the string).
Result<Task> ParseGoalTask(const Vocabulary& v, const State& state, std::string_view text);

// Fails naming the first goal literal that can never hold under `rules`: a literal over a
// symbol that no rule outcome changes, directly or through a derived symbol's definition, and
// that does not hold in `state` now (block(60) when 60 is the table).
Status CheckReachable(const Vocabulary& v, const RuleSet& rules, const State& state, const Task& task);

// Whether the literal holds in `facts` (derived facts computed, see Facts::Derive).
bool Holds(const Facts& facts, const GoalLiteral& literal);
// Whether the task is done in the state of `facts`: every literal holds (kGoal,
// kLiteralReward); never for kMaximize.
bool Satisfied(const Facts& facts, const Task& task);
// The task's reward in the state of `facts`: 1/0 (kGoal), the number of satisfied literals
// (kLiteralReward), the function's value or 0 when undefined (kMaximize).
double Reward(const Facts& facts, const Task& task);

// Symbols whose truth the task reads: its literals' symbols or the maximised function.
std::vector<SymbolId> TaskSymbols(const Task& task);

// "on(62 61) -out(61)"; "maximize sum_height()"; "literals on(1 2) on(2 3)".
std::string ToString(const Vocabulary& v, const GoalLiteral& literal);
std::string FormatGoal(const Vocabulary& v, const std::vector<GoalLiteral>& literals);
std::string FormatTask(const Vocabulary& v, const Task& task);

}  // namespace rulelab::plan
