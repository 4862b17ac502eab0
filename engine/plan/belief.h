// Beliefs over states and their propagation through ground rules: the factored frontier of
// PRADA (Lang & Toussaint 2010, §4.2-4.3; docs/design.md §9.3).
//
// A Belief is one marginal per ground atom of the model's state symbols (GroundModel's flat
// layout): P(true) for predicates, the expected value and P(defined) for functions. Derived
// symbols are computed from the marginals as if the atoms were independent:
//   conjunction  Exists: P(lits at a level) · (1 − Π_v (1 − P(deeper | v))); All: the product
//   count        the expected number of satisfying assignments
//   transclosure noisy-or over paths: R ← 1 − (1 − B(i,j)) Π_k (1 − B(i,k) R(k,j)), iterated
//   sum/avg/max  of the expected values
//   function_difference  on the most likely state (atoms with P ≥ ½), the one kind not
//                worth a belief form of its own
// When every marginal is 0 or 1 these equal Facts::Derive exactly (tested), so a belief of a
// concrete state is that state.
//
// One time step (RuleProbabilities, then Propagate): the probability that ground rule g of
// action a is the rule that applies mirrors coverage (coverage.h) on marginals:
//   φ(g)      = Π P(context literal of g)                       (its predicate context holds)
//   u(g)      = φ(g) · c(g) · Π_{g' same rule, g' ≠ g} (1 − φ(g'))  (the unique binding; c(g):
//               its comparisons hold, decided on the expected values)
//   cover(r)  = Σ_{g of r} u(g)
//   apply(g)  = u(g) · Π_{r' ≠ r(g)} (1 − cover(r'))              (no other rule covers)
// and P(default rule) = 1 − Σ apply. Each marginal then moves towards what the outcomes set:
//   P'(x) = P(x) + Σ_g apply(g) Σ_o p_o (x_o − P(x))   for the outcomes o of g that set x to x_o.
// The noise outcome and the default rule change nothing (docs/planning.md says why), so noise
// is never a way to reach a goal. Probabilities below `min_probability` count as 0 (libPRADA's
// RULE_MIN_PROB, 0.03), which keeps the sampling to rules that matter; at 0 and 1 it is exact.
#pragma once

#include <vector>

#include "engine/plan/compiled_body.h"
#include "engine/plan/grounding.h"
#include "engine/plan/task.h"

namespace rulelab::plan {

using Belief = std::vector<double>;

// What derivation and rewards need for one (model, task): the derived symbols to compute (those
// ground rule contexts and the task read, with what they are defined from) and the task's
// literals as flat indices. Immutable; shareable between threads.
class BeliefProgram {
 public:
  // kAll derives every derived symbol of the vocabulary (for tests and diagnostics).
  enum class Scope : uint8_t { kNeeded, kAll };
  BeliefProgram(const GroundModel& model, const Task& task, Scope scope = Scope::kNeeded);

  const GroundModel& model() const { return *model_; }
  // The belief of a concrete state (marginals 0/1), derived symbols computed.
  Belief FromState(const State& state) const;
  // Recomputes the needed derived symbols of `b` from its primitive marginals.
  void Derive(Belief& b) const;
  // The task's reward in belief `b`: Π P(literal) (kGoal, libPRADA's LiteralListReward),
  // Σ P(literal) (kLiteralReward), E[f] · P(f defined) (kMaximize).
  double Reward(const Belief& b) const;
  // P(every goal literal), for kGoal and kLiteralReward (the product of marginals); 0 otherwise.
  double GoalProbability(const Belief& b) const;
  // The expected number of goal literals that hold (the sum of their marginals).
  double ExpectedLiterals(const Belief& b) const;

 private:
  void DeriveConjunction(const CompiledBody& body, Belief& b) const;
  void DeriveTransClosure(SymbolId s, Belief& b) const;
  void DeriveAggregate(SymbolId s, Belief& b) const;
  void DeriveOnMostLikely(const std::vector<SymbolId>& symbols, Belief& b) const;

  const GroundModel* model_;
  Task task_;
  std::vector<SymbolId> derive_;  // needed derived symbols, in derivation order
  std::vector<CompiledBody> bodies_;  // of the conjunctions and counts among them, in order
  struct TaskLiteral {
    uint32_t index;
    bool positive;
  };
  std::vector<TaskLiteral> literals_;
  uint32_t function_ = kNoIndex, function_defined_ = kNoIndex;
};

// P(literal of a ground rule holds) under b: predicates by their marginal, comparisons 1 or 0
// on the expected value (times P(defined)).
double LiteralProbability(const Belief& b, const GroundLiteral& l);

// apply(g) (see above) for every ground rule of ground action `action`, in the order of
// GroundAction::ground_rules. `out` is resized.
void RuleProbabilities(const GroundModel& m, int action, const Belief& b, double min_probability,
                       std::vector<double>& out);

// One factored-frontier step: `next` becomes b after `action`, given the RuleProbabilities
// `apply` of its ground rules. Derived symbols of `next` are NOT recomputed (call Derive).
void Propagate(const GroundModel& m, int action, const std::vector<double>& apply, const Belief& b, Belief& next);

}  // namespace rulelab::plan
