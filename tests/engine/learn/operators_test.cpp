// One unit test (at least) per search operator of Pasula et al. (2007), on libPRADA's data.
#include "engine/learn/operators.h"

#include <gtest/gtest.h>

#include "learn_test_support.h"

namespace rulelab::learn {
namespace {

using testing::CandidateTexts;
using testing::Contains;
using testing::ContextText;
using testing::DataPath;
using testing::LearnFixture;

class OperatorTest : public ::testing::Test {
 protected:
  void LoadDesktop() { f_ = LearnFixture::FromFiles(DataPath("desktop/symbols.dat"), DataPath("desktop/data.dat")); }
  void LoadScale() {
    f_ = LearnFixture::FromFiles(DataPath("scale/scaleSymbols.dat"), DataPath("scale/scaleSamples.dat"));
  }

  // The normal form of a rule written as text, as candidates print it.
  std::string Normal(const std::string& action, const std::string& context) {
    Rule r = testing::MustParseRule(f_->vocabulary(), action, context, {"1 <noise>"});
    Normalize(r);
    return ContextText(f_->vocabulary(), r);
  }

  std::vector<std::string> Propose(const std::string& op, const Hypothesis& h) {
    auto o = MakeOperator(op);
    EXPECT_TRUE(o) << op;
    std::vector<Candidate> out;
    o->Propose(f_->context(), h, out);
    for (const auto& c : out) {
      for (const auto& r : c.add) EXPECT_FALSE(r->covered.empty());
    }
    return CandidateTexts(f_->vocabulary(), out);
  }

  Hypothesis With(std::initializer_list<std::pair<const char*, const char*>> rules) {
    std::vector<EvaluationPtr> evs;
    for (const auto& [a, c] : rules) evs.push_back(f_->Evaluate(a, c));
    return Hypothesis(evs);
  }

