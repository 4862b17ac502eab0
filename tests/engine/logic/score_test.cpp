// Tests for engine/logic/score.h: libPRADA's reference scores, experience by experience
// (data/libprada/*/libprada_score_detail.txt), the default rule and weights.
#include "engine/logic/score.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "test_support.h"

namespace rulelab {
namespace {

using testing::DataPath;

struct DataSet {
  Vocabulary vocabulary;
  prada::ExperienceFile file;
  RuleSet rules;
};

// Loads symbols, experiences and rules of one reference folder. REQUIRES (asserted): they load.
void Load(const std::string& folder, const std::string& symbols, const std::string& data, DataSet* out) {
  ASSERT_OK_AND_ASSIGN(out->vocabulary, prada::ReadSymbols(DataPath(folder + "/" + symbols)));
  ASSERT_OK_AND_ASSIGN(out->file, prada::ReadExperiences(out->vocabulary, DataPath(folder + "/" + data)));
  ASSERT_OK_AND_ASSIGN(out->rules,
                       prada::ReadRules(out->vocabulary, DataPath(folder + "/libprada_learned_rules.dat")));
}

// One "EXP" line of libprada_score_detail.txt.
struct DetailLine {
  int index = 0;
  std::string action;
  int rule = -1;  // our index: the file's rule k is RuleSet::rules[k - 1]; -1 the default
  int num_covering = 0;
  int outcome = -1;  // -1: noise
  bool changed = false;
  double likelihood = 0;
  double log_likelihood = 0;
};

// One "RULE" line: the file's rule index (0 for the default) with its literal and cover counts.
struct RuleLine {
  int file_index = 0;
  int literals = 0;
  int covers = 0;
};

struct Detail {
  std::vector<DetailLine> experiences;
  std::vector<RuleLine> rules;
  double log_likelihood = 0, penalty = 0, score = 0;
};

std::string Field(const std::string& token, const std::string& key) {
  EXPECT_EQ(token.rfind(key + "=", 0), 0u) << "expected " << key << "=..., found " << token;
  return token.substr(key.size() + 1);
}

Detail ReadDetail(const std::string& path) {
  Detail d;
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "EXP") {
      DetailLine e;
      std::string rule, ncover, outcome, changed, lik, loglik;
      ss >> e.index >> e.action >> rule >> ncover >> outcome >> changed >> lik >> loglik;
      const std::string r = Field(rule, "rule");
      e.rule = r == "default" ? -1 : std::stoi(r) - 1;
      e.num_covering = std::stoi(Field(ncover, "ncover"));
      const std::string o = Field(outcome, "outcome");
      e.outcome = o == "noise" ? -1 : std::stoi(o);
      e.changed = Field(changed, "changed") == "1";
      e.likelihood = std::stod(Field(lik, "lik"));
      e.log_likelihood = std::stod(Field(loglik, "loglik"));
      d.experiences.push_back(e);
    } else if (tag == "RULE") {
      RuleLine r;
      std::string index;
      ss >> index;
      r.file_index = index == "default" ? 0 : std::stoi(index);
      std::string token;
      while (ss >> token) {
        if (token.rfind("nlits=", 0) == 0) r.literals = std::stoi(token.substr(6));
        if (token.rfind("ncover=", 0) == 0) r.covers = std::stoi(token.substr(7));
      }
      d.rules.push_back(r);
    } else if (tag == "LOGLIK") {
      ss >> d.log_likelihood;
    } else if (tag == "PENALTY") {
      ss >> d.penalty;
    } else if (tag == "SCORE") {
      ss >> d.score;
    }
  }
  return d;
}

void ExpectRelativelyNear(double actual, double expected, double relative) {
  EXPECT_NEAR(actual, expected, std::fabs(expected) * relative) << "expected " << expected;
}

