// The typed world description (engine/world/world_spec.h) from what clients give: a command
// line's world string or a request's world. Both then go through the one MakeWorldFactory
// (engine/world/world_factory.h). These live in api/ because a desk scenario may be a JSON file.
//
// World strings, as the CLI takes them:
//   rules:<symbols>,<rules>,<state>   the rules world of a true rule set (rules_world.h)
//   rules:<dir>                       the same with <dir>/symbols.dat, rules.dat, state.dat
//   desk:<scenario>                   the Bullet desk world of a built-in scenario (thesis,
//                                     tower, balls) or of a scenario .json file
//   ppddl:<domain.pddl>,<problem.pddl> the rules world of a PPDDL problem's imported true model
//                                     (engine/world/ppddl_world.h); ppddl:<file> when one file
//                                     holds both
#pragma once

#include <string>

#include "api/session_json.h"
#include "engine/world/world_spec.h"

namespace rulelab::api {

// Parses a world string; a desk scenario is read now (errors with field "world"), the files of
// a rules world when MakeWorldFactory loads them.
Result<WorldSpec> ParseWorldSpec(const std::string& spec);

// The world of a session's or an experiment's request. Built-in rules worlds are read from
// `data_dir`/worlds/<name>/ (symbols.dat, rules.dat, state.dat), uploaded data is parsed.
// Errors name the request's members: an unknown scenario (world.scenario) or built-in world
// (world.name) is kSemantic; uploaded symbols or experiences that do not parse are
// kInvalidArgument (world.symbols, world.experiences). Inline rules worlds are parsed by
// MakeWorldFactory, whose errors then name "world".
Result<WorldSpec> WorldSpecFromRequest(const WorldRequest& w, const std::string& data_dir);

}  // namespace rulelab::api
