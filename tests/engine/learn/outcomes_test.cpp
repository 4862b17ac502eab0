#include "engine/learn/outcomes.h"

#include <gtest/gtest.h>

#include "learn_test_support.h"

namespace rulelab::learn {
namespace {

using testing::Atom;
using testing::LearnFixture;
using testing::MustParseRule;
using testing::MustParseState;

class OutcomesTest : public ::testing::Test {
 protected:
  OutcomesTest() : f_(testing::DeskVocabulary()) {}

  // grab(11) from the table 10: succeeds, or slips (no change).
  Experience Grab(bool succeeds, bool drops_upright = false) {
    const Vocabulary& v = f_.vocabulary();
    Experience e;
    e.pre = MustParseState(v, "table(10) block(11) on(11 10) upright(11)");
    e.action = Atom(v, "grab", {11});
    e.post = e.pre;
    if (succeeds) {
      e.post.SetAtom(Atom(v, "on", {11, 10}), false);
      e.post.SetAtom(Atom(v, "inhand", {11}), true);
      if (drops_upright) e.post.SetAtom(Atom(v, "upright", {11}), false);
    }
    return e;
  }

  std::vector<CoveredExperience> Covered(const Rule& r) {
    std::vector<CoveredExperience> out;
    const ContextMatcher m(r);
    for (uint32_t i = 0; i < f_.data().size(); ++i) {
      Binding b;
      if (m.Covers(f_.data().at(i).pre, f_.data().at(i).action, &b)) out.push_back({i, b});
    }
    return out;
  }

  LearnFixture f_;
};

TEST_F(OutcomesTest, ChangesAreWrittenOverTheRuleVariables) {
  f_.Add(Grab(true, true));
  const Rule r = MustParseRule(f_.vocabulary(), "grab(X)", "on(X Y) table(Y)", {"1 <noise>"});
  std::vector<Literal> change;
  const auto covered = Covered(r);
  ASSERT_EQ(covered.size(), 1u);
  ASSERT_TRUE(VariabilisedChange(r, f_.data().at(0), covered[0].binding, &change));
  EXPECT_EQ(ToString(f_.vocabulary(), change), "inhand(X) -on(X Y) -upright(X)");
  // Without the reference the table cannot be named: the change is not expressible.
  const Rule bare = MustParseRule(f_.vocabulary(), "grab(X)", "", {"1 <noise>"});
  EXPECT_FALSE(VariabilisedChange(bare, f_.data().at(0), Covered(bare)[0].binding, &change));
}

TEST_F(OutcomesTest, ProbabilitiesAreMaximumLikelihood) {
  for (int i = 0; i < 12; ++i) f_.Add(Grab(true));
  for (int i = 0; i < 2; ++i) f_.Add(Grab(false));
  const Rule r = MustParseRule(f_.vocabulary(), "grab(X)", "on(X Y)", {"1 <noise>"});
  OutcomeParameters p;
  p.min_noise = 0;
  const OutcomeModel m = LearnOutcomes(r, f_.data(), Covered(r), p);
  ASSERT_EQ(m.outcomes.size(), 2u);
  EXPECT_EQ(ToString(f_.vocabulary(), m.outcomes[0].changes), "inhand(X) -on(X Y)");
  EXPECT_NEAR(m.outcomes[0].probability, 12.0 / 14.0, 1e-12);
  EXPECT_TRUE(m.outcomes[1].changes.empty());  // the slip: no change
  EXPECT_NEAR(m.outcomes[1].probability, 2.0 / 14.0, 1e-12);
  EXPECT_EQ(m.noise, 0.0);
}

TEST_F(OutcomesTest, RareChangesAreLeftToNoiseWhenTheirLiteralsCostMore) {
  // One odd experience in 40: an outcome with three literals costs α·3 = 1.5, which its
  // explanation (log(1/40) versus log(p_min/40)) easily pays; with α = 20 it does not.
  for (int i = 0; i < 39; ++i) f_.Add(Grab(false));
  f_.Add(Grab(true, true));
  const Rule r = MustParseRule(f_.vocabulary(), "grab(X)", "on(X Y)", {"1 <noise>"});
  OutcomeParameters p;
  EXPECT_EQ(LearnOutcomes(r, f_.data(), Covered(r), p).outcomes.size(), 2u);
  p.alpha = 20;
  const OutcomeModel m = LearnOutcomes(r, f_.data(), Covered(r), p);
  ASSERT_EQ(m.outcomes.size(), 1u);
  EXPECT_TRUE(m.outcomes[0].changes.empty());
  EXPECT_NEAR(m.noise, 1.0 / 40.0, 1e-9);
}

TEST_F(OutcomesTest, CompatibleOutcomesAreMergedWhenThatPays) {
  // Kind A (upright already false): inhand(X) -on(X Y). Kind B (already in hand):
  // -on(X Y) -upright(X). Neither outcome explains the other kind, but their union does
  // (each extra literal is a no-op there): one outcome with three literals instead of four.
  const Vocabulary& v = f_.vocabulary();
  for (int i = 0; i < 5; ++i) {
    Experience a;
    a.pre = MustParseState(v, "table(10) block(11) on(11 10)");
    a.action = Atom(v, "grab", {11});
    a.post = MustParseState(v, "table(10) block(11) inhand(11)", {10});
    f_.Add(a);
    Experience b;
    b.pre = MustParseState(v, "table(10) block(11) on(11 10) upright(11) inhand(11)");
    b.action = Atom(v, "grab", {11});
    b.post = MustParseState(v, "table(10) block(11) inhand(11)", {10});
    f_.Add(b);
  }
  const Rule r = MustParseRule(v, "grab(X)", "on(X Y)", {"1 <noise>"});
  const OutcomeModel m = LearnOutcomes(r, f_.data(), Covered(r), OutcomeParameters{});
  ASSERT_EQ(m.outcomes.size(), 1u);
  EXPECT_EQ(ToString(v, m.outcomes[0].changes), "inhand(X) -on(X Y) -upright(X)");
  EXPECT_EQ(m.merges, 1);
  EXPECT_NEAR(m.outcomes[0].probability, 1.0, 1e-5);
}

TEST_F(OutcomesTest, FunctionChangesBecomeOffsetsUnderAnAbstractEquality) {
  const Vocabulary& v = f_.vocabulary();
  for (int level = 1; level <= 2; ++level) {
    Experience e;
    e.pre = MustParseState(v, "table(10) block(11) on(11 10) level(11)=" + std::to_string(level));
    e.action = Atom(v, "grab", {11});
    e.post = e.pre;
    e.post.SetValue(Atom(v, "level", {11}), level + 1);
    f_.Add(e);
  }
  const Rule fixed = MustParseRule(v, "grab(X)", "on(X Y)", {"1 <noise>"});
  EXPECT_EQ(LearnOutcomes(fixed, f_.data(), Covered(fixed), OutcomeParameters{}).outcomes.size(), 2u);
  const Rule abstract = MustParseRule(v, "grab(X)", "on(X Y) level(X)=?", {"1 <noise>"});
  const OutcomeModel m = LearnOutcomes(abstract, f_.data(), Covered(abstract), OutcomeParameters{});
  ASSERT_EQ(m.outcomes.size(), 1u);
  EXPECT_EQ(ToString(v, m.outcomes[0].changes), "level(X)+=1");
}

}  // namespace
}  // namespace rulelab::learn
