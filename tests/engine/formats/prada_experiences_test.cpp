// Tests for engine/formats/prada_experiences.h: reading SASAS files and single state lines,
// writing experiences back, and one test per class of error.
#include "engine/formats/prada_experiences.h"

#include <gtest/gtest.h>

#include "engine/formats/prada_text.h"
#include "test_support.h"

namespace rulelab::prada {
namespace {

using testing::Atom;
using testing::DataPath;

class PradaExperiencesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_OK_AND_ASSIGN(desktop_, ReadSymbols(DataPath("desktop/symbols.dat")));
    ASSERT_OK_AND_ASSIGN(scale_, ReadSymbols(DataPath("scale/scaleSymbols.dat")));
  }
  // Parses `text` as "bad.dat" and checks the error names "bad.dat:<line>" and `problem`.
  void ExpectError(const Vocabulary& v, const std::string& text, int line, const std::string& problem) {
    auto r = ParseExperiences(v, text, "bad.dat");
    ASSERT_FALSE(r.ok()) << "parsed without error:\n" << text;
    const std::string& m = r.error().message();
    EXPECT_NE(m.find("bad.dat:" + std::to_string(line) + ":"), std::string::npos) << m;
    EXPECT_NE(m.find(problem), std::string::npos) << "expected '" << problem << "' in: " << m;
    EXPECT_EQ(r.error().code(), ErrorCode::kParseError);
  }
  Vocabulary desktop_, scale_;
};

TEST_F(PradaExperiencesTest, ReadsDesktopData) {
  ASSERT_OK_AND_ASSIGN(ExperienceFile f, ReadExperiences(desktop_, DataPath("desktop/data.dat")));
  EXPECT_EQ(f.states.size(), 30u);
  ASSERT_EQ(f.experiences.size(), 29u);
  EXPECT_EQ(f.pre_state.size(), 29u);
  EXPECT_EQ(f.action_line.size(), 29u);
  // Line 1 is "# t=0", line 2 the first state, line 3 "grab(65)".
  EXPECT_EQ(f.states[0].line, 1u);
  EXPECT_EQ(f.action_line[0], 2u);
  EXPECT_EQ(f.pre_state[0], 0u);
  EXPECT_EQ(f.pre_state[28], 28u);
  const Experience& e = f.experiences[0];
  EXPECT_EQ(e.action, Atom(desktop_, "grab", {65}));
  EXPECT_EQ(e.pre.objects(), (std::vector<ObjectId>{60, 65, 66, 67, 68, 69, 70}));
  EXPECT_TRUE(e.pre.Holds(Atom(desktop_, "on", {65, 60})));
  EXPECT_FALSE(e.post.Holds(Atom(desktop_, "on", {65, 60})));
  EXPECT_TRUE(e.post.Holds(Atom(desktop_, "inhand", {65})));
  ASSERT_NE(e.pre.Value(Atom(desktop_, "size", {60})), nullptr);
  EXPECT_EQ(*e.pre.Value(Atom(desktop_, "size", {60})), 4);
  EXPECT_EQ(e.weight, 1);
  // Derived literals are kept aside, never stored in the state.
  EXPECT_FALSE(e.pre.Holds(Atom(desktop_, "clear", {65})));
  const auto& listed = f.states[0].listed_derived_atoms;
  EXPECT_NE(std::find(listed.begin(), listed.end(), Atom(desktop_, "clear", {65})), listed.end());
  EXPECT_NE(std::find(listed.begin(), listed.end(), Atom(desktop_, "inhandNil", {})), listed.end());
  // Consecutive experiences share the state between them.
  for (size_t i = 0; i + 1 < f.experiences.size(); ++i) {
    EXPECT_EQ(f.experiences[i].post.atoms(), f.experiences[i + 1].pre.atoms()) << i;
  }
}

TEST_F(PradaExperiencesTest, ReadsScaleDataWithCrlf) {
  ASSERT_OK_AND_ASSIGN(ExperienceFile f, ReadExperiences(scale_, DataPath("scale/scaleSamples.dat")));
  EXPECT_EQ(f.states.size(), 161u);
  EXPECT_EQ(f.experiences.size(), 160u);
  EXPECT_EQ(f.experiences[0].action, Atom(scale_, "grab", {85}));
  EXPECT_FALSE(f.states[0].listed_derived_values.empty());  // numAbove, scaleTowerDiff
}

TEST_F(PradaExperiencesTest, ReadsPlanStateAsAStateLine) {
  ASSERT_OK_AND_ASSIGN(std::string text, ReadFile(DataPath("desktop/plan_state.dat")));
  const auto lines = SplitLines(text);
  ASSERT_EQ(lines.size(), 1u);
  ASSERT_OK_AND_ASSIGN(StateLine s, ParseStateLine(desktop_, lines[0], "plan_state.dat:1"));
  EXPECT_EQ(s.state.objects(), (std::vector<ObjectId>{60, 65, 66, 67, 68, 69, 70, 71, 72}));
  EXPECT_TRUE(s.state.Holds(Atom(desktop_, "on", {66, 72})));  // written "on(66,72)"
  EXPECT_TRUE(s.state.Holds(Atom(desktop_, "ball", {65})));
  EXPECT_EQ(*s.state.Value(Atom(desktop_, "size", {72})), 2);
}

