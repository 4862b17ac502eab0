// A world the agent acts in: it has a relational state, a set of actions, and a transition
// that turns an action into an experience. Both the rules world (rules_world.h) and the
// Bullet desk world implement it; sessions and experiments use nothing else.
//
// A world is a resource-owning object, not a value: it is built from a description and a
// seed, and its randomness comes from the generator passed to each call.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/result.h"
#include "engine/core/rng.h"
#include "engine/logic/state.h"
#include "engine/world/scene.h"

namespace rulelab {

class World {
 public:
  virtual ~World() = default;

  virtual const Vocabulary& vocabulary() const = 0;
  // The current state (primitives only).
  virtual const State& state() const = 0;
  // Every ground action the agent may take now: each action symbol over the objects its
  // arguments can name. Actions that will change nothing are included; that is data too.
  virtual std::vector<GroundAtom> Actions() const = 0;
  // A random action, uniform over Actions() unless the world documents otherwise.
  virtual GroundAtom RandomAction(Rng& rng) const;
  // Carries out `action` and returns the experience (state before, action, state after).
  // Fails, changing nothing, when the action names an object or symbol the world does not have.
  virtual Result<Experience> Step(const GroundAtom& action, Rng& rng) = 0;

  // The world's plain-data scene for a renderer; nullopt for worlds without geometry.
  virtual std::optional<Scene> SceneNow() const { return std::nullopt; }
  // The scenes of the last action as it played out (about ten per simulated second), for a
  // replay; empty for worlds without geometry.
  virtual std::vector<Scene> ReplayFrames() const { return {}; }
};

// Makes a fresh world (worlds are stateful; each run of an experiment starts from the initial
// state). World factories are made from a typed description by MakeWorldFactory
// (world_factory.h).
using WorldFactory = std::function<Result<std::unique_ptr<World>>()>;

}  // namespace rulelab
