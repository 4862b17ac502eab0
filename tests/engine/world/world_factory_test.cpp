// MakeWorldFactory (engine/world/world_factory.h): every kind of world description, the fresh
// worlds its factory makes, and the errors that make nothing.
#include "engine/world/world_factory.h"

#include <gtest/gtest.h>

#include "engine/formats/prada_text.h"
#include "engine/world/desk/builtins.h"
#include "test_support.h"

namespace rulelab {
namespace {

const std::string kSlippery = std::string(RULELAB_SOURCE_DIR) + "/data/worlds/slippery/";

RulesWorldSpec SlipperyFiles() {
  RulesWorldSpec r;
  r.symbols = kSlippery + "symbols.dat";
  r.rules = kSlippery + "rules.dat";
  r.state = kSlippery + "state.dat";
  return r;
}

TEST(WorldFactoryTest, DeskWorldsStartFromTheScenario) {
  ASSERT_OK_AND_ASSIGN(WorldFactory make, MakeWorldFactory(DeskWorldSpec{*desk::FindBuiltinScenario("thesis")}));
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<World> a, make());
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<World> b, make());
  EXPECT_EQ(a->state().objects().size(), 8u);  // the table and seven objects
  EXPECT_EQ(&a->vocabulary(), desk::DeskVocabulary().get());
  Rng rng(3);
  ASSERT_OK(a->Step(a->RandomAction(rng), rng));
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<World> c, make());
  EXPECT_EQ(c->state(), b->state());  // a fresh world each time, whatever the others did
  EXPECT_TRUE(c->SceneNow().has_value());
}

TEST(WorldFactoryTest, RulesWorldsFromFilesOrTextsAreTheSame) {
  RulesWorldSpec texts;
  texts.source = RulesWorldSpec::Source::kTexts;
  ASSERT_OK_AND_ASSIGN(texts.symbols, prada::ReadFile(kSlippery + "symbols.dat"));
  ASSERT_OK_AND_ASSIGN(texts.rules, prada::ReadFile(kSlippery + "rules.dat"));
  ASSERT_OK_AND_ASSIGN(texts.state, prada::ReadFile(kSlippery + "state.dat"));
  for (NoiseModel noise : {NoiseModel::kFlipLiteral, NoiseModel::kNoChange}) {
    RulesWorldSpec files = SlipperyFiles();
    files.noise = texts.noise = noise;
    ASSERT_OK_AND_ASSIGN(WorldFactory from_files, MakeWorldFactory(files));
    ASSERT_OK_AND_ASSIGN(WorldFactory from_texts, MakeWorldFactory(texts));
    ASSERT_OK_AND_ASSIGN(std::unique_ptr<World> a, from_files());
    ASSERT_OK_AND_ASSIGN(std::unique_ptr<World> b, from_texts());
    const auto* rules = dynamic_cast<const RulesWorld*>(a.get());
    ASSERT_NE(rules, nullptr);
    EXPECT_EQ(rules->description().noise, noise);
    Rng ra(5), rb(5);
    for (int t = 0; t < 50; ++t) {
      ASSERT_OK_AND_ASSIGN(Experience ea, a->Step(a->RandomAction(ra), ra));
      ASSERT_OK_AND_ASSIGN(Experience eb, b->Step(b->RandomAction(rb), rb));
      ASSERT_EQ(ea.post, eb.post) << t;
    }
  }
}

TEST(WorldFactoryTest, WhatCannotBeMadeIsAnErrorNamingIt) {
  RulesWorldSpec missing = SlipperyFiles();
  missing.rules = kSlippery + "no_such_rules.dat";
  const auto no_file = MakeWorldFactory(missing);
  ASSERT_FALSE(no_file.ok());
  EXPECT_NE(no_file.error().message().find("no_such_rules.dat"), std::string::npos) << no_file.error().message();

  RulesWorldSpec bad;
  bad.source = RulesWorldSpec::Source::kTexts;
  bad.label = "upload";
  ASSERT_OK_AND_ASSIGN(bad.symbols, prada::ReadFile(kSlippery + "symbols.dat"));
  bad.rules = "ACTION:\n  grab(X)\nCONTEXT:\n  wobbly(X)\nOUTCOMES:\n  1 <noise>\n";
  ASSERT_OK_AND_ASSIGN(bad.state, prada::ReadFile(kSlippery + "state.dat"));
  const auto unparsed = MakeWorldFactory(bad);
  ASSERT_FALSE(unparsed.ok());
  EXPECT_EQ(unparsed.error().code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(unparsed.error().field(), "upload");
  EXPECT_EQ(unparsed.error().message().rfind("upload.rules:", 0), 0u) << unparsed.error().message();
  EXPECT_NE(unparsed.error().message().find("wobbly"), std::string::npos);

  desk::ScenarioDescription overlapping = *desk::FindBuiltinScenario("tower");
  overlapping.objects[3].placement = overlapping.objects[0].placement;
  EXPECT_FALSE(MakeWorldFactory(DeskWorldSpec{overlapping}).ok());

  const auto data = MakeWorldFactory(DataSpec{desk::DeskVocabulary(), {}});
  ASSERT_FALSE(data.ok());
  EXPECT_EQ(data.error().field(), "kind");
}

}  // namespace
}  // namespace rulelab
