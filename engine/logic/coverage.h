// When a rule covers a state-action pair, and when an outcome explains an experience
// (docs/design.md §2.2 and §2.4; the semantics that reproduce libPRADA's scores, data/libprada/README.md).
//
// Coverage: the action unifies with the rule's action; the deictic references then have
// exactly one joint binding under the context's predicate literals (positive and negated);
// a deictic reference never binds an object that is an action argument, but two references
// may bind the same object; the function comparisons are then checked for that binding.
// Explanation: applying the outcome's changes to the pre-state gives exactly the
// post-state's primitives; decided by comparing primitive changes, never by re-deriving.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "engine/logic/facts.h"
#include "engine/logic/rule.h"

namespace rulelab {

// Variables bound to local object indices of one Facts; -1 is unbound.
struct Binding {
  std::array<int16_t, kMaxVariables> object;
  Binding() { object.fill(-1); }
  bool operator==(const Binding&) const = default;
};

// A rule's action and context compiled for matching: the order in which deictic references
// are bound and the literals checked at each step. Cheap to build; build once per rule and
// reuse it over many experiences.
class ContextMatcher {
 public:
  ContextMatcher() = default;
  explicit ContextMatcher(const Rule& rule);

  // True when the rule covers (pre, action); then *binding holds every variable's object.
  bool Covers(const Facts& pre, const GroundAtom& action, Binding* binding) const;

  enum class Match : uint8_t {
    kNone,            // the action does not unify, or no binding satisfies the predicates
    kAmbiguous,       // two or more bindings satisfy the predicate literals
    kComparisonFails, // one binding, but a function comparison fails for it
    kCovers,          // one binding, every comparison holds
  };
  // Covers() with the reason when it does not. A rule made from this one by adding literals
  // can only cover experiences where this one's match is not kNone.
  Match Classify(const Facts& pre, const GroundAtom& action, Binding* binding) const;

  // The number of joint bindings of the deictic references under the predicate literals,
  // counted up to `limit` (diagnostics and tests); -1 when the action does not unify or a
  // literal over action arguments alone fails.
  int CountDeicticBindings(const Facts& pre, const GroundAtom& action, int limit) const;

  // The local indices of the action's arguments, which deictic references may not bind.
  struct ActionObjects {
    std::array<int, kMaxArity> local{};
    int count = 0;
    bool Contains(int o) const {
      for (int i = 0; i < count; ++i) {
        if (local[static_cast<size_t>(i)] == o) return true;
      }
      return false;
    }
  };

 private:
  struct Step {
    int var = -1;                       // the variable bound at this step (-1: the root)
    std::vector<Literal> literals;      // predicate literals decidable once `var` is bound
    // A positive literal p(B var) (B bound earlier) or p(var) from `literals` whose true atoms
    // give the candidates for `var` directly; -1 when there is none (then all objects).
    int generator = -1;
  };
  bool BindAction(const Facts& pre, const GroundAtom& action, Binding& b) const;
  bool StepHolds(const Facts& pre, const Step& step, const Binding& b) const;
  int Search(const Facts& pre, size_t step, Binding& b, Binding* first, int found, int limit,
             const ActionObjects& action_objects) const;

  Literal action_;
  int num_vars_ = 0;
  std::vector<Step> steps_;             // steps_[0]: literals over action variables/constants
  std::vector<Literal> comparisons_;    // function literals, checked on the unique binding
};

// Whether every literal of `context`-style function comparison holds under `b`.
bool ComparisonHolds(const Facts& pre, const Literal& l, const Binding& b);

// Resolves a rule literal's arguments to local indices under `b`; false when an argument is
// an unbound variable or an object not in the state.
bool ResolveArgs(const Facts& f, const Literal& l, const Binding& b, int* idx);

// The state `outcome` produces from `pre` under binding `b` (local indices of `facts`, the
// derived facts of `pre`): the same successor Explains() compares against. Literals over
// unbound variables are skipped.
State ApplyOutcome(const State& pre, const Facts& facts, const Outcome& outcome, const Binding& b);

// Whether `outcome` under `b` turns `pre` into `post` exactly on the primitives.
// `num_changes` is the size of the experience's primitive StateChange.
bool Explains(const Outcome& outcome, const Binding& b, const Facts& pre, const Facts& post,
              size_t num_changes);

}  // namespace rulelab