// Checks the score of a reference folder against libPRADA's figures and its detail file.
void CheckReference(const std::string& folder, const std::string& symbols, const std::string& data,
                    const ScoreParameters& p, double score, double log_likelihood, double penalty) {
  DataSet ds;
  ASSERT_NO_FATAL_FAILURE(Load(folder, symbols, data, &ds));
  ASSERT_OK_AND_ASSIGN(auto prepared, PrepareAll(ds.vocabulary, ds.file.experiences));
  const RuleSetScore s = ScoreRuleSet(ds.rules, prepared, p);
  ExpectRelativelyNear(s.score, score, 1e-6);
  EXPECT_NEAR(s.log_likelihood, log_likelihood, 1e-6);
  EXPECT_DOUBLE_EQ(s.penalty, penalty);
  EXPECT_DOUBLE_EQ(s.default_noise_probability, 0.5);  // the default rule covers nothing

  const Detail d = ReadDetail(DataPath(folder + "/libprada_score_detail.txt"));
  ExpectRelativelyNear(s.score, d.score, 1e-6);
  ASSERT_EQ(d.experiences.size(), prepared.size());
  ASSERT_EQ(s.experiences.size(), prepared.size());
  for (const DetailLine& want : d.experiences) {
    SCOPED_TRACE("experience " + std::to_string(want.index));
    const ExperienceScore& got = s.experiences[static_cast<size_t>(want.index)];
    EXPECT_EQ(ToString(ds.vocabulary, prepared[static_cast<size_t>(want.index)].action), want.action);
    EXPECT_EQ(got.rule, want.rule);
    EXPECT_EQ(got.num_covering, want.num_covering);
    EXPECT_EQ(got.outcome, want.outcome);
    EXPECT_EQ(prepared[static_cast<size_t>(want.index)].changed(), want.changed);
    ExpectRelativelyNear(got.likelihood, want.likelihood, 1e-6);  // printed with 7 digits
    EXPECT_NEAR(got.log_likelihood, want.log_likelihood, 1e-6);   // printed with 6 decimals
  }
  // Per rule: literal counts (the penalty's terms) and coverage.
  ASSERT_EQ(d.rules.size(), ds.rules.rules.size() + 1);
  for (const RuleLine& want : d.rules) {
    SCOPED_TRACE("rule " + std::to_string(want.file_index));
    if (want.file_index == 0) {
      EXPECT_EQ(s.covered_count.back(), want.covers);
      continue;
    }
    const size_t r = static_cast<size_t>(want.file_index - 1);
    EXPECT_EQ(ds.rules.rules[r].Penalty(), want.literals);
    EXPECT_EQ(s.covered_count[r], want.covers);
  }
}

TEST(ScoreTest, DesktopReferenceScore) {
  CheckReference("desktop", "symbols.dat", "data.dat", ScoreParameters{0.5, 1e-10, 1e-11},
                 -108.31685954593848, -103.316860, 5);
}

TEST(ScoreTest, ScaleReferenceScore) {
  CheckReference("scale", "scaleSymbols.dat", "scaleSamples.dat", ScoreParameters{0.5, 1e-8, 1e-9},
                 -485.36656704247264, -440.366567, 45);
}

TEST(ScoreTest, DefaultParametersAreLibPradasDemoValues) {
  const ScoreParameters p;
  EXPECT_EQ(p.alpha, 0.5);
  EXPECT_EQ(p.p_min, 1e-10);
  EXPECT_EQ(p.p_min_default, 1e-11);
}

TEST(ScoreTest, DefaultNoiseProbabilityIsTheClampedChangedFraction) {
  EXPECT_DOUBLE_EQ(DefaultNoiseProbability(1, 4), 0.25);
  EXPECT_DOUBLE_EQ(DefaultNoiseProbability(0, 4), kDefaultNoiseMin);
  EXPECT_DOUBLE_EQ(DefaultNoiseProbability(4, 4), kDefaultNoiseMax);
  EXPECT_DOUBLE_EQ(DefaultNoiseProbability(0.2, 10), 0.05);
  EXPECT_DOUBLE_EQ(DefaultNoiseProbability(0, 0), 0.5);
  EXPECT_EQ(kDefaultNoiseMin, 0.05);
  EXPECT_EQ(kDefaultNoiseMax, 0.95);
}

class DesktopScoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_NO_FATAL_FAILURE(Load("desktop", "symbols.dat", "data.dat", &ds_));
    ASSERT_OK_AND_ASSIGN(prepared_, PrepareAll(ds_.vocabulary, ds_.file.experiences));
  }
  DataSet ds_;
  std::vector<PreparedExperience> prepared_;
  ScoreParameters p_{0.5, 1e-10, 1e-11};
};

