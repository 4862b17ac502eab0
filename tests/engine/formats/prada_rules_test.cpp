// Tests for engine/formats/prada_rules.h: reading libPRADA's rules files, writing them back,
// and one test per class of error.
#include "engine/formats/prada_rules.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace rulelab::prada {
namespace {

using testing::DataPath;
using testing::Sym;

// Write, read, write again: equal rule sets and equal text.
void ExpectRoundTrip(const Vocabulary& v, const RuleSet& rs) {
  const std::string text = WriteRules(v, rs);
  ASSERT_OK_AND_ASSIGN(RuleSet again, ParseRules(v, text, "written.dat"));
  EXPECT_EQ(again, rs) << text;
  EXPECT_EQ(WriteRules(v, again), text);
}

class PradaRulesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_OK_AND_ASSIGN(desktop_, ReadSymbols(DataPath("desktop/symbols.dat")));
    ASSERT_OK_AND_ASSIGN(scale_, ReadSymbols(DataPath("scale/scaleSymbols.dat")));
  }
  // Parses `text` as "bad.dat" and checks the error names "bad.dat:<line>" and `problem`.
  void ExpectError(const std::string& text, int line, const std::string& problem) {
    auto r = ParseRules(desktop_, text, "bad.dat");
    ASSERT_FALSE(r.ok()) << "parsed without error:\n" << text;
    const std::string& m = r.error().message();
    EXPECT_NE(m.find("bad.dat:" + std::to_string(line) + ":"), std::string::npos) << m;
    EXPECT_NE(m.find(problem), std::string::npos) << "expected '" << problem << "' in: " << m;
    EXPECT_EQ(r.error().code(), ErrorCode::kParseError);
  }
  // A one-rule file: ACTION on line 1, its literal on 2, CONTEXT 3, context 4, OUTCOMES 5,
  // outcomes from line 6.
  static std::string OneRule(const std::string& action, const std::string& context, const std::string& outcomes) {
    return "ACTION:\n  " + action + "\nCONTEXT:\n  " + context + "\nOUTCOMES:\n" + outcomes;
  }
  Vocabulary desktop_, scale_;
};

TEST_F(PradaRulesTest, ReadsDesktopLearnedRules) {
  ASSERT_OK_AND_ASSIGN(RuleSet rs, ReadRules(desktop_, DataPath("desktop/libprada_learned_rules.dat")));
  // The default rule is read into default_noise_probability; the rest keep file order.
  ASSERT_EQ(rs.rules.size(), 3u);
  EXPECT_EQ(rs.default_noise_probability, 0.5);
  const Rule& puton = rs.rules[0];
  EXPECT_EQ(ToString(desktop_, puton.action), "puton(X)");
  EXPECT_EQ(ToString(desktop_, puton.context), "inhand(Y)");
  ASSERT_EQ(puton.outcomes.size(), 1u);
  EXPECT_EQ(puton.outcomes[0].probability, 0.71010750616399765);  // full precision
  EXPECT_EQ(ToString(desktop_, puton.outcomes[0].changes), "on(Y X) upright(Y) -inhand(Y)");
  EXPECT_EQ(puton.noise_probability, 0.28989249383600235);
  EXPECT_EQ(puton.DeicticReferences(), (std::vector<int>{1}));
  EXPECT_EQ(ToString(desktop_, rs.rules[1].context), "on(X Y) clear(X)");
  EXPECT_EQ(ToString(desktop_, rs.rules[2].context), "-clear(X)");
  EXPECT_TRUE(rs.rules[2].outcomes.empty());
  EXPECT_EQ(rs.rules[2].noise_probability, 1);
}

TEST_F(PradaRulesTest, ReadsEveryRulesFile) {
  ASSERT_OK_AND_ASSIGN(RuleSet plan, ReadRules(desktop_, DataPath("desktop/plan_rules.dat")));
  EXPECT_EQ(plan.rules.size(), 3u);
  ASSERT_OK_AND_ASSIGN(RuleSet learned, ReadRules(scale_, DataPath("scale/libprada_learned_rules.dat")));
  EXPECT_EQ(learned.rules.size(), 13u);
  // Function literals: =?, comparisons and += offsets.
  EXPECT_EQ(ToString(scale_, learned.rules[0].context), "inhand(Y) aboveScalePart2(X Z) size(Y)<=1 scaleBalance(Z)=?");
  EXPECT_EQ(ToString(scale_, learned.rules[0].outcomes[0].changes), "on(Y X) scaleBalance(Z)+=1 -inhand(Y)");
  EXPECT_EQ(learned.rules[0].noise_probability, 1.0000000000000001e-05);
  // The hand-written scale rules: CRLF, "0 <noise>", default rule 0.05 / 0.95.
  ASSERT_OK_AND_ASSIGN(RuleSet hand, ReadRules(scale_, DataPath("scale/rules.dat")));
  EXPECT_EQ(hand.rules.size(), 10u);
  EXPECT_EQ(hand.default_noise_probability, 0.95);
  for (const Rule& r : hand.rules) EXPECT_EQ(r.noise_probability, 0) << ToString(scale_, r.action);
  EXPECT_EQ(ToString(scale_, hand.rules[5].outcomes[1].changes), "on(Y X) scaleBalance(Z)=4 -inhand(Y)");
}

