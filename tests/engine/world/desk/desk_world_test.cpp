// The desk world's actions (engine/world/desk/desk_world.h): what each does when it can work,
// that the ones that cannot work change nothing, errors, the action list, and the scene.
#include "engine/world/desk/desk_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "desk_test_support.h"

namespace rulelab::desk {
namespace {

using namespace testing;

class DeskWorldTest : public ::testing::Test {
 protected:
  const Vocabulary& v() const { return *desk::DeskVocabulary(); }
  bool Holds(const DeskWorld& w, const std::string& name, std::initializer_list<ObjectId> args) const {
    return w.state().Holds(Atom(v(), name, args));
  }
  // Takes the action, expecting it to work (be simulated).
  void Do(DeskWorld& w, const std::string& action, ObjectId x) {
    auto e = w.Step(Act(action, x), rng_);
    ASSERT_TRUE(e.ok()) << e.error().message();
    EXPECT_TRUE(w.last_step().performed) << action << "(" << x << ")";
    EXPECT_EQ(e->pre.objects(), e->post.objects());
  }
  // Takes the action, expecting it to change nothing at all.
  void ExpectNothing(DeskWorld& w, const std::string& action, ObjectId x) {
    const State before = w.state();
    const DeskConfiguration was = w.configuration();
    auto e = w.Step(Act(action, x), rng_);
    ASSERT_TRUE(e.ok()) << e.error().message();
    EXPECT_FALSE(w.last_step().performed) << action << "(" << x << ")";
    EXPECT_FALSE(e->changed()) << action << "(" << x << ")";
    EXPECT_EQ(w.state(), before);
    EXPECT_EQ(w.configuration(), was) << action << "(" << x << ")";
    EXPECT_EQ(w.LastActionFrames().size(), 1u);
  }
  // A table with a stack 62 on 61, a free block 63, a closed box 65 with block 64 in it, and an
  // open box 66. No motion noise.
  static ScenarioDescription Workshop() {
    ScenarioDescription d = EmptyScenario();
    Add(d, 61, ObjectKind::kBlock, 2, At(-0.2, -0.1));
    Add(d, 62, ObjectKind::kBlock, 1, On(61));
    Add(d, 63, ObjectKind::kBlock, 2, At(0.2, -0.1));
    Add(d, 65, ObjectKind::kBox, 1, At(-0.15, 0.15));
    Add(d, 64, ObjectKind::kBlock, 1, In(65));
    Add(d, 66, ObjectKind::kBox, 1, At(0.15, 0.15), /*closed=*/false);
    return d;
  }
  Rng rng_{1};
};

TEST_F(DeskWorldTest, GrabLiftsAClearBlockAndPutOnPutsItDown) {
  auto w = MustCreate(Workshop());
  Do(*w, "grab", 63);
  EXPECT_TRUE(Holds(*w, "inhand", {63}));
  EXPECT_FALSE(Holds(*w, "on", {63, 60}));
  EXPECT_FALSE(Holds(*w, "upright", {63}));
  EXPECT_EQ(w->configuration().held, 2);
  EXPECT_GT(w->configuration().objects[2].pose.position[2], 0.25);  // above everything
  EXPECT_FALSE(w->last_step().surprised(Surprise::kFailedGrab));

  Do(*w, "puton", 62);  // onto the top of the stack 62 on 61
  EXPECT_TRUE(Holds(*w, "on", {63, 62}));
  EXPECT_TRUE(Holds(*w, "upright", {63}));
  EXPECT_FALSE(Holds(*w, "inhand", {63}));
  EXPECT_EQ(w->configuration().held, -1);

  Do(*w, "grab", 63);
  Do(*w, "puton", 60);  // a free spot of the table
  EXPECT_TRUE(Holds(*w, "on", {63, 60}));
  EXPECT_FALSE(Holds(*w, "on", {63, 62}));
  EXPECT_TRUE(w->state().Holds(Atom(v(), "on", {62, 61})));
}

TEST_F(DeskWorldTest, OpenPutIntoAndCloseABox) {
  auto w = MustCreate(Workshop());
  Do(*w, "open", 65);
  EXPECT_FALSE(Holds(*w, "closed", {65}));
  EXPECT_DOUBLE_EQ(w->configuration().objects[3].lid_angle, kLidOpenAngle);
  Do(*w, "grab", 63);
  Do(*w, "puton", 66);  // into the open box
  EXPECT_TRUE(Holds(*w, "contains", {66, 63}));
  EXPECT_FALSE(Holds(*w, "on", {63, 66}));
  Do(*w, "close", 66);
  EXPECT_TRUE(Holds(*w, "closed", {66}));
  EXPECT_EQ(w->configuration().objects[5].lid_angle, 0);
  // Now in a closed box, 63 is out of reach.
  ExpectNothing(*w, "grab", 63);
  Do(*w, "grab", 64);  // from the open box 65
  EXPECT_TRUE(Holds(*w, "inhand", {64}));
  EXPECT_FALSE(Holds(*w, "contains", {65, 64}));
  Do(*w, "puton", 66);  // onto the closed lid
  EXPECT_TRUE(Holds(*w, "on", {64, 66}));
}

TEST_F(DeskWorldTest, GrabbingTheBottomBlockDragsTheTopOneAlong) {
  auto w = MustCreate(Workshop());
  Do(*w, "grab", 61);
  EXPECT_TRUE(Holds(*w, "inhand", {61}));
  EXPECT_TRUE(Holds(*w, "on", {62, 61}));  // it rides on the held block
  EXPECT_TRUE(w->last_step().surprised(Surprise::kDraggedAlong));
  // Putting down what 62 rides on, or onto 62 itself, is not the same: the latter cannot work.
  ExpectNothing(*w, "puton", 62);
  ExpectNothing(*w, "puton", 61);
}

TEST_F(DeskWorldTest, OpeningALidThrowsOffWhatLiesOnIt) {
  ScenarioDescription d = EmptyScenario();
  // The box at the back edge: what slides off its lid backwards falls off the table.
  Add(d, 65, ObjectKind::kBox, 1, At(0, 0.25 - BoxWidth(1) / 2));
  Add(d, 61, ObjectKind::kBlock, 2, On(65));
  auto w = MustCreate(d);
  EXPECT_TRUE(Holds(*w, "on", {61, 65}));
  Do(*w, "open", 65);
  EXPECT_FALSE(Holds(*w, "on", {61, 65}));
  EXPECT_TRUE(Holds(*w, "out", {61}));
  EXPECT_TRUE(w->last_step().surprised(Surprise::kToppled));
  EXPECT_TRUE(w->last_step().surprised(Surprise::kRolledAway));
  // What is out stays out, beyond reach.
  ExpectNothing(*w, "grab", 61);
}

TEST_F(DeskWorldTest, AMissedGraspLeavesTheHandEmpty) {
  ScenarioDescription d = Workshop();
  d.noise.grasp_sd = 0.1;  // the gripper closes about 10 cm off; 62 needs it within 1.4 cm
  auto w = MustCreate(d);
  Do(*w, "grab", 62);
  EXPECT_FALSE(Holds(*w, "inhand", {62}));
  EXPECT_TRUE(w->last_step().surprised(Surprise::kFailedGrab));
  EXPECT_EQ(w->configuration().held, -1);
}

TEST_F(DeskWorldTest, ABlockPutOnABallFallsOff) {
  ScenarioDescription d = EmptyScenario();
  d.noise.release_sd = 0.01;
  Add(d, 70, ObjectKind::kBall, 3, At(0, 0));
  Add(d, 61, ObjectKind::kBlock, 1, Held(-0.2, 0));
  int fell = 0;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    auto w = MustCreate(d);
    Rng rng(seed);
    ASSERT_OK(w->Step(Act("puton", 70), rng));
    EXPECT_FALSE(w->state().Holds(Atom(v(), "on", {61, 70})));
    fell += w->last_step().surprised(Surprise::kFellOff);
  }
  EXPECT_GT(fell, 0);
}

TEST_F(DeskWorldTest, ActionsThatCannotWorkChangeNothing) {
  auto w = MustCreate(Workshop());
  ExpectNothing(*w, "puton", 63);  // nothing held
  ExpectNothing(*w, "grab", 60);   // the table
  ExpectNothing(*w, "grab", 65);   // a box
  ExpectNothing(*w, "grab", 64);   // in a closed box
  ExpectNothing(*w, "open", 61);   // not a box
  ExpectNothing(*w, "close", 63);
  ExpectNothing(*w, "open", 66);   // already open
  ExpectNothing(*w, "close", 65);  // already shut
  Do(*w, "grab", 63);
  ExpectNothing(*w, "grab", 62);   // already holding
  ExpectNothing(*w, "puton", 63);  // onto itself
  ExpectNothing(*w, "puton", 64);  // into a closed box's contents
  ExpectNothing(*w, "open", 65);   // the hand is full
  ExpectNothing(*w, "close", 66);
}

TEST_F(DeskWorldTest, ABoxDoesNotCloseOverWhatStandsOutOfIt) {
  ScenarioDescription d = EmptyScenario();
  Add(d, 66, ObjectKind::kBox, 1, At(0, 0.1), /*closed=*/false);
  Add(d, 61, ObjectKind::kBlock, 3, In(66));
  Add(d, 62, ObjectKind::kBlock, 1, On(61));  // the pile rises above the rim
  auto w = MustCreate(d);
  ExpectNothing(*w, "close", 66);
}

TEST_F(DeskWorldTest, UnknownObjectsAndForeignActionsAreErrors) {
  auto w = MustCreate(Workshop());
  const DeskConfiguration was = w->configuration();
  const State before = w->state();
  const auto r = w->Step(Act("grab", 99), rng_);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code(), ErrorCode::kSemantic);
  EXPECT_NE(r.error().message().find("99"), std::string::npos);
  EXPECT_EQ(r.error().field(), "action");
  const auto s = w->Step(Atom(v(), "on", {61, 60}), rng_);  // not an action
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code(), ErrorCode::kSemantic);
  EXPECT_EQ(w->configuration(), was);
  EXPECT_EQ(w->state(), before);
}