TEST_F(DesktopScoreTest, AnExperienceCoveredByTwoRulesFallsToTheDefaultRule) {
  // Rule 1 (grab(X) on(X Y) clear(X)) twice: its 14 experiences are covered twice.
  RuleSet twice = ds_.rules;
  twice.rules.push_back(twice.rules[1]);
  const RuleSetScore s = ScoreRuleSet(twice, prepared_, p_);
  const RuleSetScore once = ScoreRuleSet(ds_.rules, prepared_, p_);
  int moved = 0;
  for (size_t i = 0; i < prepared_.size(); ++i) {
    if (once.experiences[i].rule != 1) {
      EXPECT_EQ(s.experiences[i].rule, once.experiences[i].rule);
      EXPECT_EQ(s.experiences[i].likelihood, once.experiences[i].likelihood);
      continue;
    }
    ++moved;
    EXPECT_EQ(s.experiences[i].rule, -1);
    EXPECT_EQ(s.experiences[i].num_covering, 2);
    EXPECT_TRUE(prepared_[i].changed());
    // Every default experience changed: p_noise clamps to 0.95.
    EXPECT_DOUBLE_EQ(s.experiences[i].likelihood, 0.95 * p_.p_min_default);
  }
  EXPECT_EQ(moved, 14);
  EXPECT_DOUBLE_EQ(s.default_noise_probability, 0.95);
  EXPECT_EQ(s.covered_count.back(), 14);
  EXPECT_EQ(s.covered_count[1], 0);
  EXPECT_DOUBLE_EQ(s.penalty, once.penalty + 0.5 * ds_.rules.rules[1].Penalty());
}

TEST_F(DesktopScoreTest, EmptyRuleSetUsesTheDefaultRuleForEverything) {
  const RuleSetScore s = ScoreRuleSet(RuleSet{}, prepared_, p_);
  EXPECT_EQ(s.covered_count.size(), 1u);
  EXPECT_EQ(s.covered_count[0], 29);
  EXPECT_DOUBLE_EQ(s.penalty, 0);
  // All 29 desktop transitions change something.
  EXPECT_DOUBLE_EQ(s.default_noise_probability, 0.95);
  EXPECT_NEAR(s.score, 29 * std::log(0.95 * 1e-11), 1e-9);
}

TEST_F(DesktopScoreTest, WeightTwoScoresLikeTwoCopies) {
  for (const RuleSet& rules : {ds_.rules, RuleSet{}}) {
    for (size_t k : {size_t{0}, size_t{12}, size_t{13}}) {
      std::vector<Experience> weighted = ds_.file.experiences, copied = ds_.file.experiences;
      weighted[k].weight = 2;
      copied.push_back(copied[k]);
      ASSERT_OK_AND_ASSIGN(auto pw, PrepareAll(ds_.vocabulary, weighted));
      ASSERT_OK_AND_ASSIGN(auto pc, PrepareAll(ds_.vocabulary, copied));
      const RuleSetScore sw = ScoreRuleSet(rules, pw, p_);
      const RuleSetScore sc = ScoreRuleSet(rules, pc, p_);
      EXPECT_NEAR(sw.score, sc.score, 1e-9 * std::fabs(sc.score)) << k;
      EXPECT_NEAR(sw.log_likelihood, sc.log_likelihood, 1e-9 * std::fabs(sc.log_likelihood)) << k;
      EXPECT_DOUBLE_EQ(sw.default_noise_probability, sc.default_noise_probability);
      EXPECT_EQ(sw.covered_weight, sc.covered_weight) << k;  // weight 2 counts as two
    }
  }
}

