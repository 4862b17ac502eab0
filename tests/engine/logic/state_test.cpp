// Tests for engine/logic/state.h: canonical form, equality and hashing, mutation, the
// primitive difference of two states, and experiences.
#include "engine/logic/state.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace rulelab {
namespace {

using testing::Atom;
using testing::DeskVocabulary;

class StateTest : public ::testing::Test {
 protected:
  Vocabulary v_ = DeskVocabulary();
  GroundAtom On(ObjectId a, ObjectId b) const { return Atom(v_, "on", {a, b}); }
  GroundAtom Block(ObjectId a) const { return Atom(v_, "block", {a}); }
  GroundAtom Size(ObjectId a) const { return Atom(v_, "size", {a}); }
};

TEST_F(StateTest, ConstructorSortsAndRemovesDuplicates) {
  const State s({30, 12, 30}, {On(12, 11), Block(12), On(12, 11), Block(11)},
                {{Size(12), 3}, {Size(11), 2}});
  // Objects: the listed ones plus every argument, sorted and unique.
  EXPECT_EQ(s.objects(), (std::vector<ObjectId>{11, 12, 30}));
  ASSERT_EQ(s.atoms().size(), 3u);
  EXPECT_TRUE(std::is_sorted(s.atoms().begin(), s.atoms().end()));
  EXPECT_EQ(std::adjacent_find(s.atoms().begin(), s.atoms().end()), s.atoms().end());
  ASSERT_EQ(s.values().size(), 2u);
  EXPECT_EQ(s.values()[0].atom, Size(11));
  EXPECT_EQ(s.values()[1].atom, Size(12));
}

TEST_F(StateTest, LastValueWinsForARepeatedFunctionAtom) {
  const State s({}, {}, {{Size(12), 3}, {Size(11), 1}, {Size(12), 4}});
  ASSERT_NE(s.Value(Size(12)), nullptr);
  EXPECT_EQ(*s.Value(Size(12)), 4);
  EXPECT_EQ(*s.Value(Size(11)), 1);
  EXPECT_EQ(s.values().size(), 2u);
}

TEST_F(StateTest, EqualityAndHashDoNotDependOnInputOrder) {
  const State a({}, {On(12, 11), Block(12), Block(11)}, {{Size(11), 2}, {Size(12), 3}});
  const State b({12, 11}, {Block(11), On(12, 11), Block(12), Block(11)}, {{Size(12), 3}, {Size(11), 2}});
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.Hash(), b.Hash());
  EXPECT_EQ(ToString(v_, a), ToString(v_, b));
}

TEST_F(StateTest, HashDiffersForDifferentStates) {
  const State base({}, {On(12, 11), Block(12)}, {{Size(12), 3}});
  const State other_atom({}, {On(11, 12), Block(12)}, {{Size(12), 3}});
  const State other_value({}, {On(12, 11), Block(12)}, {{Size(12), 4}});
  const State other_objects({13}, {On(12, 11), Block(12)}, {{Size(12), 3}});
  const State no_value({}, {On(12, 11), Block(12)}, {});
  for (const State* s : {&other_atom, &other_value, &other_objects, &no_value}) {
    EXPECT_NE(base, *s);
    EXPECT_NE(base.Hash(), s->Hash());
  }
  // A value of 0 and of -0 are the same value.
  EXPECT_EQ(State({}, {}, {{Size(12), 0.0}}).Hash(), State({}, {}, {{Size(12), -0.0}}).Hash());
}

TEST_F(StateTest, SetAtomAddsAndRemoves) {
  State s;
  s.SetAtom(On(12, 11), true);
  EXPECT_TRUE(s.Holds(On(12, 11)));
  EXPECT_FALSE(s.Holds(On(11, 12)));
  EXPECT_EQ(s.objects(), (std::vector<ObjectId>{11, 12}));
  s.SetAtom(On(12, 11), true);  // idempotent
  EXPECT_EQ(s.atoms().size(), 1u);
  s.SetAtom(Block(10), true);
  EXPECT_TRUE(std::is_sorted(s.atoms().begin(), s.atoms().end()));
  s.SetAtom(On(12, 11), false);
  EXPECT_FALSE(s.Holds(On(12, 11)));
  s.SetAtom(On(12, 11), false);  // removing an absent atom is a no-op
  EXPECT_EQ(s.atoms().size(), 1u);
  // Objects stay: the state still ranges over them.
  EXPECT_TRUE(s.HasObject(12));
  EXPECT_EQ(s, State({11, 12}, {Block(10)}, {}));
}

