// NID rule sets as PPDDL 1.0 domains (and a state and goal as a problem) that mdpsim and any
// IPPC planner read. The mapping is documented in docs/ppddl.md; in short:
//
//  - one action schema <action>-rule<k> per rule k (1-based, libPRADA's numbering): its
//    parameters are the action's arguments, then the rule's deictic references;
//  - its precondition is the rule's coverage condition, exactly as coverage.h defines it:
//    the context; every reference unequal to every action argument; the references' binding
//    unique (forall other bindings that satisfy the context, they equal this one); and no
//    other rule of the same action covering (rulelab then falls back to the default rule);
//  - conjunction symbols in contexts are expanded into the quantified formulas they stand for;
//    other derived symbols (transitive closure, count, sum, avg, max, differences) and
//    functions have no PPDDL 1.0 form: a rule (or goal) that uses one is refused, naming the
//    symbol and the rule; unused ones are left out;
//  - outcomes are the branches of one `probabilistic` effect. rulelab applies an outcome's
//    changes in order (a later change of the same ground atom wins); PPDDL applies deletes
//    first. An add that a later delete may undo is guarded by a `when` saying they differ;
//  - the noise outcome and the default rule, by NoiseMapping:
//      kNoChange  the noise mass is left unassigned, i.e. nothing happens; the default rule is
//                 no schema at all (an inapplicable action changes nothing in mdpsim). A
//                 planner then treats noise as a wasted step: its success estimates are
//                 optimistic wherever noise actually does harm.
//      kDeadEnd   (Martínez et al. 2016, 2017) the noise mass makes the predicate `dead` true,
//                 which every schema's precondition forbids: noise ends the episode without
//                 the goal. The default rule becomes <action>-default, whose precondition is
//                 "not exactly one rule covers" and which dies with the default noise
//                 probability. Success estimates are then pessimistic (a lower bound): the
//                 planner avoids actions whose rules are noisy.
// Objects are named o<id> (or by `object_names`); objects a rule names are domain constants.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/result.h"
#include "engine/formats/ppddl_ast.h"
#include "engine/logic/rule.h"

namespace rulelab::ppddl {

enum class NoiseMapping { kNoChange, kDeadEnd };
const char* NoiseMappingName(NoiseMapping m);  // "nochange", "deadend"
std::optional<NoiseMapping> ParseNoiseMapping(const std::string& name);

struct ExportOptions {
  NoiseMapping noise = NoiseMapping::kNoChange;
  std::string domain_name = "rulelab";
  std::string problem_name = "rulelab-problem";
  std::optional<double> goal_reward;             // with :rewards and (:metric maximize (reward))
  std::map<ObjectId, std::string> object_names;  // default: o<id>
};

// Where a schema came from, so that a ground rulelab action can be matched to schema
// instances: the first `action arity` parameters are the action's arguments, the others bind
// the rule's variables `deictic` (in order).
struct ExportedSchema {
  std::string name;
  SymbolId action = 0;
  int rule = -1;  // index into RuleSet::rules; -1 for the default rule
  std::vector<int> deictic;
};

struct Exported {
  Domain domain;
  std::optional<Problem> problem;  // when a state was given
  std::vector<ExportedSchema> schemas;
  std::string dead_predicate;      // kDeadEnd: the name of `dead`
};

// `state` (optional) gives the problem's objects and :init (primitive predicates only;
// function values have no PPDDL 1.0 form and are left out); `goal` (optional, ground
// literals) its goal. Fails, changing nothing, on a rule or goal PPDDL cannot express and on
// symbol names PPDDL cannot carry (two names that differ only in case, a name that is not
// a PPDDL name).
Result<Exported> ExportPpddl(const Vocabulary& v, const RuleSet& rules, const ExportOptions& options,
                             const State* state = nullptr, const std::vector<Literal>* goal = nullptr);

// A probability in the fixed notation PPDDL numbers take, shortest that reads back as the
// same double ("0.00001", never "1e-05").
std::string ProbabilityText(double p);

}  // namespace rulelab::ppddl
