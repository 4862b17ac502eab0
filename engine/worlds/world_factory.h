// The one function that turns a world description (world_spec.h) into worlds: sessions,
// experiments and the command line all make their worlds here.
//
// It lives in a folder and library of its own (engine/worlds, rulelab_worlds) because it knows
// every kind of world: it links the rules world and the Bullet desk world.
#pragma once

#include "engine/core/result.h"
#include "engine/world/world.h"
#include "engine/worlds/world_spec.h"

namespace rulelab {

// Loads (reads, parses, checks) what `spec` describes once; the factory then makes a fresh
// world from it on every call, and may be called from any thread. Fails, making nothing:
//  - desk: as desk::DeskWorld::Create fails for the scenario (one is built to check);
//  - rules: as LoadRulesWorld fails for kFiles; for kTexts as ParseRulesWorld fails, as
//    kInvalidArgument with field() `label`;
//  - ppddl: as LoadPpddlWorld fails for kFiles; for kTexts as ppddl::ParseModel fails, as
//    kInvalidArgument with field() `label`;
//  - data: kInvalidArgument, field "kind": uploaded experiences are no world to act in.
Result<WorldFactory> MakeWorldFactory(const WorldSpec& spec);

}  // namespace rulelab
