#include "engine/learn/reduction.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "test_support.h"

namespace rulelab::learn {
namespace {

using testing::Atom;
using testing::DeskVocabulary;
using testing::MustParseState;

// The thesis's comparison (Algorithms 4-7): an object is the multiset of (symbol, argument
// position) of the literals it appears in; two states are "equal" when every object of one has
// an object of the other with the same multiset (greedy, not a bijection); two experiences
// when their action symbols agree, the action arguments' profiles agree in pre and post, and
// the pre- and post-states compare equal.
using Profile = std::multiset<std::pair<SymbolId, int>>;
std::map<ObjectId, Profile> Abstract(const State& s) {
  std::map<ObjectId, Profile> m;
  for (ObjectId o : s.objects()) m[o];
  for (const auto& a : s.atoms()) {
    for (int i = 0; i < a.arity; ++i) m[a.args[static_cast<size_t>(i)]].insert({a.symbol, i});
  }
  return m;
}
bool ThesisStatesEqual(const State& a, const State& b) {
  const auto pa = Abstract(a), pb = Abstract(b);
  if (pa.size() != pb.size()) return false;
  for (const auto& [o, p] : pa) {
    bool found = false;
    for (const auto& [q, r] : pb) found = found || p == r;
    if (!found) return false;
  }
  return true;
}
bool ThesisExperiencesEqual(const Experience& x, const Experience& y) {
  if (x.action.symbol != y.action.symbol || x.action.arity != y.action.arity) return false;
  for (int i = 0; i < x.action.arity; ++i) {
    if (Abstract(x.pre)[x.action.args[static_cast<size_t>(i)]] != Abstract(y.pre)[y.action.args[static_cast<size_t>(i)]]) return false;
    if (Abstract(x.post)[x.action.args[static_cast<size_t>(i)]] != Abstract(y.post)[y.action.args[static_cast<size_t>(i)]]) return false;
  }
  return ThesisStatesEqual(x.pre, y.pre) && ThesisStatesEqual(x.post, y.post);
}

Experience Make(const Vocabulary& v, const std::string& pre, const std::string& action_object_line, ObjectId arg,
                const std::string& post) {
  Experience e;
  e.pre = MustParseState(v, pre);
  e.action = Atom(v, action_object_line, {arg});
  e.post = MustParseState(v, post);
  e.UnifyObjects();
  return e;
}

TEST(CanonicalKey, RenamingObjectsGivesTheSameKey) {
  const Vocabulary v = DeskVocabulary();
  const Experience a = Make(v, "table(10) block(11) block(12) on(11 10) on(12 11)", "grab", 12,
                            "table(10) block(11) block(12) on(11 10) inhand(12)");
  const Experience b = Make(v, "table(20) block(31) block(32) on(32 20) on(31 32)", "grab", 31,
                            "table(20) block(31) block(32) on(32 20) inhand(31)");
  EXPECT_EQ(CanonicalKey(v, a), CanonicalKey(v, b));
  EXPECT_NE(ExactKey(a), ExactKey(b));
}

TEST(CanonicalKey, ActionArgumentsMapToActionArguments) {
  // Same states; grabbing the top block is not grabbing the bottom one.
  const Vocabulary v = DeskVocabulary();
  const std::string s = "table(10) block(11) block(12) on(11 10) on(12 11)";
  const Experience top = Make(v, s, "grab", 12, s);
  const Experience bottom = Make(v, s, "grab", 11, s);
  EXPECT_NE(CanonicalKey(v, top), CanonicalKey(v, bottom));
}

TEST(CanonicalKey, PostStatesAndValuesMatter) {
  const Vocabulary v = DeskVocabulary();
  const std::string s = "table(10) block(11) on(11 10) size(11)=2";
  const Experience nothing = Make(v, s, "grab", 11, s);
  const Experience lifted = Make(v, s, "grab", 11, "table(10) block(11) inhand(11) size(11)=2");
  const Experience grown = Make(v, s, "grab", 11, "table(10) block(11) on(11 10) size(11)=3");
  EXPECT_NE(CanonicalKey(v, nothing), CanonicalKey(v, lifted));
  EXPECT_NE(CanonicalKey(v, nothing), CanonicalKey(v, grown));
  EXPECT_NE(CanonicalKey(v, lifted), CanonicalKey(v, grown));
}

// Two towers of three boxes each on-ing in a cycle versus one cycle of six: every object is on
// exactly one object and has exactly one object on it, so the thesis's per-object profiles are
// all equal, but the relational structures are not isomorphic.
TEST(CanonicalKey, KeepsApartWhatTheThesisComparisonMerges) {
  const Vocabulary v = DeskVocabulary();
  const std::string two_cycles = "block(1) block(2) block(3) block(4) block(5) block(6) on(1 2) on(2 3) on(3 1) on(4 5) on(5 6) on(6 4)";
  const std::string six_cycle = "block(1) block(2) block(3) block(4) block(5) block(6) on(1 2) on(2 3) on(3 4) on(4 5) on(5 6) on(6 1)";
  const Experience a = Make(v, two_cycles, "grab", 1, two_cycles);
  const Experience b = Make(v, six_cycle, "grab", 1, six_cycle);
  EXPECT_TRUE(ThesisExperiencesEqual(a, b));          // the thesis would store only one
  EXPECT_NE(CanonicalKey(v, a), CanonicalKey(v, b));  // rulelab keeps both
}

TEST(ExperienceIndex, FindsExactAndAbstractDuplicates) {
  const Vocabulary v = DeskVocabulary();
  const Experience a = Make(v, "table(10) block(11) on(11 10)", "grab", 11, "table(10) block(11) inhand(11)");
  const Experience renamed = Make(v, "table(20) block(21) on(21 20)", "grab", 21, "table(20) block(21) inhand(21)");
  ExperienceIndex exact(Reduction::kExact), abstract(Reduction::kAbstract), none(Reduction::kNone);
  for (ExperienceIndex* index : {&exact, &abstract, &none}) {
    EXPECT_FALSE(index->Find(v, a));
    index->InsertLastFound(0);
  }
  EXPECT_EQ(exact.Find(v, a), std::optional<size_t>(0));
  EXPECT_FALSE(exact.Find(v, renamed));
  EXPECT_EQ(abstract.Find(v, renamed), std::optional<size_t>(0));
  EXPECT_FALSE(none.Find(v, a));
}

}  // namespace
}  // namespace rulelab::learn