TEST_F(PradaRulesTest, WithoutADefaultRuleTheDefaultNoiseIsOneHalf) {
  ASSERT_OK_AND_ASSIGN(RuleSet rs, ParseRules(desktop_, OneRule("grab(X)", "--", "  1 inhand(X)\n"), "x.dat"));
  ASSERT_EQ(rs.rules.size(), 1u);
  EXPECT_EQ(rs.default_noise_probability, 0.5);
  EXPECT_EQ(rs.rules[0].noise_probability, 0);  // no <noise> line
  EXPECT_TRUE(rs.rules[0].context.empty());
}

TEST_F(PradaRulesTest, DefaultNoiseWithinToleranceOfOneStaysAProbability) {
  // 0 + 1.0000005 sums to 1 within the tolerance; the noise is kept at 1 so that the rule set
  // writes back as "1 - noise" = 0, not as a negative probability it would then reject.
  ASSERT_OK_AND_ASSIGN(RuleSet rs, ParseRules(desktop_, OneRule("default()", "--", "  0 <no-change>\n  1.0000005 <noise>\n"),
                                              "x.dat"));
  EXPECT_EQ(rs.default_noise_probability, 1);
  ExpectRoundTrip(desktop_, rs);
}

TEST_F(PradaRulesTest, VariablesObjectsAndCanonicalOrder) {
  ASSERT_OK_AND_ASSIGN(RuleSet rs, ParseRules(desktop_,
                                              OneRule("grab(X)", "-clear(Y) size(X)>2 on(X 6) table(60)",
                                                      "  0.5 -on(X 6) inhand(X)\n  0.25 <no-change>\n  0.25 <noise>\n"),
                                              "x.dat"));
  const Rule& r = rs.rules[0];
  // libPRADA writes variables 6..9 as digits; objects are 10 and up.
  EXPECT_EQ(ToString(desktop_, r.context), "table(60) on(X A) size(X)>2 -clear(Y)");
  EXPECT_EQ(r.context[0].args[0], Term::Object(60));
  EXPECT_EQ(r.context[1].args[0], Term::Var(0));
  EXPECT_EQ(r.context[1].args[1], Term::Var(6));
  EXPECT_EQ(ToString(desktop_, r.outcomes[0].changes), "inhand(X) -on(X A)");
  EXPECT_TRUE(r.outcomes[1].changes.empty());
  EXPECT_EQ(r.DeicticReferences(), (std::vector<int>{1, 6}));
}

TEST_F(PradaRulesTest, RoundTrips) {
  for (const char* file : {"desktop/libprada_learned_rules.dat", "desktop/plan_rules.dat"}) {
    SCOPED_TRACE(file);
    ASSERT_OK_AND_ASSIGN(RuleSet rs, ReadRules(desktop_, DataPath(file)));
    ExpectRoundTrip(desktop_, rs);
  }
  for (const char* file : {"scale/libprada_learned_rules.dat", "scale/rules.dat"}) {
    SCOPED_TRACE(file);
    ASSERT_OK_AND_ASSIGN(RuleSet rs, ReadRules(scale_, DataPath(file)));
    ExpectRoundTrip(scale_, rs);
  }
  ExpectRoundTrip(desktop_, RuleSet{});
}

TEST_F(PradaRulesTest, WritesLibPradasLayout) {
  ASSERT_OK_AND_ASSIGN(RuleSet rs, ReadRules(desktop_, DataPath("desktop/libprada_learned_rules.dat")));
  const std::string text = WriteRules(desktop_, rs);
  EXPECT_EQ(text.rfind("#rules = 4\n# Rule #0  (1 out of 4)\nACTION:\n  default()\nCONTEXT:\n  --\nOUTCOMES:\n"
                       "  0.5 <no-change>\n  0.5 <noise>\n",
                       0),
            0u)
      << text;
  EXPECT_NE(text.find("# Rule #3  (4 out of 4)\nACTION:\n  grab(X)\nCONTEXT:\n  -clear(X) \nOUTCOMES:\n  1 <noise>\n"),
            std::string::npos)
      << text;
}