TEST_F(PradaExperiencesTest, ReadsScaleStateAsAStateLine) {
  ASSERT_OK_AND_ASSIGN(std::string text, ReadFile(DataPath("scale/state.dat")));
  const auto lines = SplitLines(text);
  ASSERT_EQ(lines.size(), 1u);
  ASSERT_OK_AND_ASSIGN(StateLine s, ParseStateLine(scale_, lines[0], "state.dat:1"));
  EXPECT_TRUE(s.state.Holds(Atom(scale_, "scale", {71})));
  EXPECT_FALSE(s.listed_derived_values.empty());
  // The file's numAbove(60)=7 is kept aside, not stored.
  EXPECT_EQ(s.state.Value(Atom(scale_, "numAbove", {60})), nullptr);
}

TEST_F(PradaExperiencesTest, ObjectsMentionedOnlyInDerivedLiteralsAreObjects) {
  ASSERT_OK_AND_ASSIGN(StateLine s, ParseStateLine(desktop_, "on(65 60) clear(70)", "x:1"));
  EXPECT_EQ(s.state.objects(), (std::vector<ObjectId>{60, 65, 70}));
  EXPECT_EQ(s.listed_derived_atoms, (std::vector<GroundAtom>{Atom(desktop_, "clear", {70})}));
}

TEST_F(PradaExperiencesTest, ActionsMayHaveObjectsOutsideTheStateLines) {
  ASSERT_OK_AND_ASSIGN(ExperienceFile f, ParseExperiences(desktop_, "on(65 60)\ngrab(77)\non(65 60)\n", "x.dat"));
  ASSERT_EQ(f.experiences.size(), 1u);
  EXPECT_TRUE(f.experiences[0].pre.HasObject(77));
  EXPECT_TRUE(f.experiences[0].post.HasObject(77));
  EXPECT_FALSE(f.experiences[0].changed());
}

TEST_F(PradaExperiencesTest, TwoStateLinesInARowStartANewTrajectory) {
  ASSERT_OK_AND_ASSIGN(ExperienceFile f,
                       ParseExperiences(desktop_,
                                        "on(65 60)\ngrab(65)\ninhand(65)\n\n# second\n"
                                        "on(66 60)\ngrab(66)\ninhand(66)\n",
                                        "x.dat"));
  EXPECT_EQ(f.states.size(), 4u);
  ASSERT_EQ(f.experiences.size(), 2u);
  EXPECT_EQ(f.pre_state, (std::vector<size_t>{0, 2}));
  EXPECT_EQ(f.action_line, (std::vector<size_t>{1, 6}));
  EXPECT_EQ(f.experiences[1].action, Atom(desktop_, "grab", {66}));
}

TEST_F(PradaExperiencesTest, EmptyInputHasNoExperiences) {
  ASSERT_OK_AND_ASSIGN(ExperienceFile f, ParseExperiences(desktop_, "# nothing\n\n", "x.dat"));
  EXPECT_TRUE(f.states.empty());
  EXPECT_TRUE(f.experiences.empty());
}

// Write, read: equal experiences; write again: equal text.
void ExpectRoundTrip(const Vocabulary& v, const std::vector<Experience>& experiences) {
  const std::string text = WriteExperiences(v, experiences);
  ASSERT_OK_AND_ASSIGN(ExperienceFile again, ParseExperiences(v, text, "written.dat"));
  ASSERT_EQ(again.experiences.size(), experiences.size());
  for (size_t i = 0; i < experiences.size(); ++i) EXPECT_EQ(again.experiences[i], experiences[i]) << i;
  EXPECT_EQ(WriteExperiences(v, again.experiences), text);
}

TEST_F(PradaExperiencesTest, RoundTrips) {
  ASSERT_OK_AND_ASSIGN(ExperienceFile desktop, ReadExperiences(desktop_, DataPath("desktop/data.dat")));
  ExpectRoundTrip(desktop_, desktop.experiences);
  ASSERT_OK_AND_ASSIGN(ExperienceFile scale, ReadExperiences(scale_, DataPath("scale/scaleSamples.dat")));
  ExpectRoundTrip(scale_, scale.experiences);
  // Experiences that are not one chain: every break starts a new "# t=0" trajectory.
  std::vector<Experience> shuffled = {desktop.experiences[5], desktop.experiences[2], desktop.experiences[3]};
  ExpectRoundTrip(desktop_, shuffled);
  const std::string text = WriteExperiences(desktop_, shuffled);
  // 5 -> 2 breaks the chain, 2 -> 3 continues it: two trajectories.
  size_t starts = 0;
  for (size_t at = text.find("# t=0"); at != std::string::npos; at = text.find("# t=0", at + 1)) ++starts;
  EXPECT_EQ(starts, 2u) << text;
}

