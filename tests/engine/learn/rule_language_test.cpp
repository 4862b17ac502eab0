// The two rule languages (rule_language.h): what each admits, and that learning under prada
// writes only rules libPRADA's reader takes, while the extended language's rules are flagged.
#include "engine/learn/rule_language.h"

#include <gtest/gtest.h>

#include "engine/learn/learner.h"
#include "learn_test_support.h"

namespace rulelab::learn {
namespace {

using testing::DataPath;
using testing::MustParseRule;

class RuleLanguageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto v = prada::ReadSymbols(DataPath("desktop/symbols.dat"));
    ASSERT_TRUE(v.ok());
    v_ = std::move(v).value();
    auto f = prada::ReadExperiences(v_, DataPath("desktop/data.dat"));
    ASSERT_TRUE(f.ok());
    data_ = f.value().experiences;
  }
  Rule R(const std::string& action, const std::string& context) { return MustParseRule(v_, action, context, {"1 <noise>"}); }

  Vocabulary v_;
  std::vector<Experience> data_;
};

TEST_F(RuleLanguageTest, PradaRefusesReferencesDescribedOnlyByNegatedLiterals) {
  const Rule negated_only = R("puton(X)", "-upright(Y)");
  EXPECT_EQ(negated_only.NegatedOnlyReferences(), std::vector<int>({1}));
  EXPECT_TRUE(InLanguage(negated_only, RuleLanguage::kExtended));
  EXPECT_FALSE(InLanguage(negated_only, RuleLanguage::kPrada));
  // A reference with a positive literal may have negated ones too.
  const Rule described = R("puton(X)", "inhand(Y) block(Z) -upright(Z) -inhand(Z)");
  EXPECT_TRUE(described.NegatedOnlyReferences().empty());
  EXPECT_TRUE(InLanguage(described, RuleLanguage::kPrada));
  // A function comparison describes a reference as far as libPRADA's reader is concerned.
  EXPECT_TRUE(InLanguage(R("grab(X)", "size(Y)=3 -on(X Y)"), RuleLanguage::kPrada));
  // Negated literals over action arguments are no references at all.
  EXPECT_TRUE(InLanguage(R("grab(X)", "-clear(X)"), RuleLanguage::kPrada));
}

TEST_F(RuleLanguageTest, PradaHasSixVariables) {
  EXPECT_EQ(MaxVariables(RuleLanguage::kPrada), 6);
  EXPECT_EQ(MaxVariables(RuleLanguage::kExtended), kMaxVariables);
  const Rule six = R("grab(X)", "on(X Y) on(Y Z) on(Z V) on(V W) table(U)");
  EXPECT_TRUE(InLanguage(six, RuleLanguage::kPrada));
  Rule seven = six;
  Literal l = seven.context.back();
  l.args[0] = Term::Var(6);  // table(A): a seventh variable
  seven.context.push_back(l);
  EXPECT_FALSE(InLanguage(seven, RuleLanguage::kPrada));
  EXPECT_TRUE(InLanguage(seven, RuleLanguage::kExtended));
}

TEST_F(RuleLanguageTest, NamesParse) {
  EXPECT_EQ(ParseRuleLanguage("prada"), RuleLanguage::kPrada);
  EXPECT_EQ(ParseRuleLanguage("extended"), RuleLanguage::kExtended);
  EXPECT_FALSE(ParseRuleLanguage("PRADA").has_value());
  EXPECT_STREQ(RuleLanguageName(RuleLanguage::kPrada), "prada");
}

Result<RuleSet> LearnDesktop(const Vocabulary& v, const std::vector<Experience>& data, RuleLanguage language,
                             uint64_t seed, double* score) {
  LearnerParameters p;
  p.operators.language = language;
  p.seed = seed;
  Learner learner(v, p);
  RULELAB_RETURN_IF_ERROR(learner.Fit(data));
  *score = learner.score();
  return learner.rules();
}

TEST_F(RuleLanguageTest, EveryRuleLearnedUnderPradaIsOneLibpradaReads) {
  for (uint64_t seed : {1, 2, 3}) {
    double score = 0;
    ASSERT_OK_AND_ASSIGN(RuleSet rules, LearnDesktop(v_, data_, RuleLanguage::kPrada, seed, &score));
    for (const Rule& r : rules.rules) EXPECT_TRUE(InLanguage(r, RuleLanguage::kPrada)) << FormatRule(v_, r);
    EXPECT_TRUE(prada::PradaReaderProblems(v_, rules).empty()) << prada::PradaReaderProblems(v_, rules)[0].message;
    // And it still beats libPRADA's best seed (data/libprada/README.md: -59.680741).
    EXPECT_GT(score, -59.680741) << seed;
    // The file reads back as the same rules.
    ASSERT_OK_AND_ASSIGN(RuleSet again, prada::ParseRules(v_, prada::WriteRules(v_, rules), "written"));
    EXPECT_EQ(again.rules.size(), rules.rules.size());
  }
}

TEST_F(RuleLanguageTest, ExtendedRulesThatLibpradaCannotReadAreNamed) {
  double score = 0;
  ASSERT_OK_AND_ASSIGN(RuleSet rules, LearnDesktop(v_, data_, RuleLanguage::kExtended, 1, &score));
  const auto problems = prada::PradaReaderProblems(v_, rules);
  ASSERT_FALSE(problems.empty());  // its puton rules name "the one object that is not upright"
  for (const auto& p : problems) {
    ASSERT_GE(p.rule, 1u);
    ASSERT_LE(p.rule, rules.rules.size());
    EXPECT_FALSE(rules.rules[p.rule - 1].NegatedOnlyReferences().empty());
    EXPECT_NE(p.message.find("rule #" + std::to_string(p.rule)), std::string::npos) << p.message;
    EXPECT_NE(p.message.find("negated"), std::string::npos) << p.message;
  }
}

}  // namespace
}  // namespace rulelab::learn