TEST_F(PradaRulesTest, UnknownSymbol) {
  ExpectError(OneRule("grab(X)", "flying(X)", "  1 <noise>\n"), 4, "unknown symbol 'flying'");
}
TEST_F(PradaRulesTest, WrongArity) {
  ExpectError(OneRule("grab(X)", "on(X)", "  1 <noise>\n"), 4, "'on' takes 2 arguments, found 1");
  ExpectError(OneRule("grab(X Y)", "--", "  1 <noise>\n"), 2, "'grab' takes 1 argument, found 2");
}
TEST_F(PradaRulesTest, BadNumber) {
  ExpectError(OneRule("grab(X)", "size(X)<=big", "  1 <noise>\n"), 4, "bad number 'big'");
}
TEST_F(PradaRulesTest, BadArgument) {
  ExpectError(OneRule("grab(X)", "on(X foo)", "  1 <noise>\n"), 4,
              "argument 'foo' of 'on' is neither a variable (X Y Z V W U ...) nor an object id");
}
TEST_F(PradaRulesTest, BadProbability) {
  ExpectError(OneRule("grab(X)", "--", "  1.5 inhand(X)\n"), 6, "bad outcome probability '1.5'");
  ExpectError(OneRule("grab(X)", "--", "  0.5 inhand(X)\n  abc <noise>\n"), 7, "bad outcome probability 'abc'");
  ExpectError(OneRule("grab(X)", "--", "  -0.5 inhand(X)\n"), 6, "bad outcome probability '-0.5'");
}
TEST_F(PradaRulesTest, ProbabilitiesDoNotSumToOne) {
  ExpectError(OneRule("grab(X)", "--", "  0.5 inhand(X)\n  0.4 <noise>\n"), 1,
              "outcome probabilities sum to 0.9, not 1");
}
TEST_F(PradaRulesTest, OutcomeVariableNotBound) {
  ExpectError(OneRule("grab(X)", "on(X Y)", "  1 on(X Z)\n  0 <noise>\n"), 1,
              "outcome variable Z in 'on(X Z)' is bound by neither the action nor the context");
}
TEST_F(PradaRulesTest, OutcomeChangesADerivedSymbol) {
  ExpectError(OneRule("grab(X)", "--", "  1 clear(X)\n"), 1,
              "outcome 'clear(X)' changes conjunction symbol 'clear'; outcomes change only primitives");
}
TEST_F(PradaRulesTest, OutcomeWithAComparison) {
  ExpectError(OneRule("grab(X)", "--", "  1 size(X)<2\n"), 1, "a function is set with '=' or changed with '+='");
}
TEST_F(PradaRulesTest, OutcomeGivesAPredicateAValue) {
  ExpectError(OneRule("grab(X)", "--", "  1 inhand(X)=1\n"), 1, "predicate 'inhand' takes no value");
}
TEST_F(PradaRulesTest, ActionIsNotAnActionSymbol) {
  ExpectError(OneRule("on(X Y)", "--", "  1 <noise>\n"), 1, "'on' is not an action symbol");
}
TEST_F(PradaRulesTest, NegatedAction) {
  ExpectError(OneRule("-grab(X)", "--", "  1 <noise>\n"), 1, "the action is a plain atom");
}
TEST_F(PradaRulesTest, ActionInAContext) {
  ExpectError(OneRule("grab(X)", "puton(X)", "  1 <noise>\n"), 1, "action 'puton' used in a context");
}
TEST_F(PradaRulesTest, PredicateComparedWithANumber) {
  ExpectError(OneRule("grab(X)", "on(X Y)=3", "  1 <noise>\n"), 1,
              "'on(X Y)=3': predicate 'on' cannot be compared with a number");
}
TEST_F(PradaRulesTest, FunctionWithoutAComparison) {
  ExpectError(OneRule("grab(X)", "size(X)", "  1 <noise>\n"), 1, "a context compares function 'size'");
  ExpectError(OneRule("grab(X)", "size(X)+=1", "  1 <noise>\n"), 1, "a context compares function 'size'");
}
TEST_F(PradaRulesTest, NegatedFunctionLiteral) {
  ExpectError(OneRule("grab(X)", "-size(X)=3", "  1 <noise>\n"), 4, "a function literal cannot be negated");
}
TEST_F(PradaRulesTest, UnclosedParenthesis) {
  ExpectError(OneRule("grab(X)", "on(X Y", "  1 <noise>\n"), 4, "unclosed parenthesis in 'on('");
}
TEST_F(PradaRulesTest, TextBeforeTheFirstRule) {
  ExpectError("#rules = 1\nhello\n" + OneRule("grab(X)", "--", "  1 <noise>\n"), 2, "expected 'ACTION:', found 'hello'");
}
TEST_F(PradaRulesTest, SectionBeforeAction) {
  ExpectError("CONTEXT:\n  --\n", 1, "'CONTEXT:' before the rule's ACTION:");
  ExpectError("ACTION:\nOUTCOMES:\n", 2, "'OUTCOMES:' before the rule's ACTION:");
}
TEST_F(PradaRulesTest, TwoActionsInARule) {
  ExpectError("ACTION:\n  grab(X)\n  puton(X)\n", 3, "a rule has one action; expected 'CONTEXT:'");
  ExpectError("ACTION:\n  grab(X) puton(X)\n", 2, "expected one action literal");
}
TEST_F(PradaRulesTest, RuleWithoutAnAction) { ExpectError("# x\nACTION:\n", 2, "rule without an action"); }
TEST_F(PradaRulesTest, RuleCountMismatch) {
  ExpectError("#rules = 3\n" + OneRule("grab(X)", "--", "  1 <noise>\n"), 1, "the file declares 3 rules but holds 1");
  ExpectError("#rules = many\n", 1, "bad rule count 'many'");
}
TEST_F(PradaRulesTest, DefaultRuleProblems) {
  const std::string dflt = OneRule("default()", "--", "  0.5 <no-change>\n  0.5 <noise>\n");
  ExpectError(dflt + "\n" + dflt, 9, "a second default rule");
  ExpectError(OneRule("default()", "inhandNil()", "  1 <noise>\n"), 4, "the default rule has no context");
  ExpectError(OneRule("default()", "--", "  0.5 inhand(X)\n  0.5 <noise>\n"), 6,
              "the default rule has only <no-change> and <noise>");
  ExpectError(OneRule("default()", "--", "  0.5 <no-change>\n  0.4 <noise>\n"), 1,
              "default rule probabilities do not sum to 1");
}
TEST_F(PradaRulesTest, SecondNoiseOutcome) {
  ExpectError(OneRule("grab(X)", "--", "  0.5 <noise>\n  0.5 <noise>\n"), 7, "a second <noise> outcome");
}
TEST_F(PradaRulesTest, OutcomeWithoutChanges) {
  ExpectError(OneRule("grab(X)", "--", "  1\n"), 6, "outcome without changes (write <no-change>)");
}

