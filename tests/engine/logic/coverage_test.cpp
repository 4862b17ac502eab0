// Tests for engine/logic/coverage.h: when a rule covers a state-action pair (action
// unification, unique deictic references, negation, function comparisons) and when an
// outcome explains an experience.
#include "engine/logic/coverage.h"

#include <gtest/gtest.h>

#include "engine/logic/score.h"
#include "test_support.h"

namespace rulelab {
namespace {

using testing::Atom;
using testing::MustParseRule;
using testing::MustParseState;

class CoverageTest : public ::testing::Test {
 protected:
  Vocabulary v_ = testing::DeskVocabulary();

  Facts Pre(const std::string& line, std::initializer_list<ObjectId> extra = {}) {
    auto f = Facts::Derive(v_, MustParseState(v_, line, extra));
    EXPECT_TRUE(f.ok()) << f.error().message();
    return f.ok() ? std::move(f).value() : Facts{};
  }
  // A rule with a context and a single noise outcome: for coverage only.
  Rule Context(const std::string& action, const std::string& context) {
    return MustParseRule(v_, action, context, {"1 <noise>"});
  }
  bool Covers(const Rule& r, const Facts& pre, const GroundAtom& action, Binding* b = nullptr) {
    return ContextMatcher(r).Covers(pre, action, b);
  }
  GroundAtom Grab(ObjectId o) const { return Atom(v_, "grab", {o}); }
  // The object a variable is bound to.
  static ObjectId Bound(const Facts& f, const Binding& b, int var) {
    return b.object[static_cast<size_t>(var)] < 0 ? -1 : f.object(b.object[static_cast<size_t>(var)]);
  }
};

TEST_F(CoverageTest, ActionUnification) {
  const Facts pre = Pre("block(11) block(12) table(10)");
  const Rule grab = Context("grab(X)", "");
  Binding b;
  EXPECT_TRUE(Covers(grab, pre, Grab(11), &b));
  EXPECT_EQ(Bound(pre, b, 0), 11);
  EXPECT_FALSE(Covers(grab, pre, Atom(v_, "puton", {11})));  // other action symbol
  EXPECT_FALSE(Covers(grab, pre, Grab(99)));                  // not an object of the state
  // Repeated variables must see equal objects.
  const Rule same = Context("move(X X)", "");
  EXPECT_TRUE(Covers(same, pre, Atom(v_, "move", {11, 11})));
  EXPECT_FALSE(Covers(same, pre, Atom(v_, "move", {11, 12})));
  const Rule two = Context("move(X Y)", "");
  EXPECT_TRUE(Covers(two, pre, Atom(v_, "move", {11, 12}), &b));
  EXPECT_EQ(Bound(pre, b, 1), 12);
  EXPECT_TRUE(Covers(two, pre, Atom(v_, "move", {11, 11})));
  // Constants in the action and the context.
  const Rule constant = Context("grab(11)", "");
  EXPECT_TRUE(Covers(constant, pre, Grab(11)));
  EXPECT_FALSE(Covers(constant, pre, Grab(12)));
  const Rule on_table = Context("grab(X)", "on(X 10)");
  EXPECT_TRUE(Covers(on_table, Pre("table(10) block(11) on(11 10)"), Grab(11)));
  EXPECT_FALSE(Covers(on_table, Pre("table(10) block(11) block(12) on(11 12)"), Grab(11)));
}

TEST_F(CoverageTest, DeicticReferenceMustBeUnique) {
  const Rule r = Context("grab(X)", "on(X Y)");
  ContextMatcher m(r);
  // Unique: Y = 12.
  const Facts unique = Pre("block(11) block(12) on(11 12)");
  Binding b;
  EXPECT_TRUE(m.Covers(unique, Grab(11), &b));
  EXPECT_EQ(Bound(unique, b, 1), 12);
  EXPECT_EQ(m.CountDeicticBindings(unique, Grab(11), 10), 1);
  // Two candidates: not covered.
  const Facts two = Pre("block(11) block(12) block(13) on(11 12) on(11 13)");
  EXPECT_FALSE(m.Covers(two, Grab(11), &b));
  EXPECT_EQ(m.CountDeicticBindings(two, Grab(11), 10), 2);
  // None: not covered.
  const Facts none = Pre("block(11) block(12)");
  EXPECT_FALSE(m.Covers(none, Grab(11), &b));
  EXPECT_EQ(m.CountDeicticBindings(none, Grab(11), 10), 0);
  // The action does not unify.
  EXPECT_EQ(m.CountDeicticBindings(none, Atom(v_, "puton", {11}), 10), -1);
}

TEST_F(CoverageTest, NegatedLiterals) {
  const Rule not_clear = Context("grab(X)", "-clear(X)");
  EXPECT_TRUE(Covers(not_clear, Pre("block(11) block(12) on(12 11)"), Grab(11)));
  EXPECT_FALSE(Covers(not_clear, Pre("block(11) block(12) on(12 11)"), Grab(12)));
  // A negated literal over a reference filters its bindings: on(X Y) has two bindings, and
  // -table(Y) leaves one.
  const Rule off_table = Context("grab(X)", "on(X Y) -table(Y)");
  Binding b;
  const Facts pre = Pre("table(10) block(11) block(12) on(11 10) on(11 12)");
  EXPECT_TRUE(Covers(off_table, pre, Grab(11), &b));
  EXPECT_EQ(Bound(pre, b, 1), 12);
  // A reference that only a negated literal mentions has as many bindings as objects that
  // fail it: here two, so the rule does not cover.
  const Rule only_negated = Context("grab(X)", "-on(Y X)");
  EXPECT_FALSE(Covers(only_negated, Pre("block(11) block(12) block(13)"), Grab(11)));
  EXPECT_TRUE(Covers(only_negated, Pre("block(11) block(12)"), Grab(11)));
}

TEST_F(CoverageTest, DeicticReferenceNeverBindsAnActionArgument) {
  // block(Y) matches 11 and 12, but 11 is the action's argument: Y = 12 uniquely.
  const Rule r = Context("grab(X)", "block(Y)");
  const Facts pre = Pre("block(11) block(12) table(10)");
  Binding b;
  EXPECT_TRUE(Covers(r, pre, Grab(11), &b));
  EXPECT_EQ(Bound(pre, b, 1), 12);
  // Likewise for the second argument of a two-argument action.
  const Rule r2 = Context("move(X Y)", "block(Z)");
  EXPECT_FALSE(Covers(r2, Pre("block(11) block(12)"), Atom(v_, "move", {11, 12})));
  EXPECT_TRUE(Covers(r2, Pre("block(11) block(12) block(13)"), Atom(v_, "move", {11, 12})));
  // A reference bound through the action argument only: on(X Y) with on(11 11).
  EXPECT_FALSE(Covers(Context("grab(X)", "on(X Y)"), Pre("on(11 11)"), Grab(11)));
}

TEST_F(CoverageTest, TwoReferencesMayBindTheSameObject) {
  const Rule r = Context("grab(X)", "on(X Y) on(X Z)");
  const Facts pre = Pre("block(11) block(12) on(11 12)");
  Binding b;
  EXPECT_TRUE(Covers(r, pre, Grab(11), &b));
  EXPECT_EQ(Bound(pre, b, 1), 12);
  EXPECT_EQ(Bound(pre, b, 2), 12);
}

TEST_F(CoverageTest, FunctionComparisons) {
  const Facts pre = Pre("block(11) block(12) size(11)=3");
  struct Case {
    const char* context;
    bool covers;
  };
  const Case cases[] = {
      {"size(X)=3", true},   {"size(X)=2", false},  {"size(X)<4", true},   {"size(X)<3", false},
      {"size(X)<=3", true},  {"size(X)<=2", false}, {"size(X)>2", true},   {"size(X)>3", false},
      {"size(X)>=3", true},  {"size(X)>=4", false}, {"size(X)=?", true},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(Covers(Context("grab(X)", c.context), pre, Grab(11)), c.covers) << c.context;
    // size(12) is undefined: every comparison, =? included, is false.
    EXPECT_FALSE(Covers(Context("grab(X)", c.context), pre, Grab(12))) << c.context;
  }
  // ComparisonHolds directly, with a binding.
  Binding b;
  b.object[0] = static_cast<int16_t>(pre.IndexOf(11));
  Literal l = Context("grab(X)", "size(X)>=2.5").context[0];
  EXPECT_TRUE(ComparisonHolds(pre, l, b));
  l.value = 3.5;
  EXPECT_FALSE(ComparisonHolds(pre, l, b));
  Binding unbound;
  EXPECT_FALSE(ComparisonHolds(pre, l, unbound));
}

TEST_F(CoverageTest, ComparisonsOnlyFilterTheUniqueBinding) {
  // block(Y) has two bindings (12, 13); size(Y)=3 would pick 12, but references must be
  // bound uniquely by predicate literals: not covered.
  const Rule r = Context("grab(X)", "block(Y) size(Y)=3");
  EXPECT_FALSE(Covers(r, Pre("block(11) block(12) block(13) size(12)=3 size(13)=2"), Grab(11)));
  // With one candidate, the comparison decides.
  EXPECT_TRUE(Covers(r, Pre("block(11) block(12) size(12)=3"), Grab(11)));
  EXPECT_FALSE(Covers(r, Pre("block(11) block(12) size(12)=2"), Grab(11)));
}

TEST_F(CoverageTest, DerivedLiteralsInContexts) {
  const Rule r = Context("grab(X)", "on(X Y) clear(X) inhandNil() height(X)=1");
  EXPECT_TRUE(Covers(r, Pre("table(10) block(11) block(12) on(11 12) on(12 10)"), Grab(11)));
  EXPECT_FALSE(Covers(r, Pre("table(10) block(11) block(12) on(11 12) on(12 10) inhand(13)"), Grab(11)));
  EXPECT_FALSE(Covers(r, Pre("table(10) block(11) block(12) on(11 12) on(12 10) on(13 11)"), Grab(11)));
}

// Explanation: an experience from two state lines and an action.
class ExplainsTest : public CoverageTest {
 protected:
  PreparedExperience Experience(const std::string& pre, const std::string& action, const std::string& post) {
    rulelab::Experience e;
    e.pre = MustParseState(v_, pre);
    e.post = MustParseState(v_, post);
    auto a = prada::ParseAction(v_, action, "action.test:1");
    EXPECT_TRUE(a.ok()) << a.error().message();
    if (a.ok()) e.action = a.value();
    auto p = Prepare(v_, e);
    EXPECT_TRUE(p.ok()) << p.error().message();
    return p.ok() ? std::move(p).value() : PreparedExperience{};
  }
  // Whether the rule's outcome `k` explains e under the rule's unique binding.
  bool Explained(const Rule& r, size_t k, const PreparedExperience& e) {
    Binding b;
    EXPECT_TRUE(ContextMatcher(r).Covers(e.pre, e.action, &b)) << "the rule must cover the experience";
    return Explains(r.outcomes[k], b, e.pre, e.post, e.num_changes);
  }
  Rule WithOutcome(const std::string& action, const std::string& context, const std::string& outcome) {
    return MustParseRule(v_, action, context, {"1 " + outcome, "0 <noise>"});
  }
};

TEST_F(ExplainsTest, AddAndDelete) {
  const PreparedExperience e =
      Experience("table(10) block(11) on(11 10) upright(11)", "grab(11)", "table(10) block(11) inhand(11)");
  EXPECT_EQ(e.num_changes, 3u);
  EXPECT_TRUE(Explained(WithOutcome("grab(X)", "on(X Y)", "inhand(X) -on(X Y) -upright(X)"), 0, e));
  // An outcome that misses a change does not explain.
  EXPECT_FALSE(Explained(WithOutcome("grab(X)", "on(X Y)", "inhand(X) -on(X Y)"), 0, e));
  // Nor one that claims a change that did not happen.
  EXPECT_FALSE(Explained(WithOutcome("grab(X)", "on(X Y)", "inhand(X) -on(X Y) -upright(X) -table(Y)"), 0, e));
  EXPECT_FALSE(Explained(WithOutcome("grab(X)", "on(X Y)", "inhand(X) on(X Y) -upright(X)"), 0, e));
  // <no-change> explains only an unchanged experience.
  const Rule no_change = MustParseRule(v_, "grab(X)", "on(X Y)", {"1 <no-change>", "0 <noise>"});
  EXPECT_FALSE(Explained(no_change, 0, e));
  const PreparedExperience same = Experience("block(11) on(11 10)", "grab(11)", "block(11) on(11 10)");
  EXPECT_EQ(same.num_changes, 0u);
  EXPECT_TRUE(Explained(no_change, 0, same));
}

TEST_F(ExplainsTest, NoOpLiteralsAreAllowed) {
  const PreparedExperience e =
      Experience("table(10) block(11) on(11 10)", "grab(11)", "table(10) block(11) inhand(11)");
  // block(X) is already true and -upright(X) already false: both change nothing.
  EXPECT_TRUE(Explained(WithOutcome("grab(X)", "on(X Y)", "block(X) inhand(X) -on(X Y) -upright(X)"), 0, e));
}

TEST_F(ExplainsTest, SetValue) {
  const PreparedExperience e = Experience("block(11) size(11)=3", "grab(11)", "block(11) size(11)=4");
  EXPECT_TRUE(Explained(WithOutcome("grab(X)", "", "size(X)=4"), 0, e));
  EXPECT_FALSE(Explained(WithOutcome("grab(X)", "", "size(X)=5"), 0, e));
  // Setting a value it already has changes nothing.
  const PreparedExperience unchanged_size =
      Experience("block(11) size(11)=4 on(11 10)", "grab(11)", "block(11) size(11)=4 inhand(11)");
  EXPECT_TRUE(Explained(WithOutcome("grab(X)", "on(X Y)", "inhand(X) size(X)=4 -on(X Y)"), 0, unchanged_size));
  // Setting an undefined value defines it.
  const PreparedExperience defined = Experience("block(11)", "grab(11)", "block(11) size(11)=2");
  EXPECT_EQ(defined.num_changes, 1u);
  EXPECT_TRUE(Explained(WithOutcome("grab(X)", "", "size(X)=2"), 0, defined));
}

TEST_F(ExplainsTest, IncrementClampsIntegerSetsAndIgnoresUndefinedValues) {
  // size is `integers`: no clamping.
  EXPECT_TRUE(Explained(WithOutcome("grab(X)", "", "size(X)+=2"), 0,
                        Experience("block(11) size(11)=3", "grab(11)", "block(11) size(11)=5")));
  // level is `integer_set [1,2,3]`: 2 + 1 = 3, and 3 + 1 is clamped to 3 (no change).
  EXPECT_TRUE(Explained(WithOutcome("grab(X)", "", "level(X)+=1"), 0,
                        Experience("block(11) level(11)=2", "grab(11)", "block(11) level(11)=3")));
  EXPECT_TRUE(Explained(WithOutcome("grab(X)", "", "level(X)+=1"), 0,
                        Experience("block(11) level(11)=3", "grab(11)", "block(11) level(11)=3")));
  EXPECT_TRUE(Explained(WithOutcome("grab(X)", "", "level(X)+=-5"), 0,
                        Experience("block(11) level(11)=3", "grab(11)", "block(11) level(11)=1")));
  EXPECT_FALSE(Explained(WithOutcome("grab(X)", "", "level(X)+=1"), 0,
                         Experience("block(11) level(11)=2", "grab(11)", "block(11) level(11)=2")));
  // An offset on an undefined value does nothing: it explains an unchanged value...
  EXPECT_TRUE(Explained(WithOutcome("grab(X)", "on(X Y)", "inhand(X) size(X)+=1 -on(X Y)"), 0,
                        Experience("block(11) on(11 10)", "grab(11)", "block(11) inhand(11)")));
  // ...and not a value that appeared.
  EXPECT_FALSE(Explained(WithOutcome("grab(X)", "", "size(X)+=1"), 0,
                         Experience("block(11)", "grab(11)", "block(11) size(11)=1")));
}

TEST_F(ExplainsTest, TwoLiteralsNamingTheSameAtomCountOnce) {
  // Y and Z both bind 12, so -on(X Y) and -on(X Z) both delete on(11 12): one change.
  const Rule r = WithOutcome("grab(X)", "on(X Y) on(X Z)", "inhand(X) -on(X Y) -on(X Z)");
  const PreparedExperience e = Experience("block(11) block(12) on(11 12)", "grab(11)", "block(11) block(12) inhand(11)");
  EXPECT_EQ(e.num_changes, 2u);
  EXPECT_TRUE(Explained(r, 0, e));
}

TEST_F(ExplainsTest, AnOutcomeOverAnObjectOutsideTheStateExplainsNothing) {
  const PreparedExperience e = Experience("block(11) on(11 10)", "grab(11)", "block(11) inhand(11)");
  EXPECT_FALSE(Explained(WithOutcome("grab(X)", "on(X Y)", "inhand(X) -on(X Y) -on(X 99)"), 0, e));
}

}  // namespace
}  // namespace rulelab