  std::unique_ptr<LearnFixture> f_;
};

TEST_F(OperatorTest, MostSpecificRuleNamesChangedObjectsAsReferences) {
  LoadDesktop();
  // Experience 0: grab(65) lifts 65 off the table 60: 60 becomes the reference Y.
  Rule r = MostSpecificRule(f_->data(), 0, f_->parameters());
  Normalize(r);
  const std::string text = ContextText(f_->vocabulary(), r);
  for (const char* lit : {"on(X Y)", "table(Y)", "block(X)", "clear(X)", "inhandNil()", "size(X)=3", "size(Y)=4"}) {
    EXPECT_NE(text.find(lit), std::string::npos) << lit << " missing from " << text;
  }
  EXPECT_EQ(r.DeicticReferences(), std::vector<int>({1}));
  EXPECT_TRUE(ContextMatcher(r).Covers(f_->data().at(0).pre, f_->data().at(0).action, nullptr));
}

TEST_F(OperatorTest, ExplainExperiencesCoversUnexplainedExperiencesAndImproves) {
  LoadDesktop();
  auto op = MakeOperator("ExplainExperiences");
  std::vector<Candidate> out;
  const Hypothesis empty;
  op->Propose(f_->context(), empty, out);
  ASSERT_FALSE(out.empty());
  const double base = empty.Score(f_->data(), f_->score());
  for (const auto& c : out) {
    ASSERT_EQ(c.add.size(), 1u);
    EXPECT_GT(c.Apply(empty).Score(f_->data(), f_->score()), base);
  }
}

TEST_F(OperatorTest, ExplainExperiencesAlsoExplainsWhatOnlyNoiseExplained) {
  LoadDesktop();
  // The collapse of a tower (experience 12) is explained by this rule only as noise.
  const Hypothesis h = With({{"grab(X)", "-clear(X)"}});
  std::vector<Candidate> out;
  MakeOperator("ExplainExperiences")->Propose(f_->context(), h, out);
  bool explains_12 = false;
  for (const auto& c : out) {
    for (const auto& r : c.add) {
      for (size_t k = 0; k < r->covered.size(); ++k) {
        if (r->covered[k].index == 12 && !r->noise_only[k]) explains_12 = true;
      }
    }
  }
  EXPECT_TRUE(explains_12);
}

TEST_F(OperatorTest, DropContextLiterals) {
  LoadDesktop();
  const auto texts = Propose("DropContextLiterals", With({{"grab(X)", "on(X Y) clear(X)"}}));
  EXPECT_TRUE(Contains(texts, Normal("grab(X)", "on(X Y)")));
  EXPECT_TRUE(Contains(texts, Normal("grab(X)", "clear(X)")));
  EXPECT_EQ(texts.size(), 2u);
}

TEST_F(OperatorTest, DropReferences) {
  LoadDesktop();
  const auto texts = Propose("DropReferences", With({{"grab(X)", "on(X Y) clear(X) table(Y)"}}));
  EXPECT_EQ(texts, std::vector<std::string>({Normal("grab(X)", "clear(X)")}));
}

TEST_F(OperatorTest, DropRules) {
  LoadDesktop();
  const auto texts = Propose("DropRules", With({{"grab(X)", "clear(X)"}, {"puton(X)", "inhand(Y)"}}));
  EXPECT_EQ(texts, std::vector<std::string>({"drop 0", "drop 1"}));
}

TEST_F(OperatorTest, SplitOnLiterals) {
  LoadDesktop();
  const auto texts = Propose("SplitOnLiterals", With({{"grab(X)", ""}}));
  EXPECT_TRUE(Contains(texts, Normal("grab(X)", "clear(X)") + " | " + Normal("grab(X)", "-clear(X)")));
  // Literals that hold in every covered experience do not split anything.
  EXPECT_FALSE(Contains(texts, Normal("grab(X)", "block(X)") + " | " + Normal("grab(X)", "-block(X)")));
}

TEST_F(OperatorTest, AddLiterals) {
  LoadDesktop();
  const auto texts = Propose("AddLiterals", With({{"grab(X)", ""}}));
  EXPECT_TRUE(Contains(texts, Normal("grab(X)", "clear(X)")));
  EXPECT_TRUE(Contains(texts, Normal("grab(X)", "-clear(X)")));
  EXPECT_FALSE(Contains(texts, Normal("grab(X)", "block(X)")));  // changes nothing
}

TEST_F(OperatorTest, AddReferencesWithPositiveAndNegatedLiterals) {
  LoadDesktop();
  const auto texts = Propose("AddReferences", With({{"grab(X)", ""}, {"puton(X)", ""}}));
  EXPECT_TRUE(Contains(texts, Normal("grab(X)", "on(X Y)")));
  // "The one object that is not upright" is the held block in every puton experience but two.
  EXPECT_TRUE(Contains(texts, Normal("puton(X)", "-upright(Y)")));
}

TEST_F(OperatorTest, AddReferencesUnderPradaUsesPositiveLiteralsOnly) {
  LoadDesktop();
  f_->parameters().language = RuleLanguage::kPrada;
  const auto texts = Propose("AddReferences", With({{"grab(X)", ""}, {"puton(X)", ""}}));
  EXPECT_TRUE(Contains(texts, Normal("grab(X)", "on(X Y)")));
  EXPECT_FALSE(Contains(texts, Normal("puton(X)", "-upright(Y)")));
  for (const auto& t : texts) EXPECT_EQ(t.find("-"), std::string::npos) << t;
}

TEST_F(OperatorTest, DropsUnderPradaKeepEveryReferencePositive) {
  LoadDesktop();
  // Dropping inhand(Y) would leave Y described by -upright(Y) alone.
  const Hypothesis h = With({{"puton(X)", "inhand(Y) -upright(Y)"}});
  EXPECT_TRUE(Contains(Propose("DropContextLiterals", h), Normal("puton(X)", "-upright(Y)")));
  f_->parameters().language = RuleLanguage::kPrada;
  const auto texts = Propose("DropContextLiterals", h);
  EXPECT_FALSE(Contains(texts, Normal("puton(X)", "-upright(Y)")));
  EXPECT_TRUE(Contains(texts, Normal("puton(X)", "inhand(Y)")));
}

TEST_F(OperatorTest, AddReferencesStopsAtPradasSixVariables) {
  LoadDesktop();
  // X Y Z V W U are taken: under prada there is no seventh variable to add.
  const Hypothesis h = With({{"grab(X)", "on(X Y) on(Y Z) on(Z V) on(V W) table(U)"}});
  f_->parameters().language = RuleLanguage::kPrada;
  EXPECT_TRUE(Propose("AddReferences", h).empty());
  EXPECT_TRUE(Propose("AddNarrowedReferences", h).empty());
}

TEST_F(OperatorTest, AddNarrowedReferencesSinglesOutWhatOneLiteralCannot) {
  LoadDesktop();
  // In two puton experiences a knocked-over block becomes upright again. Under prada no one
  // positive literal names that block (there are many blocks), but block(Z) -upright(Z) names
  // the held one everywhere else and leaves those two out.
  f_->parameters().language = RuleLanguage::kPrada;
  const Hypothesis h = With({{"puton(X)", "inhand(Y)"}});
  const auto single = Propose("AddReferences", h);
  EXPECT_FALSE(Contains(single, Normal("puton(X)", "inhand(Y) block(Z) -upright(Z)")));
  const auto texts = Propose("AddNarrowedReferences", h);
  EXPECT_TRUE(Contains(texts, Normal("puton(X)", "inhand(Y) block(Z) -upright(Z)")));
  for (const auto& t : texts) {
    Rule r = testing::MustParseRule(f_->vocabulary(), t.substr(0, t.find(" : ")), t.substr(t.find(" : ") + 3), {"1 <noise>"});
    EXPECT_TRUE(InLanguage(r, RuleLanguage::kPrada)) << t;
  }
  // A rule whose every experience an outcome explains gets no narrowed references.
  const Hypothesis explained = With({{"puton(X)", "inhand(Y) block(Z) -upright(Z)"}});
  for (bool noise : explained.rules()[0]->noise_only) ASSERT_FALSE(noise);
  EXPECT_TRUE(Propose("AddNarrowedReferences", explained).empty());
}

TEST_F(OperatorTest, DropAndSplitOnLiteralsGeneralisesOverUncoveredExperiencesAndSplits) {
  LoadDesktop();
  // grab(X) : on(X Y) -clear(X) leaves the grabs of clear blocks to the default rule; without
  // -clear(X), split on clear(X), the rule covers them apart from the others.
  const Hypothesis h = With({{"grab(X)", "on(X Y) -clear(X)"}});
  EXPECT_TRUE(Contains(Propose("DropAndSplitOnLiterals", h),
                       Normal("grab(X)", "on(X Y) clear(X)") + " | " + Normal("grab(X)", "on(X Y) -clear(X)")));
  bool reaches = false;
  const auto uncovered = h.Uncovered(f_->data());
  auto op = MakeOperator("DropAndSplitOnLiterals");
  std::vector<Candidate> out;
  op->Propose(f_->context(), h, out);
  ASSERT_FALSE(out.empty());
  for (const Candidate& c : out) {
    ASSERT_EQ(c.add.size(), 2u);  // a split: two rules, with one literal and with its negation
    EXPECT_EQ(c.add[0]->rule.context.size(), c.add[1]->rule.context.size());
    for (const auto& r : c.add) {
      for (uint32_t i : uncovered) reaches = reaches || r->coverage.Test(i);
    }
  }
  EXPECT_TRUE(reaches);
  // With nothing left to the default rule there is nothing to reach.
  EXPECT_TRUE(Propose("DropAndSplitOnLiterals", With({{"grab(X)", ""}, {"puton(X)", ""}})).empty());
}

TEST_F(OperatorTest, GeneralizeEquality) {
  LoadDesktop();
  const auto texts = Propose("GeneralizeEquality", With({{"grab(X)", "size(X)=3"}}));
  EXPECT_TRUE(Contains(texts, Normal("grab(X)", "size(X)<=3")));
  EXPECT_TRUE(Contains(texts, Normal("grab(X)", "size(X)>=3")));
}

TEST_F(OperatorTest, SplitOnEqualities) {
  LoadScale();
  const auto texts = Propose("SplitOnEqualities", With({{"puton(X)", "inhand(Y)"}}));
  EXPECT_TRUE(Contains(texts, Normal("puton(X)", "inhand(Y) size(Y)=1") + " | " + Normal("puton(X)", "inhand(Y) size(Y)=2")));
}

TEST_F(OperatorTest, SplitOnInequalities) {
  LoadScale();
  const auto texts = Propose("SplitOnInequalities", With({{"puton(X)", "inhand(Y)"}}));
  EXPECT_TRUE(Contains(texts, Normal("puton(X)", "inhand(Y) size(Y)<=1") + " | " + Normal("puton(X)", "inhand(Y) size(Y)>1")));
}

TEST_F(OperatorTest, ChangeRange) {
  LoadScale();
  const auto texts = Propose("ChangeRange", With({{"puton(X)", "inhand(Y) size(Y)<=1"}}));
  EXPECT_TRUE(Contains(texts, Normal("puton(X)", "inhand(Y) size(Y)<=2")));
}

TEST_F(OperatorTest, MakeInterval) {
  LoadScale();
  // Held blocks have size 1 or 2: a lower bound of 2 under the upper bound 4 splits them.
  const auto texts = Propose("MakeInterval", With({{"puton(X)", "inhand(Y) size(Y)<=4"}}));
  EXPECT_TRUE(Contains(texts, Normal("puton(X)", "inhand(Y) size(Y)<=4 size(Y)>=2")));
  // A bound that every covered experience meets changes nothing and is not proposed.
  EXPECT_FALSE(Contains(texts, Normal("puton(X)", "inhand(Y) size(Y)<=4 size(Y)>=1")));
}

TEST_F(OperatorTest, AbstractEquality) {
  LoadScale();
  const auto texts = Propose("AbstractEquality", With({{"puton(X)", "inhand(Y) aboveScalePart2(X Z) scaleBalance(Z)=3"}}));
  EXPECT_TRUE(Contains(texts, Normal("puton(X)", "inhand(Y) aboveScalePart2(X Z) scaleBalance(Z)=?")));
}

TEST_F(OperatorTest, AddAbstractEqualityLetsOutcomesChangeByOffsets) {
  LoadScale();
  auto op = MakeOperator("AddAbstractEquality");
  std::vector<Candidate> out;
  op->Propose(f_->context(), With({{"puton(X)", "inhand(Y) aboveScalePart2(X Z) size(Y)<=1"}}), out);
  const std::string want = Normal("puton(X)", "inhand(Y) aboveScalePart2(X Z) size(Y)<=1 scaleBalance(Z)=?");
  bool found = false;
  for (const auto& c : out) {
    if (c.add.size() != 1 || ContextText(f_->vocabulary(), c.add[0]->rule) != want) continue;
    found = true;
    // The learned outcome says how the balance moves, not where it ends up.
    bool increment = false;
    for (const auto& o : c.add[0]->rule.outcomes) {
      for (const auto& l : o.changes) increment = increment || l.relation == Relation::kIncrement;
    }
    EXPECT_TRUE(increment);
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace rulelab::learn
