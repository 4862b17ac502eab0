// World descriptions from what clients give (api/world_spec.h): the command line's world
// strings and the requests' worlds, which become the same typed WorldSpec and so the same
// worlds through MakeWorldFactory.
#include "api/world_spec.h"

#include <gtest/gtest.h>

#include "engine/formats/prada_text.h"
#include "engine/world/desk/builtins.h"
#include "engine/worlds/world_factory.h"
#include "test_support.h"

namespace rulelab::api {
namespace {

const std::string kSource = RULELAB_SOURCE_DIR;
const std::string kData = kSource + "/data";

WorldRequest Request(const std::string& json) {
  auto r = WorldRequestFromJson(Json::parse(json));
  EXPECT_TRUE(r.ok()) << r.error().message();
  return r.ok() ? std::move(r).value() : WorldRequest{};
}

// The states of 30 random steps of the factory's world, from the same seed.
std::vector<State> Trajectory(const WorldFactory& make) {
  std::vector<State> states;
  auto world = make();
  EXPECT_TRUE(world.ok());
  if (!world.ok()) return states;
  Rng rng(11);
  for (int t = 0; t < 30; ++t) {
    auto e = world.value()->Step(world.value()->RandomAction(rng), rng);
    EXPECT_TRUE(e.ok());
    if (e.ok()) states.push_back(e.value().post);
  }
  return states;
}

TEST(WorldSpecTest, WorldStrings) {
  ASSERT_OK_AND_ASSIGN(WorldSpec desk, ParseWorldSpec("desk:thesis"));
  ASSERT_TRUE(std::holds_alternative<DeskWorldSpec>(desk));
  EXPECT_EQ(std::get<DeskWorldSpec>(desk).scenario, *desk::FindBuiltinScenario("thesis"));
  ASSERT_OK_AND_ASSIGN(WorldSpec file, ParseWorldSpec("desk:" + kData + "/scenarios/tower.json"));
  EXPECT_EQ(std::get<DeskWorldSpec>(file).scenario, *desk::FindBuiltinScenario("tower"));

  ASSERT_OK_AND_ASSIGN(WorldSpec dir, ParseWorldSpec("rules:" + kData + "/worlds/slippery"));
  const auto& rules = std::get<RulesWorldSpec>(dir);
  EXPECT_EQ(rules.source, RulesWorldSpec::Source::kFiles);
  EXPECT_EQ(rules.rules, kData + "/worlds/slippery/rules.dat");
  ASSERT_OK_AND_ASSIGN(WorldSpec three, ParseWorldSpec("rules:a.dat,b.dat,c.dat"));
  EXPECT_EQ(std::get<RulesWorldSpec>(three).state, "c.dat");

  for (const char* bad : {"desk:castle", "desk:", "rules:a,b", "rules:", "moon:x", "desk"}) {
    const auto r = ParseWorldSpec(bad);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_EQ(r.error().field(), "world") << bad;
  }
  EXPECT_NE(ParseWorldSpec("desk:castle").error().message().find("thesis, tower, balls"), std::string::npos);
  EXPECT_EQ(ParseWorldSpec("desk:/no/such.json").error().code(), ErrorCode::kIo);
}

TEST(WorldSpecTest, RequestedWorlds) {
  ASSERT_OK_AND_ASSIGN(WorldSpec desk, WorldSpecFromRequest(Request(R"({"kind":"desk","scenario":"balls"})"), kData));
  EXPECT_EQ(std::get<DeskWorldSpec>(desk).scenario, *desk::FindBuiltinScenario("balls"));

  // A built-in rules world is read from the data directory into texts, with flip noise.
  ASSERT_OK_AND_ASSIGN(WorldSpec named,
                       WorldSpecFromRequest(Request(R"({"kind":"rules","name":"slippery","noise":"none"})"), kData));
  const auto& rules = std::get<RulesWorldSpec>(named);
  EXPECT_EQ(rules.source, RulesWorldSpec::Source::kTexts);
  ASSERT_OK_AND_ASSIGN(std::string text, prada::ReadFile(kData + "/worlds/slippery/rules.dat"));
  EXPECT_EQ(rules.rules, text);
  EXPECT_EQ(rules.noise, NoiseModel::kFlipLiteral);

  WorldRequest inline_world = Request(R"({"kind":"rules","symbols":"s","rules":"r","state":"x","noise":"none"})");
  ASSERT_OK_AND_ASSIGN(WorldSpec texts, WorldSpecFromRequest(inline_world, kData));
  EXPECT_EQ(std::get<RulesWorldSpec>(texts).noise, NoiseModel::kNoChange);
  EXPECT_EQ(std::get<RulesWorldSpec>(texts).label, "world");

  WorldRequest data;
  data.kind = WorldKind::kData;
  ASSERT_OK_AND_ASSIGN(data.symbols, prada::ReadFile(rulelab::testing::DataPath("desktop/symbols.dat")));
  ASSERT_OK_AND_ASSIGN(data.experiences_text, prada::ReadFile(rulelab::testing::DataPath("desktop/data.dat")));
  ASSERT_OK_AND_ASSIGN(WorldSpec uploaded, WorldSpecFromRequest(data, kData));
  const auto& d = std::get<DataSpec>(uploaded);
  EXPECT_EQ(d.experiences.size(), 29u);
  // The same experiences as JSON give the same data.
  data.experiences_json = ToJson(*d.vocabulary, d.experiences);
  ASSERT_OK_AND_ASSIGN(WorldSpec as_json, WorldSpecFromRequest(data, kData));
  EXPECT_EQ(std::get<DataSpec>(as_json).experiences, d.experiences);
  EXPECT_FALSE(MakeWorldFactory(uploaded).ok());
}

TEST(WorldSpecTest, RequestErrorsNameTheMember) {
  auto error = [](const std::string& json) {
    auto r = WorldSpecFromRequest(Request(json), kData);
    EXPECT_FALSE(r.ok()) << json;
    return r.ok() ? Error::Internal("no error") : r.error();
  };
  Error e = error(R"({"kind":"desk","scenario":"castle"})");
  EXPECT_EQ(e.code(), ErrorCode::kSemantic);
  EXPECT_EQ(e.field(), "world.scenario");
  e = error(R"({"kind":"rules","name":"atlantis"})");
  EXPECT_EQ(e.code(), ErrorCode::kSemantic);
  EXPECT_EQ(e.field(), "world.name");
  EXPECT_EQ(e.message().find(kData), std::string::npos) << "the data directory shows: " << e.message();
  e = error(R"({"kind":"ppddl","name":"mars"})");
  EXPECT_EQ(e.code(), ErrorCode::kSemantic);
  EXPECT_EQ(e.field(), "world.name");
  EXPECT_EQ(e.message().find(kData), std::string::npos) << "the data directory shows: " << e.message();
  e = error(R"({"kind":"ppddl","name":"triangle-tireworld","problem":"p99"})");
  EXPECT_EQ(e.field(), "world.problem");
  EXPECT_EQ(e.message().find(kData), std::string::npos) << "the data directory shows: " << e.message();
  EXPECT_EQ(WorldRequestFromJson(Json::parse(R"({"kind":"ppddl","name":"../etc"})")).error().field(), "world.name");
  EXPECT_EQ(WorldRequestFromJson(Json::parse(R"({"kind":"ppddl","name":"x","problem":"../p"})")).error().field(),
            "world.problem");
  EXPECT_EQ(WorldRequestFromJson(Json::parse(R"({"kind":"ppddl","problem":"(define"})")).error().field(), "world.domain");
  e = error(R"({"kind":"data","symbols":"bad(","experiences":""})");
  EXPECT_EQ(e.field(), "world.symbols");
  e = error(R"({"kind":"data","symbols":"","experiences":""})");
  EXPECT_EQ(e.field(), "world.experiences");
  e = error(R"({"kind":"data","symbols":"","experiences":[{"pre":1,"action":1,"post":1}]})");
  EXPECT_EQ(e.field(), "world.experiences[0].pre");
}

// A PPDDL world by name or from texts is the world the command line's ppddl: string makes; a
// broken text is an error naming the request's member, line and column.
TEST(WorldSpecTest, PpddlWorldsFromRequests) {
  const std::string dir = kData + "/worlds/triangle-tireworld/";
  ASSERT_OK_AND_ASSIGN(WorldSpec named, WorldSpecFromRequest(Request(R"({"kind":"ppddl","name":"triangle-tireworld"})"), kData));
  ASSERT_OK_AND_ASSIGN(std::string domain, prada::ReadFile(dir + "domain.pddl"));
  ASSERT_OK_AND_ASSIGN(std::string problem, prada::ReadFile(dir + "p01.pddl"));
  EXPECT_EQ(std::get<PpddlWorldSpec>(named).domain, domain);
  EXPECT_EQ(std::get<PpddlWorldSpec>(named).problem, problem);
  WorldRequest uploaded;
  uploaded.kind = WorldKind::kPpddl;
  uploaded.domain = domain;
  uploaded.problem = problem;
  ASSERT_OK_AND_ASSIGN(WorldSpec texts, WorldSpecFromRequest(uploaded, kData));
  ASSERT_OK_AND_ASSIGN(WorldSpec files, ParseWorldSpec("ppddl:" + dir + "domain.pddl," + dir + "p01.pddl"));
  ASSERT_OK_AND_ASSIGN(WorldFactory a, MakeWorldFactory(named));
  ASSERT_OK_AND_ASSIGN(WorldFactory b, MakeWorldFactory(texts));
  ASSERT_OK_AND_ASSIGN(WorldFactory c, MakeWorldFactory(files));
  EXPECT_EQ(Trajectory(a), Trajectory(c));
  EXPECT_EQ(Trajectory(b), Trajectory(c));
  // The stored form reads back as the same request.
  ASSERT_OK_AND_ASSIGN(WorldRequest again, WorldRequestFromJson(ToJson(uploaded)));
  EXPECT_EQ(again.domain, domain);
  EXPECT_EQ(again.problem, problem);

  uploaded.domain = domain.substr(0, domain.size() / 2);
  ASSERT_OK_AND_ASSIGN(WorldSpec broken, WorldSpecFromRequest(uploaded, kData));
  auto made = MakeWorldFactory(broken);
  ASSERT_FALSE(made.ok());
  EXPECT_EQ(made.error().code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(made.error().field(), "world");
  EXPECT_NE(made.error().message().find("world.domain:"), std::string::npos) << made.error().message();
}

// One typed path: a session's request and the command line name the same world.
TEST(WorldSpecTest, RequestAndCommandLineMakeTheSameWorlds) {
  ASSERT_OK_AND_ASSIGN(WorldSpec from_request, WorldSpecFromRequest(Request(R"({"kind":"rules","name":"slippery"})"), kData));
  ASSERT_OK_AND_ASSIGN(WorldSpec from_string, ParseWorldSpec("rules:" + kData + "/worlds/slippery"));
  ASSERT_OK_AND_ASSIGN(WorldFactory a, MakeWorldFactory(from_request));
  ASSERT_OK_AND_ASSIGN(WorldFactory b, MakeWorldFactory(from_string));
  EXPECT_EQ(Trajectory(a), Trajectory(b));

  ASSERT_OK_AND_ASSIGN(WorldSpec desk_request, WorldSpecFromRequest(Request(R"({"kind":"desk"})"), kData));
  ASSERT_OK_AND_ASSIGN(WorldSpec desk_string, ParseWorldSpec("desk:thesis"));
  ASSERT_OK_AND_ASSIGN(WorldFactory c, MakeWorldFactory(desk_request));
  ASSERT_OK_AND_ASSIGN(WorldFactory d, MakeWorldFactory(desk_string));
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<World> wc, c());
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<World> wd, d());
  EXPECT_EQ(wc->state(), wd->state());
}

}  // namespace
}  // namespace rulelab::api
