// Perception (engine/world/desk/perception.h): constructed configurations give exactly the
// expected primitive literals, and through Facts the expected derived ones.
#include "engine/world/desk/perception.h"

#include <gtest/gtest.h>

#include <cmath>

#include "desk_test_support.h"
#include "engine/logic/facts.h"

namespace rulelab::desk {
namespace {

using namespace testing;

class PerceptionTest : public ::testing::Test {
 protected:
  const Vocabulary& v() const { return *desk::DeskVocabulary(); }
  // The perceived state of the description's initial configuration.
  State Initial(const ScenarioDescription& d) { return MustCreate(d)->state(); }
  bool Derived(const State& s, const std::string& name, std::initializer_list<ObjectId> args) {
    auto facts = Facts::Derive(v(), s);
    EXPECT_TRUE(facts.ok());
    return facts.ok() && facts->Holds(Atom(v(), name, args));
  }
  double Value(const State& s, const std::string& name, std::initializer_list<ObjectId> args) {
    auto facts = Facts::Derive(v(), s);
    EXPECT_TRUE(facts.ok());
    return facts.ok() ? facts->Value(Atom(v(), name, args)).value_or(-1) : -1;
  }
};

TEST_F(PerceptionTest, AStackOfThreeBlocks) {
  ScenarioDescription d = EmptyScenario();
  Add(d, 61, ObjectKind::kBlock, 3, At(0, 0));
  Add(d, 62, ObjectKind::kBlock, 2, On(61));
  Add(d, 63, ObjectKind::kBlock, 1, On(62));
  const State s = Initial(d);
  EXPECT_EQ(s, Expected("table(60) block(61) block(62) block(63) on(61 60) on(62 61) on(63 62) "
                        "upright(60) upright(61) upright(62) upright(63) "
                        "size(60)=4 size(61)=3 size(62)=2 size(63)=1"))
      << ToString(v(), s);
  EXPECT_TRUE(Derived(s, "clear", {63}));
  EXPECT_FALSE(Derived(s, "clear", {61}));
  EXPECT_TRUE(Derived(s, "above", {63, 60}));
  EXPECT_TRUE(Derived(s, "inhandNil", {}));
  EXPECT_EQ(Value(s, "height", {63}), 2);
  EXPECT_EQ(Value(s, "sum_height", {}), 3);
}

TEST_F(PerceptionTest, ABlockInAClosedBox) {
  ScenarioDescription d = EmptyScenario();
  Add(d, 65, ObjectKind::kBox, 1, At(0, 0.1));
  Add(d, 64, ObjectKind::kBlock, 2, In(65));
  const State s = Initial(d);
  // What lies on the box's floor is contained, not on the box.
  EXPECT_EQ(s, Expected("table(60) box(65) block(64) on(65 60) contains(65 64) closed(65) "
                        "upright(60) upright(64) upright(65) size(60)=4 size(64)=2 size(65)=1"))
      << ToString(v(), s);
  EXPECT_TRUE(Derived(s, "inClosedBox", {64}));
  EXPECT_TRUE(Derived(s, "filled", {65}));
  EXPECT_TRUE(Derived(s, "clear", {65}));
  EXPECT_FALSE(Derived(s, "onBox", {64}));
}

TEST_F(PerceptionTest, ABlockOnAClosedLidAndAStackInAnOpenBox) {
  ScenarioDescription d = EmptyScenario();
  Add(d, 65, ObjectKind::kBox, 1, At(-0.15, 0.1));
  Add(d, 62, ObjectKind::kBlock, 1, On(65));
  Add(d, 66, ObjectKind::kBox, 2, At(0.15, 0.1), /*closed=*/false);
  Add(d, 67, ObjectKind::kBlock, 2, In(66));
  Add(d, 68, ObjectKind::kBlock, 1, On(67));
  const State s = Initial(d);
  EXPECT_EQ(s, Expected("table(60) box(65) box(66) block(62) block(67) block(68) on(65 60) on(66 60) "
                        "on(62 65) on(68 67) contains(66 67) contains(66 68) closed(65) "
                        "upright(60) upright(62) upright(65) upright(66) upright(67) upright(68) "
                        "size(60)=4 size(62)=1 size(65)=1 size(66)=2 size(67)=2 size(68)=1"))
      << ToString(v(), s);
  EXPECT_TRUE(Derived(s, "onBox", {62}));
  EXPECT_FALSE(Derived(s, "inClosedBox", {67}));
}

TEST_F(PerceptionTest, ABallOffTheTableAndOneOnIt) {
  ScenarioDescription d = EmptyScenario();
  Add(d, 70, ObjectKind::kBall, 2, Floor(0.6, 0));
  Add(d, 71, ObjectKind::kBall, 1, At(0.1, 0));
  const State s = Initial(d);
  // What is out is off the stage: its kind, its size and out, nothing else.
  EXPECT_EQ(s, Expected("table(60) ball(70) ball(71) out(70) on(71 60) upright(60) upright(71) "
                        "size(60)=4 size(70)=2 size(71)=1"))
      << ToString(v(), s);
}

TEST_F(PerceptionTest, AnObjectInHandAndOneRidingOnIt) {
  ScenarioDescription d = EmptyScenario();
  Add(d, 61, ObjectKind::kBlock, 2, Held(0, 0));
  Add(d, 62, ObjectKind::kBlock, 1, At(0.2, 0));
  auto world = MustCreate(d);
  // The held block is neither on anything nor upright (libPRADA's data agree).
  EXPECT_EQ(world->state(), Expected("table(60) block(61) block(62) inhand(61) on(62 60) upright(60) upright(62) "
                                     "size(60)=4 size(61)=2 size(62)=1"))
      << ToString(v(), world->state());
  EXPECT_FALSE(Derived(world->state(), "inhandNil", {}));
  EXPECT_TRUE(Derived(world->state(), "clear", {61}));

  // Block 62 put on the held block: it rides on it.
  DeskConfiguration c = world->configuration();
  const Vec3d& held = c.objects[0].pose.position;
  c.objects[1].pose.position = {held[0], held[1], held[2] + ObjectEdge(2) / 2 + ObjectEdge(1) / 2};
  ASSERT_OK(world->SetConfiguration(c));
  EXPECT_EQ(world->state(), Expected("table(60) block(61) block(62) inhand(61) on(62 61) upright(60) upright(62) "
                                     "size(60)=4 size(61)=2 size(62)=1"))
      << ToString(v(), world->state());
}

TEST_F(PerceptionTest, UprightMeansStandingSquare) {
  ScenarioDescription d = EmptyScenario();
  Add(d, 61, ObjectKind::kBlock, 2, At(-0.1, 0));
  Add(d, 62, ObjectKind::kBlock, 2, At(0.1, 0));
  auto world = MustCreate(d);
  DeskConfiguration c = world->configuration();
  const double h = ObjectEdge(2) / 2;
  // 61 turned 45 degrees about the vertical still stands on a face; 62 tipped 30 degrees about x
  // rests on an edge.
  c.objects[0].pose.rotation = AxisAngle({0, 0, 1}, M_PI / 4);
  c.objects[1].pose.rotation = AxisAngle({1, 0, 0}, M_PI / 6);
  c.objects[1].pose.position[2] = h * (std::cos(M_PI / 6) + std::sin(M_PI / 6));
  ASSERT_OK(world->SetConfiguration(c));
  EXPECT_EQ(world->state(), Expected("table(60) block(61) block(62) on(61 60) on(62 60) upright(60) upright(61) "
                                     "size(60)=4 size(61)=2 size(62)=2"))
      << ToString(v(), world->state());
}

TEST_F(PerceptionTest, ObjectsThatDoNotTouchAreNotOn) {
  ScenarioDescription d = EmptyScenario();
  Add(d, 61, ObjectKind::kBlock, 2, At(0, 0));
  Add(d, 62, ObjectKind::kBlock, 2, On(61));
  auto world = MustCreate(d);
  DeskConfiguration c = world->configuration();
  c.objects[1].pose.position[2] += 2 * kContactTolerance;  // hovering 4 mm above 61
  ASSERT_OK(world->SetConfiguration(c));
  EXPECT_FALSE(world->state().Holds(Atom(v(), "on", {62, 61})));
  c.objects[1].pose.position[2] -= 1.5 * kContactTolerance;  // 1 mm: within the tolerance
  ASSERT_OK(world->SetConfiguration(c));
  EXPECT_TRUE(world->state().Holds(Atom(v(), "on", {62, 61})));
}

TEST(DeskSymbolsTest, TheVocabularyMustHaveTheDeskSymbols) {
  ASSERT_OK(DeskSymbols::Resolve(*desk::DeskVocabulary()));
  // libPRADA's desktop symbols have no boxes (nor open and close).
  ASSERT_OK_AND_ASSIGN(Vocabulary desktop, prada::ReadSymbols(rulelab::testing::DataPath("desktop/symbols.dat")));
  const auto r = DeskSymbols::Resolve(desktop);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message().find("needs the symbol 'box'"), std::string::npos) << r.error().message();
  // A symbol of the wrong shape.
  const Vocabulary wrong = rulelab::testing::MustParseSymbols(
      "grab 1 action binary\nputon 1 action binary\nopen 1 action binary\nclose 1 action binary\n"
      "table 1 primitive binary\nblock 1 primitive binary\nball 1 primitive binary\nbox 1 primitive binary\n"
      "on 2 primitive binary\ncontains 2 primitive binary\nclosed 1 primitive binary\ninhand 1 primitive binary\n"
      "upright 1 primitive binary\nout 1 primitive binary\nsize 1 primitive binary\n");
  const auto w = DeskSymbols::Resolve(wrong);
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.error().message().find("'size'"), std::string::npos) << w.error().message();
}

}  // namespace
}  // namespace rulelab::desk