TEST_F(DeskWorldTest, ActionsAreTheTypeCorrectOnesAndRandomActionCoversThem) {
  auto w = MustCreate(MustLoad("thesis"));
  const auto actions = w->Actions();
  // grab: 4 blocks; puton: 8 objects; open, close: 3 boxes each.
  ASSERT_EQ(actions.size(), 18u);
  const SymbolId grab = *v().Find("grab"), open = *v().Find("open");
  for (const GroundAtom& a : actions) {
    const int i = w->description().IndexOf(a.args[0]);
    const bool block = i >= 0 && w->description().objects[static_cast<size_t>(i)].kind == ObjectKind::kBlock;
    const bool box = i >= 0 && w->description().objects[static_cast<size_t>(i)].kind == ObjectKind::kBox;
    EXPECT_TRUE(a.symbol != grab || block) << a.args[0];
    EXPECT_TRUE(a.symbol != open || box) << a.args[0];
  }
  std::set<GroundAtom> seen;
  Rng rng(3);
  for (int k = 0; k < 2000; ++k) seen.insert(w->RandomAction(rng));
  EXPECT_EQ(seen.size(), actions.size());
}

TEST_F(DeskWorldTest, ResetReturnsToTheScenario) {
  auto w = MustCreate(Workshop());
  const State initial = w->state();
  const DeskConfiguration c0 = w->configuration();
  Do(*w, "open", 65);
  Do(*w, "grab", 63);
  w->Reset();
  EXPECT_EQ(w->state(), initial);
  EXPECT_EQ(w->configuration(), c0);
}

