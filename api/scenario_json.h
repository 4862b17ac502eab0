// JSON of desk-world scenarios (engine/world/desk/scenario.h).
//
//   {"name": "thesis", "notes": "...",
//    "table": {"id": 60, "size": 4, "width": 0.70, "depth": 0.50},
//    "objects": [
//      {"id": 61, "kind": "block", "size": 1, "at": [-0.22, -0.12]},    on the table at (x, y)
//      {"id": 65, "kind": "box", "size": 1, "at": [-0.22, 0.16], "closed": true},
//      {"id": 64, "kind": "block", "size": 2, "in": 65},                  inside box 65
//      {"id": 68, "kind": "block", "size": 1, "on": 61},                  on top of object 61
//      {"id": 69, "kind": "ball", "size": 1, "floor": [0.5, 0.0]},        on the floor (out)
//      {"id": 70, "kind": "ball", "size": 2, "held": [0.0, 0.0]}],        in the gripper
//    "noise": {"release_sd": 0.015, "grasp_sd": 0.01},
//    "settle_limit": 2.5}
//
// Lengths in metres. "table" and "objects" are required; each object needs "id", "kind",
// "size" and exactly one placement ("at", "on", "in", "floor", "held"); "closed" (default true)
// is for boxes only; "name", "notes", "noise" (each member optional) and "settle_limit" take the
// defaults of scenario.h when left out. Reading is strict: an unknown member, a wrong type or a
// meaningless value is an Error whose field() is the JSON path ("objects[2].on").
//
// The built-in scenarios are defined in engine/world/desk/builtins.h; the files
// data/scenarios/<name>.json are their JSON form (ScenarioToJson), which a test keeps equal.
#pragma once

#include <string>
#include <string_view>

#include "api/json_mapping.h"
#include "engine/world/desk/scenario.h"

namespace rulelab::api {

Json ScenarioToJson(const desk::ScenarioDescription& d);
// Reads and validates (desk::ValidateScenario) a scenario. `path` prefixes the fields of errors.
Result<desk::ScenarioDescription> ScenarioFromJson(const Json& j, const std::string& path = "");
// The same from JSON text; `source` names it in parse errors.
Result<desk::ScenarioDescription> ParseScenario(std::string_view text, const std::string& source);

// A built-in scenario (engine/world/desk/builtins.h) by name, or a scenario file when
// `name_or_path` ends in ".json" or contains a '/'. NotFound for an unknown name (the message
// lists the built-in ones), Io for a file that cannot be read.
Result<desk::ScenarioDescription> LoadScenario(const std::string& name_or_path);

}  // namespace rulelab::api