TEST(ScoreTest, DefaultRuleWithWeightedUnchangedExperiences) {
  const Vocabulary v = testing::DeskVocabulary();
  const State a = testing::MustParseState(v, "block(11) on(11 10)");
  const State b = testing::MustParseState(v, "block(11) inhand(11)");
  const GroundAtom grab = testing::Atom(v, "grab", {11});
  // Three unchanged experiences of weight 1 and one changed of weight 2: p_noise = 2 / 5.
  std::vector<Experience> es = {{a, grab, a, 1}, {a, grab, a, 1}, {a, grab, a, 1}, {a, grab, b, 2}};
  ASSERT_OK_AND_ASSIGN(auto prepared, PrepareAll(v, es));
  const ScoreParameters p{0.5, 1e-8, 1e-9};
  const RuleSetScore s = ScoreRuleSet(RuleSet{}, prepared, p);
  EXPECT_DOUBLE_EQ(s.default_noise_probability, 0.4);
  EXPECT_DOUBLE_EQ(s.experiences[0].likelihood, 0.6 * 100 * 1e-9);  // p_nochange · 100 · p_min_default
  EXPECT_EQ(s.experiences[0].outcome, 0);
  EXPECT_DOUBLE_EQ(s.experiences[3].likelihood, 0.4 * 1e-9);  // p_noise · p_min_default
  EXPECT_EQ(s.experiences[3].outcome, -1);
  EXPECT_NEAR(s.log_likelihood, 3 * std::log(0.6e-7) + 2 * std::log(0.4e-9), 1e-9);
  EXPECT_DOUBLE_EQ(s.covered_weight[0], 5);
  EXPECT_EQ(s.covered_count[0], 4);
}

TEST(ScoreTest, RuleLikelihoodAddsEveryExplainingOutcomeAndTheNoiseTerm) {
  const Vocabulary v = testing::DeskVocabulary();
  // Outcomes 0 and 1 both explain (block(X) is a no-op); outcome 2 does not.
  const Rule r = testing::MustParseRule(
      v, "grab(X)", "on(X Y)",
      {"0.5 inhand(X) -on(X Y)", "0.3 block(X) inhand(X) -on(X Y)", "0.1 inhand(X)", "0.1 <noise>"});
  Experience e{testing::MustParseState(v, "block(11) on(11 10)"), testing::Atom(v, "grab", {11}),
               testing::MustParseState(v, "block(11) inhand(11)")};
  ASSERT_OK_AND_ASSIGN(PreparedExperience pe, Prepare(v, e));
  Binding b;
  ASSERT_TRUE(ContextMatcher(r).Covers(pe.pre, pe.action, &b));
  int first = -2;
  EXPECT_DOUBLE_EQ(RuleLikelihood(r, b, pe, 1e-10, &first), 0.8 + 0.1 * 1e-10);
  EXPECT_EQ(first, 0);
  // Only noise explains the reverse change.
  Experience back{e.post, testing::Atom(v, "grab", {11}), e.pre};
  back.pre.SetAtom(testing::Atom(v, "on", {11, 10}), true);  // so that the rule covers
  ASSERT_OK_AND_ASSIGN(PreparedExperience pb, Prepare(v, back));
  ASSERT_TRUE(ContextMatcher(r).Covers(pb.pre, pb.action, &b));
  EXPECT_DOUBLE_EQ(RuleLikelihood(r, b, pb, 1e-10, &first), 0.1 * 1e-10);
  EXPECT_EQ(first, -1);
}

TEST(ScoreTest, PrepareUnifiesObjectsAndCountsChanges) {
  const Vocabulary v = testing::DeskVocabulary();
  Experience e{testing::MustParseState(v, "block(11) on(11 10) size(11)=2"), testing::Atom(v, "grab", {12}),
               testing::MustParseState(v, "block(11) inhand(11) size(11)=3", {13})};
  e.weight = 3;
  ASSERT_OK_AND_ASSIGN(PreparedExperience p, Prepare(v, e));
  EXPECT_EQ(p.pre.objects(), (std::vector<ObjectId>{10, 11, 12, 13}));
  EXPECT_EQ(p.post.objects(), p.pre.objects());
  EXPECT_EQ(p.num_changes, 3u);  // -on(11 10), +inhand(11), size(11) 2 -> 3
  EXPECT_TRUE(p.changed());
  EXPECT_EQ(p.weight, 3);
  EXPECT_TRUE(p.pre.Holds(testing::Atom(v, "clear", {11})));         // derived in the pre-state
  EXPECT_FALSE(p.post.Holds(testing::Atom(v, "inhandNil", {})));     // primitives only after
  EXPECT_EQ(p.action, testing::Atom(v, "grab", {12}));
}

}  // namespace
}  // namespace rulelab