TEST_F(DeskWorldTest, SetConfigurationRejectsImpossibleOnes) {
  auto w = MustCreate(Workshop());
  DeskConfiguration c = w->configuration();
  c.objects.pop_back();
  EXPECT_FALSE(w->SetConfiguration(c).ok());
  c = w->configuration();
  c.held = 3;  // a box
  EXPECT_EQ(w->SetConfiguration(c).error().field(), "configuration.held");
  c = w->configuration();
  c.objects[0].pose.rotation = {1, 1, 0, 0};
  EXPECT_FALSE(w->SetConfiguration(c).ok());
  c = w->configuration();
  c.objects[3].pose.position[0] += 0.01;  // boxes stay put
  EXPECT_FALSE(w->SetConfiguration(c).ok());
  c = w->configuration();
  c.objects[0].lid_angle = 1;  // a block has no lid
  EXPECT_FALSE(w->SetConfiguration(c).ok());
  EXPECT_EQ(w->configuration(), MustCreate(Workshop())->configuration());
}

TEST_F(DeskWorldTest, TheSceneShowsEveryBodyAndTheFramesReplayTheAction) {
  auto w = MustCreate(Workshop());
  const Scene s = w->scene();
  // The floor, the table top and 4 legs, 4 blocks, 2 boxes of 5 walls and a lid, a 3-part gripper.
  EXPECT_EQ(s.parts.size(), 1u + 5 + 4 + 2 * 6 + 3);
  std::set<ObjectId> labelled;
  for (const SceneObject& o : s.objects) labelled.insert(o.id);
  EXPECT_EQ(labelled, (std::set<ObjectId>{60, 61, 62, 63, 64, 65, 66}));
  for (const ScenePart& p : s.parts) {
    if (p.object == 63) {
      EXPECT_EQ(p.role, "block");
      EXPECT_NEAR(p.position[0], 0.2, 1e-6);
      EXPECT_NEAR(p.size[0], ObjectEdge(2), 1e-6);
    }
  }
  auto lid_angle = [](const Scene& scene, ObjectId box) {
    for (const ScenePart& p : scene.parts) {
      if (p.object == box && p.role == "lid") return 2 * std::acos(std::min(1.0f, std::fabs(p.rotation[0])));
    }
    return -1.0f;
  };
  EXPECT_NEAR(lid_angle(s, 65), 0, 1e-3);
  EXPECT_NEAR(lid_angle(s, 66), kLidOpenAngle, 1e-3);

  Do(*w, "open", 65);
  const auto& frames = w->LastActionFrames();
  // About ten frames per second of the action: 0.4 s reaching, 0.6 s turning, >= 0.2 s
  // settling, 0.3 s backing off.
  EXPECT_GE(frames.size(), 15u);
  EXPECT_NEAR(lid_angle(frames.front(), 65), 0, 1e-3);
  EXPECT_NEAR(lid_angle(frames.back(), 65), kLidOpenAngle, 1e-3);
  EXPECT_GT(lid_angle(frames[frames.size() / 2], 65), 0.05);
  EXPECT_EQ(frames.back().parts.size(), w->scene().parts.size());
}

}  // namespace
}  // namespace rulelab::desk
