// Scenario JSON (api/scenario_json.h): the files of the built-ins, round trips, strict errors
// with JSON paths, and loading by name or file.
#include "api/scenario_json.h"

#include <gtest/gtest.h>

#include "engine/formats/prada_text.h"
#include "engine/world/desk/builtins.h"
#include "test_support.h"

namespace rulelab::api {
namespace {

using desk::ObjectKind;
using desk::Placement;
using desk::ScenarioDescription;

const std::string kSource = RULELAB_SOURCE_DIR;

// A small valid scenario; each error test breaks one thing in it.
Json Valid() {
  return Json::parse(R"({"name": "small",
    "table": {"id": 60, "width": 0.6, "depth": 0.4},
    "objects": [
      {"id": 61, "kind": "block", "size": 2, "at": [-0.1, 0.0]},
      {"id": 62, "kind": "block", "size": 1, "on": 61},
      {"id": 65, "kind": "box", "size": 1, "at": [0.15, 0.05], "closed": false},
      {"id": 63, "kind": "ball", "size": 1, "in": 65},
      {"id": 64, "kind": "ball", "size": 1, "floor": [0.5, 0.0]}],
    "noise": {"grasp_sd": 0.002}})");
}

void ExpectError(const Json& j, const std::string& field, const std::string& fragment) {
  const auto r = ScenarioFromJson(j);
  ASSERT_FALSE(r.ok()) << "expected an error at " << field << " in " << j.dump();
  EXPECT_EQ(r.error().field(), field) << r.error().message();
  EXPECT_NE(r.error().message().find(fragment), std::string::npos) << r.error().message();
  EXPECT_EQ(r.error().code(), ErrorCode::kInvalidArgument);
}

// The built-ins are C++ (engine/world/desk/builtins.cpp) and data/scenarios/ holds them as JSON:
// each file must be exactly api/'s JSON of its built-in, and read back as it, so that the two
// cannot drift apart.
TEST(ScenarioJsonTest, TheFilesInDataAreTheBuiltIns) {
  for (const std::string& name : desk::BuiltinScenarioNames()) {
    SCOPED_TRACE(name);
    const ScenarioDescription builtin = *desk::FindBuiltinScenario(name);
    const std::string path = kSource + "/data/scenarios/" + name + ".json";
    ASSERT_OK_AND_ASSIGN(std::string text, prada::ReadFile(path));
    EXPECT_EQ(Json::parse(text), ScenarioToJson(builtin));
    ASSERT_OK_AND_ASSIGN(ScenarioDescription file, LoadScenario(path));
    EXPECT_EQ(file, builtin);
    ASSERT_OK_AND_ASSIGN(ScenarioDescription by_name, LoadScenario(name));
    EXPECT_EQ(by_name, builtin);
  }
}

TEST(ScenarioJsonTest, RoundTrips) {
  std::vector<ScenarioDescription> scenarios;
  for (const std::string& name : desk::BuiltinScenarioNames()) scenarios.push_back(*desk::FindBuiltinScenario(name));
  ASSERT_OK_AND_ASSIGN(ScenarioDescription small, ScenarioFromJson(Valid()));
  scenarios.push_back(small);
  ScenarioDescription held;
  held.name = "test";
  held.objects.push_back({61, ObjectKind::kBall, 2, {Placement::Kind::kHand, 0.05, -0.1, 0}, true});
  held.noise = {0, 0};
  held.notes = "a ball in the hand";
  held.settle_limit = 1.25;
  scenarios.push_back(held);
  for (const ScenarioDescription& d : scenarios) {
    const Json encoded = ScenarioToJson(d);
    ASSERT_OK_AND_ASSIGN(ScenarioDescription decoded, ParseScenario(encoded.dump(), "round trip"));
    EXPECT_EQ(decoded, d) << encoded.dump(2);
    EXPECT_EQ(ScenarioToJson(decoded), encoded);
  }
  // Members left out take the defaults.
  EXPECT_EQ(small.noise.grasp_sd, 0.002);
  EXPECT_EQ(small.noise.release_sd, desk::DeskNoise{}.release_sd);
  EXPECT_EQ(small.settle_limit, ScenarioDescription{}.settle_limit);
  EXPECT_TRUE(small.objects[0].closed);
  EXPECT_FALSE(small.objects[2].closed);
}

TEST(ScenarioJsonTest, ErrorsNameTheJsonPath) {
  Json j = Valid();
  j["colour"] = "red";
  ExpectError(j, "colour", "unknown member");
  j = Valid();
  j.erase("objects");
  ExpectError(j, "objects", "missing");
  j = Valid();
  j["objects"][1]["kind"] = "pyramid";
  ExpectError(j, "objects[1].kind", "unknown kind 'pyramid'");
  j = Valid();
  j["objects"][1]["at"] = {0.0, 0.0};
  ExpectError(j, "objects[1].on", "one placement");
  j = Valid();
  j["objects"][1].erase("on");
  ExpectError(j, "objects[1]", "missing a placement");
  j = Valid();
  j["objects"][0]["closed"] = true;
  ExpectError(j, "objects[0].closed", "only boxes");
  j = Valid();
  j["objects"][0]["at"] = {0.1};
  ExpectError(j, "objects[0].at", "[x, y]");
  j = Valid();
  j["objects"][0]["size"] = 9;
  ExpectError(j, "objects[0].size", "must be in [1, 4]");
  j = Valid();
  j["objects"][1]["id"] = 61;
  ExpectError(j, "objects[1].id", "used twice");
  j = Valid();
  j["objects"][0]["id"] = 7;
  ExpectError(j, "objects[0].id", "[10,");
  j = Valid();
  j["objects"][1]["on"] = 65;  // listed after it
  ExpectError(j, "objects[1].on", "not listed before");
  j = Valid();
  j["objects"][3]["in"] = 61;
  ExpectError(j, "objects[3].in", "not a box");
  j = Valid();
  j["objects"][2]["at"] = {-0.05, 0.0};
  ExpectError(j, "objects[2].at", "overlaps object 61");
  j = Valid();
  j["objects"][0]["at"] = {0.29, 0.0};
  ExpectError(j, "objects[0].at", "within the table top");
  j = Valid();
  j["objects"][4]["floor"] = {0.0, 0.0};
  ExpectError(j, "objects[4].floor", "clear of the table");
  j = Valid();
  j["noise"]["release_sd"] = -1;
  ExpectError(j, "noise.release_sd", "[0, 0.1]");
  j = Valid();
  j["table"]["width"] = "wide";
  ExpectError(j, "table.width", "expected a number");

  const auto not_json = ParseScenario("{\"table\": ", "broken.json");
  ASSERT_FALSE(not_json.ok());
  EXPECT_EQ(not_json.error().code(), ErrorCode::kParseError);
  EXPECT_NE(not_json.error().message().find("broken.json"), std::string::npos);
  const auto unknown = LoadScenario("castle");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().code(), ErrorCode::kNotFound);
  EXPECT_NE(unknown.error().message().find("thesis, tower, balls"), std::string::npos);
  EXPECT_EQ(LoadScenario("/no/such/scenario.json").error().code(), ErrorCode::kIo);
}

}  // namespace
}  // namespace rulelab::api
