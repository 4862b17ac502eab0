// The desk world's built-in scenarios and its vocabulary: what every desk world is made of
// unless a scenario file says otherwise.
//
// The scenarios (thesis, tower, balls) are defined in C++ (builtins.cpp), because the engine
// reads no JSON; data/scenarios/<name>.json are the same scenarios in JSON, for people to read
// and to copy into their own `--scenario file.json`. tests/api/scenario_json_test.cpp checks
// that each file is exactly api/'s JSON of its built-in, so the two cannot drift apart.
//
// The vocabulary is data/worlds/desk/symbols.dat, embedded as text into the library when it is
// built (engine/world/desk/CMakeLists.txt), so that every program finds it wherever it runs,
// and parsed once with engine/formats.
//
// Thread-safe: everything here is immutable after first use.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/logic/vocabulary.h"
#include "engine/world/desk/scenario.h"

namespace rulelab::desk {

// "thesis", "tower", "balls", in this order.
std::vector<std::string> BuiltinScenarioNames();
// The built-in scenario `name`, or nullopt when there is none of that name.
std::optional<ScenarioDescription> FindBuiltinScenario(const std::string& name);

// The desk world's symbols file, as text, and parsed (the same object on every call).
std::string_view DeskSymbolsText();
std::shared_ptr<const Vocabulary> DeskVocabulary();

}  // namespace rulelab::desk
