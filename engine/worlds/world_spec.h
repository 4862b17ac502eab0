// What world to make, as plain data: the one typed description that a session's or an
// experiment's world request (api/world_spec.h, WorldSpecFromRequest) and the command line's
// `--world rules:...|desk:...|ppddl:...` (api/world_spec.h, ParseWorldSpec) become, and from which
// MakeWorldFactory (world_factory.h) makes worlds. No JSON and no file formats here: a desk
// scenario is already a description (built-in, desk/builtins.h, or read by api/), and a rules
// world names its three libPRADA files or carries their texts.
#pragma once

#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "engine/logic/state.h"
#include "engine/world/desk/scenario.h"
#include "engine/world/rules_world.h"

namespace rulelab {

// The Bullet desk world of a scenario (engine/world/desk/desk_world.h).
struct DeskWorldSpec {
  desk::ScenarioDescription scenario;
};

// The rules world of a true rule set (rules_world.h), from libPRADA's symbols, rules and state
// files.
struct RulesWorldSpec {
  enum class Source {
    kFiles,  // `symbols`, `rules`, `state` are paths; errors name the files
    kTexts,  // they are the files' texts (uploaded, or read by the caller); errors are
             // kInvalidArgument whose field() is `label` and whose locations read
             // "<label>.rules:3:5"
  };
  Source source = Source::kFiles;
  std::string symbols, rules, state;
  std::string label = "world";
  NoiseModel noise = NoiseModel::kFlipLiteral;
};

// The rules world of a PPDDL problem's imported true model (engine/world/ppddl_world.h).
// `problem` may be empty when `domain` holds the problem too.
struct PpddlWorldSpec {
  enum class Source {
    kFiles,  // `domain`, `problem` are paths; errors name the files, lines and columns
    kTexts,  // they are the files' texts; errors are kInvalidArgument whose field() is `label`
             // and whose locations read "<label>.domain:3:5"
  };
  Source source = Source::kFiles;
  std::string domain, problem;
  std::string label = "world";
};

// Uploaded experiences: not a world to act in; a session feeds them to its learner in order.
struct DataSpec {
  std::shared_ptr<const Vocabulary> vocabulary;
  std::vector<Experience> experiences;
};

using WorldSpec = std::variant<DeskWorldSpec, RulesWorldSpec, PpddlWorldSpec, DataSpec>;

}  // namespace rulelab