TEST_F(PradaExperiencesTest, ParsesActions) {
  ASSERT_OK_AND_ASSIGN(GroundAtom a, ParseAction(desktop_, "  puton(60) ", "x:1"));
  EXPECT_EQ(a, Atom(desktop_, "puton", {60}));
  EXPECT_FALSE(ParseAction(desktop_, "on(65 60)", "x:1").ok());
  EXPECT_FALSE(ParseAction(desktop_, "grab(65) grab(66)", "x:1").ok());
  EXPECT_FALSE(ParseAction(desktop_, "-grab(65)", "x:1").ok());
  EXPECT_FALSE(ParseAction(desktop_, "grab(X)", "x:1").ok());
}

TEST_F(PradaExperiencesTest, UnknownSymbol) {
  ExpectError(desktop_, "on(65 60)\ngrab(65)\non(65 60) flying(65)\n", 3, "unknown symbol 'flying'");
}
TEST_F(PradaExperiencesTest, WrongArity) {
  ExpectError(desktop_, "# t=0\non(65)\n", 2, "'on' takes 2 arguments, found 1");
}
TEST_F(PradaExperiencesTest, BadNumber) {
  ExpectError(desktop_, "on(65 60) size(65)=big\n", 1, "bad number 'big'");
}
TEST_F(PradaExperiencesTest, NotAnObjectId) {
  ExpectError(desktop_, "on(65 X)\n", 1, "argument 'X' of 'on' is not an object id");
}
TEST_F(PradaExperiencesTest, ValueOutsideIntegerSet) {
  ExpectError(scale_, "table(60) size(65)=7\n", 1, "value 7 is not in the declared set of 'size'");
}
TEST_F(PradaExperiencesTest, FunctionWithoutValue) {
  ExpectError(desktop_, "on(65 60) size(65)\n", 1, "function 'size' needs a value");
  ExpectError(desktop_, "on(65 60) size(65)<3\n", 1, "function 'size' needs a value");
}
TEST_F(PradaExperiencesTest, PredicateWithValue) {
  ExpectError(desktop_, "on(65 60)=1\n", 1, "'on' is a predicate and takes no value");
}
TEST_F(PradaExperiencesTest, NegatedLiteralInAState) {
  ExpectError(desktop_, "on(65 60) -on(60 65)\n", 1, "negated literal '-on(...)' in a state");
}
TEST_F(PradaExperiencesTest, ActionInAStateLine) {
  ExpectError(desktop_, "on(65 60)\ngrab(65)\non(65 60) grab(65)\n", 3, "action 'grab' in a state line");
}
TEST_F(PradaExperiencesTest, TwoActionsOnOneLine) {
  ExpectError(desktop_, "on(65 60)\ngrab(65) grab(66)\non(65 60)\n", 2, "expected exactly one action, found 2");
}
TEST_F(PradaExperiencesTest, TwoActionsInARow) {
  ExpectError(desktop_, "on(65 60)\ngrab(65)\n# comment\ngrab(66)\non(65 60)\n", 4, "two action lines in a row");
}
TEST_F(PradaExperiencesTest, ActionBeforeFirstState) {
  ExpectError(desktop_, "# t=0\ngrab(65)\non(65 60)\n", 2, "an action before the first state");
}
TEST_F(PradaExperiencesTest, ActionWithoutFollowingState) {
  ExpectError(desktop_, "on(65 60)\ngrab(65)\n\n# end\n", 2, "the action has no following state line");
}
TEST_F(PradaExperiencesTest, UnclosedParenthesis) {
  ExpectError(desktop_, "on(65 60) block(65\n", 1, "unclosed parenthesis in 'block('");
}
TEST_F(PradaExperiencesTest, MissingArgumentList) {
  ExpectError(desktop_, "on(65 60) block\n", 1, "literal 'block' needs an argument list");
}
TEST_F(PradaExperiencesTest, GarbageAfterALiteral) {
  ExpectError(desktop_, "on(65 60)x\n", 1, "unexpected 'x' after literal 'on(...)'");
}
TEST_F(PradaExperiencesTest, NotALiteral) {
  ExpectError(desktop_, "on(65 60) (65)\n", 1, "expected a literal such as on(1 2), found '('");
  ExpectError(desktop_, "on(65 60) -\n", 1, "expected a literal such as on(1 2), found the end of the line");
}
TEST_F(PradaExperiencesTest, ErrorsNameTheColumn) {
  auto r = ParseExperiences(desktop_, "on(65 60) flying(65)\n", "bad.dat");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message().find("bad.dat:1:11:"), std::string::npos) << r.error().message();
}

}  // namespace
}  // namespace rulelab::prada
