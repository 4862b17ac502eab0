// Tests for engine/formats/prada_check.h: the summary of an experience file and the
// comparison of its listed derived literals with the recomputed ones.
#include "engine/formats/prada_check.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace rulelab::prada {
namespace {

using testing::DataPath;

TEST(PradaCheckTest, DesktopDataAgreesWithItself) {
  ASSERT_OK_AND_ASSIGN(Vocabulary v, ReadSymbols(DataPath("desktop/symbols.dat")));
  ASSERT_OK_AND_ASSIGN(ExperienceFile f, ReadExperiences(v, DataPath("desktop/data.dat")));
  ASSERT_OK_AND_ASSIGN(CheckReport r, Check(v, f));
  EXPECT_TRUE(r.mismatches.empty()) << r.mismatches[0].literal << ": " << r.mismatches[0].problem;
  EXPECT_EQ(r.objects, 7u);
  EXPECT_EQ(r.states, 30u);
  EXPECT_EQ(r.transitions, 29u);
  EXPECT_EQ(r.action_symbols, 2u);
  EXPECT_EQ(r.unchanged, 0u);
  EXPECT_EQ(r.checked_symbols, (std::vector<std::string>{"clear", "inhandNil"}));
}

TEST(PradaCheckTest, ScaleDataAgreesWithItself) {
  ASSERT_OK_AND_ASSIGN(Vocabulary v, ReadSymbols(DataPath("scale/scaleSymbols.dat")));
  ASSERT_OK_AND_ASSIGN(ExperienceFile f, ReadExperiences(v, DataPath("scale/scaleSamples.dat")));
  ASSERT_OK_AND_ASSIGN(CheckReport r, Check(v, f));
  EXPECT_TRUE(r.mismatches.empty()) << r.mismatches[0].literal << ": " << r.mismatches[0].problem;
  EXPECT_EQ(r.transitions, 160u);
  EXPECT_EQ(r.checked_symbols,
            (std::vector<std::string>{"clear", "inhandNil", "above", "aboveNotable", "aboveScalePan",
                                      "aboveScalePart1", "aboveScalePart2", "numAbove", "scaleTowerDiff"}));
}

TEST(PradaCheckTest, ReportsEachKindOfMismatch) {
  ASSERT_OK_AND_ASSIGN(Vocabulary v, ReadSymbols(DataPath("desktop/symbols.dat")));
  // 66 stands on 65 on the table 60. Line 2 (index 1) lists clear(65) wrongly, omits clear(66)
  // and gives height(66) as 5 (it is 1); line 4 (index 3) lists the derived facts correctly.
  const std::string text =
      "# t=0\n"
      "table(60) block(65) block(66) on(65 60) on(66 65) clear(65) inhandNil() height(60)=0 height(65)=0 height(66)=5\n"
      "grab(66)\n"
      "table(60) block(65) block(66) on(65 60) inhand(66) clear(65) clear(66) height(60)=0 height(65)=0 height(66)=0\n";
  ASSERT_OK_AND_ASSIGN(ExperienceFile f, ParseExperiences(v, text, "wrong.dat"));
  ASSERT_OK_AND_ASSIGN(CheckReport r, Check(v, f));
  EXPECT_EQ(r.checked_symbols, (std::vector<std::string>{"clear", "inhandNil", "height"}));
  ASSERT_EQ(r.mismatches.size(), 3u);
  EXPECT_EQ(r.mismatches[0].line, 1u);
  EXPECT_EQ(r.mismatches[0].literal, "clear(65)");
  EXPECT_EQ(r.mismatches[0].problem, "listed but not derived");
  EXPECT_EQ(r.mismatches[1].line, 1u);
  EXPECT_EQ(r.mismatches[1].literal, "clear(66)");
  EXPECT_EQ(r.mismatches[1].problem, "derived but not listed");
  EXPECT_EQ(r.mismatches[2].line, 1u);
  EXPECT_EQ(r.mismatches[2].literal, "height(66)");
  EXPECT_EQ(r.mismatches[2].problem, "listed 5, derived 1");
  EXPECT_EQ(r.states, 2u);
  EXPECT_EQ(r.transitions, 1u);
  EXPECT_EQ(r.actions, 1u);
}

TEST(PradaCheckTest, FunctionValuesMissingOrUndefined) {
  ASSERT_OK_AND_ASSIGN(Vocabulary v, ReadSymbols(DataPath("scale/scaleSymbols.dat")));
  // scaleTowerDiff is defined only for scales: 60 has none; numAbove(65) is left out.
  const std::string text = "table(60) block(65) on(65 60) numAbove(60)=0 scaleTowerDiff(60)=0\n";
  ASSERT_OK_AND_ASSIGN(ExperienceFile f, ParseExperiences(v, text, "wrong.dat"));
  ASSERT_OK_AND_ASSIGN(CheckReport r, Check(v, f));
  ASSERT_EQ(r.mismatches.size(), 2u);
  EXPECT_EQ(r.mismatches[0].literal, "numAbove(65)=0");
  EXPECT_EQ(r.mismatches[0].problem, "derived but not listed");
  EXPECT_EQ(r.mismatches[1].literal, "scaleTowerDiff(60)=0");
  EXPECT_EQ(r.mismatches[1].problem, "listed but not derived (undefined)");
}

TEST(PradaCheckTest, SymbolsTheFileNeverListsAreNotChecked) {
  ASSERT_OK_AND_ASSIGN(Vocabulary v, ReadSymbols(DataPath("desktop/symbols.dat")));
  ASSERT_OK_AND_ASSIGN(ExperienceFile f, ParseExperiences(v, "on(65 60)\ngrab(65)\ninhand(65)\n", "x.dat"));
  ASSERT_OK_AND_ASSIGN(CheckReport r, Check(v, f));
  EXPECT_TRUE(r.checked_symbols.empty());
  EXPECT_TRUE(r.mismatches.empty());
  EXPECT_EQ(r.objects, 2u);
}

}  // namespace
}  // namespace rulelab::prada