TEST_F(StateTest, SetValueAndEraseValue) {
  State s;
  EXPECT_EQ(s.Value(Size(12)), nullptr);
  s.SetValue(Size(12), 3);
  ASSERT_NE(s.Value(Size(12)), nullptr);
  EXPECT_EQ(*s.Value(Size(12)), 3);
  EXPECT_TRUE(s.HasObject(12));
  s.SetValue(Size(12), 5);
  EXPECT_EQ(*s.Value(Size(12)), 5);
  s.SetValue(Size(10), 1);
  EXPECT_EQ(s.values().size(), 2u);
  EXPECT_TRUE(std::is_sorted(s.values().begin(), s.values().end()));
  s.EraseValue(Size(12));
  EXPECT_EQ(s.Value(Size(12)), nullptr);
  s.EraseValue(Size(12));  // no-op
  EXPECT_EQ(s, State({12}, {}, {{Size(10), 1}}));
}

TEST_F(StateTest, AddObjectKeepsOrder) {
  State s;
  for (ObjectId o : {30, 10, 20, 10}) s.AddObject(o);
  EXPECT_EQ(s.objects(), (std::vector<ObjectId>{10, 20, 30}));
}

TEST_F(StateTest, DifferenceListsAddedDeletedAndValueChanges) {
  const State before({}, {On(12, 11), Block(12), Block(11)},
                     {{Size(11), 2}, {Size(12), 3}, {Size(13), 1}});
  const State after({}, {Block(12), Block(11), Atom(v_, "inhand", {12})},
                    {{Size(11), 2}, {Size(12), 4}, {Size(14), 7}});
  const StateChange c = Difference(before, after);
  EXPECT_EQ(c.added, (std::vector<GroundAtom>{Atom(v_, "inhand", {12})}));
  EXPECT_EQ(c.deleted, (std::vector<GroundAtom>{On(12, 11)}));
  ASSERT_EQ(c.values.size(), 3u);
  // size(12): 3 -> 4; size(13): defined -> undefined; size(14): undefined -> 7.
  EXPECT_EQ(c.values[0], (StateChange::ValueChange{Size(12), true, 3, true, 4}));
  EXPECT_EQ(c.values[1], (StateChange::ValueChange{Size(13), true, 1, false, 0}));
  EXPECT_EQ(c.values[2], (StateChange::ValueChange{Size(14), false, 0, true, 7}));
  EXPECT_EQ(c.size(), 5u);
  EXPECT_FALSE(c.empty());
  EXPECT_TRUE(Difference(before, before).empty());
}

TEST_F(StateTest, UnifyObjectsMakesPreAndPostRangeOverTheSameObjects) {
  Experience e;
  e.pre = State({}, {On(12, 11)}, {});
  e.post = State({30}, {Block(13)}, {});
  e.action = Atom(v_, "grab", {40});
  e.UnifyObjects();
  const std::vector<ObjectId> all = {11, 12, 13, 30, 40};
  EXPECT_EQ(e.pre.objects(), all);
  EXPECT_EQ(e.post.objects(), all);
  // Atoms are untouched.
  EXPECT_EQ(e.pre.atoms(), (std::vector<GroundAtom>{On(12, 11)}));
  EXPECT_EQ(e.post.atoms(), (std::vector<GroundAtom>{Block(13)}));
}

TEST_F(StateTest, ExperienceChangedComparesPrimitivesOnly) {
  Experience e;
  e.pre = State({}, {On(12, 11)}, {{Size(12), 1}});
  e.post = State({99}, {On(12, 11)}, {{Size(12), 1}});
  EXPECT_FALSE(e.changed());  // a different object set is not a change
  e.post.SetValue(Size(12), 2);
  EXPECT_TRUE(e.changed());
}

TEST_F(StateTest, FormatsInLibPradaSyntax) {
  EXPECT_EQ(ToString(v_, On(65, 60)), "on(65 60)");
  EXPECT_EQ(ToString(v_, Atom(v_, "inhandNil", {})), "inhandNil()");
  EXPECT_EQ(ToString(v_, FunctionValue{Size(65), 3}), "size(65)=3");
  EXPECT_EQ(ToString(v_, State({}, {Block(11), On(11, 10)}, {{Size(11), 2}})), "block(11) on(11 10) size(11)=2 ");
  EXPECT_EQ(FormatNumber(3), "3");
  EXPECT_EQ(FormatNumber(-2), "-2");
  EXPECT_EQ(FormatNumber(2.5), "2.5");
  EXPECT_EQ(FormatNumber(1e-5), "1e-05");
  // Non-integers are written in the shortest form that reads back exactly.
  for (double x : {0.71010750616399765, 0.1, 1.0 / 3.0, 1e-300, -123456.789}) {
    EXPECT_EQ(std::stod(FormatNumber(x)), x) << FormatNumber(x);
  }
  EXPECT_EQ(FormatNumber(0.71010750616399765), "0.7101075061639976");
}

}  // namespace
}  // namespace rulelab
