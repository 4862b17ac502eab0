// The rules world: a world whose dynamics are a given NID rule set. It samples each next
// state from the true rules, so it is the ground truth for testing the learner, and a world
// kind that sessions and experiments use (`rules:<symbols>,<rules>,<state>`).
//
// Transition for action a in state s:
//  - exactly one rule covers (s, a): draw one of its outcomes by probability and apply it;
//    when the noise outcome is drawn, apply the noise model;
//  - no rule or several: the default rule: noise with its noise probability, else no change.
// Noise models (a parameter):
//  - kDeclared ("world", the default for a world that declares its noise): the world's noise
//    rules say what noise does, as Pasula et al.'s (2007, §6.1) slippery gripper does ("the
//    block lands on a random clear block or the table"). A noise rule is written as an NID
//    rule whose deictic references need not be unique: every (noise rule, binding) whose
//    action unifies and whose context holds is one possibility, references ranging over the
//    objects that are not action arguments; one is drawn uniformly, then one of its outcomes
//    by probability, and applied. When none applies the state stays. So noise makes only
//    states the domain can be in;
//  - kFlipLiteral ("flip", the default for a world that declares none, and a stress option):
//    flip one fluent atom that involves an action argument, chosen uniformly: fluents are
//    the primitive predicates some outcome of the true rules changes (all primitive
//    predicates if none does); the atom's other arguments range over the state's objects,
//    never repeating an object. It can make states no domain allows (on(10 11) with 10 the
//    table, a block on two blocks), which a learner then has to spend rules or noise on;
//  - kNoChange ("none"): the state stays as it is.
#pragma once

#include <optional>
#include <string>

#include "engine/logic/prediction.h"
#include "engine/logic/rule.h"
#include "engine/world/world.h"

namespace rulelab {

enum class NoiseModel { kFlipLiteral, kNoChange, kDeclared };
const char* NoiseModelName(NoiseModel m);
std::optional<NoiseModel> ParseNoiseModel(const std::string& name);

struct RulesWorldDescription {
  std::shared_ptr<const Vocabulary> vocabulary;
  RuleSet rules;          // the true dynamics
  State initial;          // primitives only
  NoiseModel noise = NoiseModel::kFlipLiteral;
  RuleSet noise_rules{};  // what noise does (kDeclared); empty when the world declares none
};

// The noise rules file of a world, next to its rules file: <dir of rules>/noise.dat.
std::string NoiseRulesPath(const std::string& rules);

// Loads `symbols`, `rules` and `state` files (libPRADA formats; the state file holds one state
// line), and the world's noise rules when NoiseRulesPath(rules) exists (then the noise model
// is kDeclared). Fails naming the file and line of the first problem.
Result<RulesWorldDescription> LoadRulesWorld(const std::string& symbols, const std::string& rules,
                                             const std::string& state);
// The same from the files' texts; `source` prefixes error locations ("upload" → "upload.rules:3").
// A non-empty `noise_rules` text declares the world's noise (kDeclared).
Result<RulesWorldDescription> ParseRulesWorld(const std::string& symbols, const std::string& rules,
                                              const std::string& state, const std::string& source,
                                              const std::string& noise_rules = "");

class RulesWorld : public World {
 public:
  explicit RulesWorld(RulesWorldDescription description);

  const Vocabulary& vocabulary() const override { return *description_.vocabulary; }
  const State& state() const override { return state_; }
  std::vector<GroundAtom> Actions() const override;
  // Uniform over action symbols, then each argument uniform over the state's objects.
  GroundAtom RandomAction(Rng& rng) const override;
  Result<Experience> Step(const GroundAtom& action, Rng& rng) override;

  // The exact distribution of the next state for `action` in `pre`: the true rules'
  // prediction with the noise outcome's probability spread over the states the noise model
  // makes (so its noise bin is empty). Step samples from it. This is the truth the learning
  // metrics compare with (engine/learn/metrics.h).
  Result<Prediction> Distribution(const State& pre, const GroundAtom& action) const;

  const RulesWorldDescription& description() const { return description_; }
  void Reset() { state_ = description_.initial; }

 private:
  State Noise(const State& s, const GroundAtom& action, Rng& rng) const;
  // What noise may make of `s`, each state with its probability (they sum to 1).
  std::vector<std::pair<State, double>> NoiseDistribution(const State& s, const GroundAtom& action) const;
  std::vector<std::pair<State, double>> DeclaredNoise(const State& s, const GroundAtom& action) const;
  std::vector<GroundAtom> FlipAtoms(const State& s, const GroundAtom& action) const;

  RulesWorldDescription description_;
  std::vector<SymbolId> fluents_;
  State state_;
};

}  // namespace rulelab