// The checker of libPRADA's reader's constraints (PradaReaderProblems): the libPRADA files read
// clean; a seventh variable, an object id libPRADA cannot write and a reference described
// only by negated literals are each named with their rule.
TEST_F(PradaRulesTest, LibpradasOwnRulesMeetItsReader) {
  ASSERT_OK_AND_ASSIGN(RuleSet d, ReadRules(desktop_, DataPath("desktop/libprada_learned_rules.dat")));
  EXPECT_TRUE(PradaReaderProblems(desktop_, d).empty());
  ASSERT_OK_AND_ASSIGN(RuleSet s, ReadRules(scale_, DataPath("scale/libprada_learned_rules.dat")));
  EXPECT_TRUE(PradaReaderProblems(scale_, s).empty());
}
TEST_F(PradaRulesTest, ReaderProblemsNameTheRuleAndTheCause) {
  const std::string text = OneRule("grab(X)", "on(X Y)", "  1 inhand(X) -on(X Y)\n") + "\n" +
                           OneRule("puton(X)", "-upright(Y)", "  1 on(Y X) upright(Y)\n") + "\n" +
                           OneRule("grab(X)", "on(X Y) on(Y Z) on(Z V) on(V W) on(W U) on(U A)", "  1 <noise>\n") +
                           "\n" + OneRule("grab(X)", "on(X 100)", "  1 <noise>\n");
  ASSERT_OK_AND_ASSIGN(RuleSet rs, ParseRules(desktop_, text, "mixed.dat"));
  const auto problems = PradaReaderProblems(desktop_, rs);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0].rule, 2u);
  EXPECT_NE(problems[0].message.find("deictic reference Y occurs only in negated literals"), std::string::npos)
      << problems[0].message;
  EXPECT_EQ(problems[1].rule, 3u);
  EXPECT_NE(problems[1].message.find("variable A"), std::string::npos) << problems[1].message;
  EXPECT_EQ(problems[2].rule, 4u);
  EXPECT_NE(problems[2].message.find("object 100"), std::string::npos) << problems[2].message;
  EXPECT_NE(problems[0].message.find("puton(X) : -upright(Y)"), std::string::npos) << problems[0].message;
}

}  // namespace
}  // namespace rulelab::prada
