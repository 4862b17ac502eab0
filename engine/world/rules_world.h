// The rules world: a world whose dynamics are a given NID rule set. It samples each next
// state from the true rules, so it is the ground truth for testing the learner, and a world
// kind that sessions and experiments use (`rules:<symbols>,<rules>,<state>`).
//
// Transition for action a in state s:
//  - exactly one rule covers (s, a): draw one of its outcomes by probability and apply it;
//    when the noise outcome is drawn, apply the noise model;
//  - no rule or several: the default rule: noise with its noise probability, else no change.
// Noise models (a parameter):
//  - kFlipLiteral: flip one fluent atom that involves an action argument, chosen uniformly:
//    fluents are the primitive predicates some outcome of the true rules changes (all
//    primitive predicates if none does); the atom's other arguments range over the state's
//    objects, never repeating an object (noise does not relate an object to itself);
//  - kNoChange: the state stays as it is.
#pragma once

#include <optional>
#include <string>

#include "engine/logic/rule.h"
#include "engine/world/world.h"

namespace rulelab {

enum class NoiseModel { kFlipLiteral, kNoChange };
const char* NoiseModelName(NoiseModel m);
std::optional<NoiseModel> ParseNoiseModel(const std::string& name);

struct RulesWorldDescription {
  std::shared_ptr<const Vocabulary> vocabulary;
  RuleSet rules;          // the true dynamics
  State initial;          // primitives only
  NoiseModel noise = NoiseModel::kFlipLiteral;
};

// Loads `symbols`, `rules` and `state` files (libPRADA formats; the state file holds one state
// line). Fails naming the file and line of the first problem.
Result<RulesWorldDescription> LoadRulesWorld(const std::string& symbols, const std::string& rules,
                                             const std::string& state);
// The same from the files' texts; `source` prefixes error locations ("upload" → "upload.rules:3").
Result<RulesWorldDescription> ParseRulesWorld(const std::string& symbols, const std::string& rules,
                                              const std::string& state, const std::string& source);

class RulesWorld : public World {
 public:
  explicit RulesWorld(RulesWorldDescription description);

  const Vocabulary& vocabulary() const override { return *description_.vocabulary; }
  const State& state() const override { return state_; }
  std::vector<GroundAtom> Actions() const override;
  // Uniform over action symbols, then each argument uniform over the state's objects.
  GroundAtom RandomAction(Rng& rng) const override;
  Result<Experience> Step(const GroundAtom& action, Rng& rng) override;

  const RulesWorldDescription& description() const { return description_; }
  void Reset() { state_ = description_.initial; }

 private:
  State Noise(const State& s, const GroundAtom& action, Rng& rng) const;

  RulesWorldDescription description_;
  std::vector<SymbolId> fluents_;
  State state_;
};

}  // namespace rulelab
