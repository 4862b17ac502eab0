#include "engine/world/rules_world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"

namespace rulelab {
namespace {

using testing::Atom;

class RulesWorldTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string dir = std::string(RULELAB_SOURCE_DIR) + "/data/worlds/slippery/";
    auto d = LoadRulesWorld(dir + "symbols.dat", dir + "rules.dat", dir + "state.dat");
    ASSERT_TRUE(d.ok()) << d.error().message();
    d_ = std::move(d).value();
  }
  RulesWorldDescription d_;
};

TEST_F(RulesWorldTest, OutcomesAreSampledWithTheirProbabilities) {
  // grab(13): 13 is clear and on 12, the hand is empty: 0.78 lifted, 0.2 slip, 0.02 noise.
  const Vocabulary& v = *d_.vocabulary;
  RulesWorld world(d_);
  Rng rng(5);
  const int n = 20000;
  int lifted = 0, unchanged = 0;
  for (int i = 0; i < n; ++i) {
    world.Reset();
    ASSERT_OK_AND_ASSIGN(Experience e, world.Step(Atom(v, "grab", {13}), rng));
    if (e.post.Holds(Atom(v, "inhand", {13})) && !e.post.Holds(Atom(v, "on", {13, 12}))) ++lifted;
    if (e.post == e.pre) ++unchanged;
  }
  auto near = [&](int count, double p) { return std::fabs(count - n * p) < 4 * std::sqrt(n * p * (1 - p)); };
  EXPECT_TRUE(near(lifted, 0.78)) << lifted;
  EXPECT_TRUE(near(unchanged, 0.2)) << unchanged;
}

TEST_F(RulesWorldTest, SameSeedSameTrajectory) {
  auto run = [&](uint64_t seed) {
    RulesWorld world(d_);
    Rng rng(seed);
    std::vector<Experience> out;
    for (int t = 0; t < 300; ++t) out.push_back(world.Step(world.RandomAction(rng), rng).value());
    return out;
  };
  EXPECT_EQ(run(9), run(9));
  EXPECT_NE(run(9), run(10));
}

TEST_F(RulesWorldTest, NoiseFlipsOneFluentOfTheActionsObjects) {
  // Every rule's outcomes get probability 0 (they still say which symbols are fluents).
  RuleSet all_noise = d_.rules;
  for (Rule& r : all_noise.rules) {
    for (Outcome& o : r.outcomes) o.probability = 0;
    r.noise_probability = 1;
  }
  all_noise.default_noise_probability = 1;
  RulesWorldDescription d = d_;
  d.rules = all_noise;
  RulesWorld world(d);
  Rng rng(2);
  const Vocabulary& v = *d_.vocabulary;
  for (int i = 0; i < 200; ++i) {
    world.Reset();
    const GroundAtom a = world.RandomAction(rng);
    ASSERT_OK_AND_ASSIGN(Experience e, world.Step(a, rng));
    const StateChange c = Difference(e.pre, e.post);
    ASSERT_EQ(c.size(), 1u);
    const GroundAtom& flipped = c.added.empty() ? c.deleted[0] : c.added[0];
    const std::string name = v.at(flipped.symbol).name;
    EXPECT_TRUE(name == "on" || name == "inhand") << name;  // fluents only, never block/table
    bool involves = false;
    for (int k = 0; k < flipped.arity; ++k) involves = involves || flipped.args[static_cast<size_t>(k)] == a.args[0];
    EXPECT_TRUE(involves);
    if (flipped.arity == 2) {
      EXPECT_NE(flipped.args[0], flipped.args[1]);
    }
  }
}

TEST_F(RulesWorldTest, UnknownObjectIsAnErrorAndChangesNothing) {
  const Vocabulary& v = *d_.vocabulary;
  RulesWorld world(d_);
  Rng rng(1);
  const State before = world.state();
  auto e = world.Step(Atom(v, "grab", {99}), rng);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().code(), ErrorCode::kSemantic);
  EXPECT_NE(e.error().message().find("99"), std::string::npos);
  EXPECT_EQ(world.state(), before);
}

}  // namespace
}  // namespace rulelab
