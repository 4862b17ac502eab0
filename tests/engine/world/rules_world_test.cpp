#include "engine/world/rules_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "engine/formats/prada_text.h"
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
  d.noise = NoiseModel::kFlipLiteral;  // the stress option; the world declares its own noise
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

// Whether a state is one a blocks world can be in: every block is on exactly one thing or in
// the hand, nothing is on itself or under its own tower, the table is on nothing, and at most
// one thing is held.
bool BlocksWorldState(const Vocabulary& v, const State& s) {
  const SymbolId on = testing::Sym(v, "on"), inhand = testing::Sym(v, "inhand"), table = testing::Sym(v, "table"),
                 block = testing::Sym(v, "block");
  std::map<ObjectId, ObjectId> below;
  int held = 0;
  for (const GroundAtom& a : s.atoms()) {
    if (a.symbol == on) {
      if (below.count(a.args[0]) || a.args[0] == a.args[1]) return false;
      below[a.args[0]] = a.args[1];
    }
    if (a.symbol == inhand) ++held;
  }
  if (held > 1) return false;
  for (ObjectId o : s.objects()) {
    const bool is_block = s.Holds(GroundAtom(block, {o}));
    const bool is_table = s.Holds(GroundAtom(table, {o}));
    const int places = (below.count(o) ? 1 : 0) + (s.Holds(GroundAtom(inhand, {o})) ? 1 : 0);
    if (is_table && places > 0) return false;
    if (is_block && places != 1) return false;
    std::set<ObjectId> tower;
    for (ObjectId x = o; below.count(x); x = below[x]) {
      if (!tower.insert(x).second) return false;  // a cycle
    }
  }
  return true;
}

TEST_F(RulesWorldTest, TheWorldDeclaresItsNoise) {
  EXPECT_EQ(d_.noise, NoiseModel::kDeclared);
  EXPECT_EQ(d_.noise_rules.rules.size(), 5u);
  EXPECT_EQ(ParseNoiseModel("world"), NoiseModel::kDeclared);
  EXPECT_STREQ(NoiseModelName(NoiseModel::kDeclared), "world");
  // Texts without a noise declaration keep flip, as before.
  ASSERT_OK_AND_ASSIGN(std::string symbols, prada::ReadFile(std::string(RULELAB_SOURCE_DIR) + "/data/worlds/slippery/symbols.dat"));
  ASSERT_OK_AND_ASSIGN(std::string rules, prada::ReadFile(std::string(RULELAB_SOURCE_DIR) + "/data/worlds/slippery/rules.dat"));
  ASSERT_OK_AND_ASSIGN(RulesWorldDescription up, ParseRulesWorld(symbols, rules, "table(10) block(11) on(11 10)", "upload"));
  EXPECT_EQ(up.noise, NoiseModel::kFlipLiteral);
  auto bad = ParseRulesWorld(symbols, rules, "table(10)", "upload", "ACTION:\n  fly(X)\n");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message().find("upload.noise"), std::string::npos) << bad.error().message();
}

TEST_F(RulesWorldTest, DeclaredNoiseMakesOnlyStatesABlocksWorldCanBeIn) {
  const std::string dir = std::string(RULELAB_SOURCE_DIR) + "/data/worlds/slippery/";
  ASSERT_OK_AND_ASSIGN(RulesWorldDescription d, LoadRulesWorld(dir + "symbols.dat", dir + "rules.dat", dir + "state12.dat"));
  auto impossible = [&](NoiseModel noise) {
    d.noise = noise;
    RulesWorld world(d);
    Rng rng(3);
    int bad = 0;
    for (int t = 0; t < 3000; ++t) {
      const Experience e = world.Step(world.RandomAction(rng), rng).value();
      bad += !BlocksWorldState(*d.vocabulary, e.post);
    }
    return bad;
  };
  EXPECT_EQ(impossible(NoiseModel::kDeclared), 0);
  EXPECT_GT(impossible(NoiseModel::kFlipLiteral), 1000);  // why flip is only a stress option
}

TEST_F(RulesWorldTest, DeclaredNoiseLandsTheBlockOnAClearBlockOrTheTableUniformly) {
  // Every outcome of the true rules gets probability 0, so every step is noise.
  const Vocabulary& v = *d_.vocabulary;
  RulesWorldDescription d = d_;
  for (Rule& r : d.rules.rules) {
    for (Outcome& o : r.outcomes) o.probability = 0;
    r.noise_probability = 1;
  }
  // Six blocks: 11 12 13 on the table 10 in a tower, 14 15 one tower, 16 alone; 13 held.
  d.initial = testing::MustParseState(
      v, "table(10) block(11) block(12) block(13) block(14) block(15) block(16) on(11 10) on(12 11) inhand(13) "
         "on(14 10) on(15 14) on(16 10)");
  RulesWorld world(d);
  Rng rng(8);
  std::map<ObjectId, int> landed;
  const int n = 6000;
  for (int i = 0; i < n; ++i) {
    world.Reset();
    ASSERT_OK_AND_ASSIGN(Experience e, world.Step(Atom(v, "puton", {16}), rng));
    ASSERT_FALSE(e.post.Holds(Atom(v, "inhand", {13})));
    int places = 0;
    for (ObjectId o : {10, 12, 15, 16}) {
      if (e.post.Holds(Atom(v, "on", {13, o}))) {
        ++landed[o];
        ++places;
      }
    }
    ASSERT_EQ(places, 1);  // on one of the clear blocks 12, 15, 16 or on the table
  }
  for (ObjectId o : {10, 12, 15, 16}) EXPECT_NEAR(landed[o], n / 4.0, 4 * std::sqrt(n * 0.25 * 0.75)) << o;
  // The exact distribution says the same.
  ASSERT_OK_AND_ASSIGN(Prediction p, world.Distribution(d.initial, Atom(v, "puton", {16})));
  ASSERT_EQ(p.successors.size(), 4u);
  EXPECT_EQ(p.noise, 0.0);
  for (const auto& [s, q] : p.successors) EXPECT_NEAR(q, 0.25, 1e-12);
}

TEST_F(RulesWorldTest, TheDistributionIsWhatStepSamples) {
  // grab(13) in the six-block state: lifted 0.78, slips 0.2, noise 0.02 spread over the
  // places the block may land.
  const Vocabulary& v = *d_.vocabulary;
  RulesWorld world(d_);
  ASSERT_OK_AND_ASSIGN(Prediction p, world.Distribution(d_.initial, Atom(v, "grab", {13})));
  double total = 0;
  for (const auto& [s, q] : p.successors) total += q;
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_EQ(p.noise, 0.0);
  Rng rng(11);
  const int n = 20000;
  std::map<std::string, int> counts;
  for (int i = 0; i < n; ++i) {
    world.Reset();
    ASSERT_OK_AND_ASSIGN(Experience e, world.Step(Atom(v, "grab", {13}), rng));
    counts[ToString(v, e.post)] += 1;
  }
  for (const auto& [s, q] : p.successors) {
    State unified = s;
    const int c = counts[ToString(v, unified)];
    EXPECT_NEAR(c, n * q, 4 * std::sqrt(n * q * (1 - q)) + 1) << ToString(v, s);
  }
}

}  // namespace
}  // namespace rulelab
