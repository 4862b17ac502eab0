// The desk world's built-ins (engine/world/desk/builtins.h): the scenarios, valid and as the
// thesis describes them, and the embedded symbols, which are the data file's. That each
// scenario equals its file data/scenarios/<name>.json is tests/api/scenario_json_test.cpp's.
#include "engine/world/desk/builtins.h"

#include <gtest/gtest.h>

#include "desk_test_support.h"
#include "engine/formats/prada_symbols.h"
#include "engine/formats/prada_text.h"

namespace rulelab::desk {
namespace {

const std::string kSource = RULELAB_SOURCE_DIR;

TEST(DeskBuiltinsTest, ThreeValidScenariosByName) {
  EXPECT_EQ(BuiltinScenarioNames(), (std::vector<std::string>{"thesis", "tower", "balls"}));
  for (const std::string& name : BuiltinScenarioNames()) {
    const auto d = FindBuiltinScenario(name);
    ASSERT_TRUE(d.has_value()) << name;
    EXPECT_EQ(d->name, name);
    EXPECT_FALSE(d->notes.empty()) << name;
    ASSERT_OK(ValidateScenario(*d));
    EXPECT_NE(testing::MustCreate(*d), nullptr) << name;
  }
  EXPECT_FALSE(FindBuiltinScenario("castle").has_value());
  EXPECT_FALSE(FindBuiltinScenario("").has_value());
}

TEST(DeskBuiltinsTest, TheThesisScenarioIsTheThesissWorld) {
  // Four blocks and three boxes; the boxes and three blocks on the table, one block in a box.
  const ScenarioDescription d = testing::MustLoad("thesis");
  int blocks = 0, boxes = 0, on_table = 0, in_box = 0;
  for (const auto& o : d.objects) {
    blocks += o.kind == ObjectKind::kBlock;
    boxes += o.kind == ObjectKind::kBox;
    on_table += o.placement.kind == Placement::Kind::kTable;
    in_box += o.placement.kind == Placement::Kind::kIn;
  }
  EXPECT_EQ(blocks, 4);
  EXPECT_EQ(boxes, 3);
  EXPECT_EQ(on_table, 6);
  EXPECT_EQ(in_box, 1);
  EXPECT_EQ(d.table.id, 60);
}

TEST(DeskBuiltinsTest, TheSymbolsAreTheThesissTwentyAndFourActions) {
  ASSERT_OK_AND_ASSIGN(std::string text, prada::ReadFile(kSource + "/data/worlds/desk/symbols.dat"));
  EXPECT_EQ(DeskSymbolsText(), text);
  ASSERT_OK_AND_ASSIGN(Vocabulary file, prada::ReadSymbols(kSource + "/data/worlds/desk/symbols.dat"));
  EXPECT_EQ(file, *DeskVocabulary());
  EXPECT_EQ(DeskVocabulary().get(), DeskVocabulary().get());  // parsed once
  std::vector<std::string> actions, state;
  for (const Symbol& s : file.symbols()) (s.is_action() ? actions : state).push_back(s.name);
  EXPECT_EQ(actions, (std::vector<std::string>{"grab", "puton", "open", "close"}));
  EXPECT_EQ(state, (std::vector<std::string>{"table",    "block",      "ball",      "box",     "on",
                                             "contains", "closed",     "inhand",    "upright", "out",
                                             "size",     "clear",      "inhandNil", "above",   "aboveNotable",
                                             "height",   "sum_height", "onBox",     "filled",  "inClosedBox"}));
  // The same definitions as the test suite's copy of the thesis's symbols.
  const Vocabulary reference = rulelab::testing::DeskVocabulary();
  for (const Symbol& s : file.symbols()) {
    const auto id = reference.Find(s.name);
    ASSERT_TRUE(id.has_value()) << s.name;
    EXPECT_EQ(prada::WriteDefinition(file, s), prada::WriteDefinition(reference, reference.at(*id))) << s.name;
  }
}

}  // namespace
}  // namespace rulelab::desk
