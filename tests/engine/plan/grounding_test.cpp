// Ground rules against the learner's coverage (engine/plan/grounding.h, belief.h): on every
// (state, action) of the reference data sets, the ground rule that uniquely covers an action —
// decided on facts and on the belief of the state — is the rule ContextMatcher picks, with the
// same binding; the belief of a state derives exactly what Facts derives; and one factored-
// frontier step from a state gives exactly the marginals of Predict's distribution.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/tuples.h"
#include "engine/learn/learner.h"
#include "engine/logic/prediction.h"
#include "engine/plan/belief.h"
#include "plan_test_support.h"

namespace rulelab::plan {
namespace {

struct DataSet {
  std::string name;
  std::shared_ptr<const Vocabulary> vocabulary;
  std::vector<RuleSet> rule_sets;
  std::vector<Experience> experiences;
  // Every how many experiences coverage and the belief tests look at: the scale data's 20
  // objects make its tables and its ground models large, so it is sampled.
  size_t coverage_stride = 1;
  size_t stride = 1;
};

DataSet LoadLibprada(const std::string& name, const std::string& symbols, const std::string& data,
                     std::initializer_list<const char*> rules) {
  DataSet d;
  d.name = name;
  auto v = prada::ReadSymbols(testing::DataPath(symbols));
  EXPECT_TRUE(v.ok());
  d.vocabulary = std::make_shared<const Vocabulary>(std::move(v).value());
  auto e = prada::ReadExperiences(*d.vocabulary, testing::DataPath(data));
  EXPECT_TRUE(e.ok()) << e.error().message();
  d.experiences = e.value().experiences;
  for (const char* r : rules) {
    auto rs = prada::ReadRules(*d.vocabulary, testing::DataPath(r));
    EXPECT_TRUE(rs.ok()) << rs.error().message();
    d.rule_sets.push_back(rs.value());
  }
  return d;
}

// The desk data with libPRADA's learned rules and the demo's rules; the scale data (functions,
// comparisons, counts) with its rules; the slippery world with its true rules and with rules
// learned from its experiences (overlapping rules, default-rule cases).
std::vector<DataSet> LoadDataSets() {
  std::vector<DataSet> out;
  out.push_back(LoadLibprada("desktop", "desktop/symbols.dat", "desktop/data.dat",
                             {"desktop/libprada_learned_rules.dat", "desktop/plan_rules.dat"}));
  out.push_back(LoadLibprada("scale", "scale/scaleSymbols.dat", "scale/scaleSamples.dat",
                             {"scale/libprada_learned_rules.dat", "scale/rules.dat"}));
  out.back().coverage_stride = 2;
  out.back().stride = 16;
  DataSet s;
  s.name = "slippery";
  const RulesWorldDescription world = testing::SlipperyWorld();
  s.vocabulary = world.vocabulary;
  s.experiences = testing::SlipperyExperiences(150, 7);
  s.rule_sets.push_back(world.rules);
  learn::Learner learner(*s.vocabulary, learn::LearnerParameters{});
  EXPECT_TRUE(learner.Fit(s.experiences).ok());
  s.rule_sets.push_back(learner.rules());
  s.stride = 5;
  out.push_back(std::move(s));
  return out;
}

// Loaded once for all tests of this file.
const std::vector<DataSet>& DataSets() {
  static const std::vector<DataSet>* sets = new std::vector<DataSet>(LoadDataSets());
  return *sets;
}

// The state an experience's action is taken in, with the action's objects (as Predict does).
State PreState(const Experience& e) {
  State s = e.pre;
  for (int i = 0; i < e.action.arity; ++i) s.AddObject(e.action.args[static_cast<size_t>(i)]);
  return s;
}

TEST(Grounding, CoverageAgreesWithTheLearnerOnEveryStateAndAction) {
  size_t checked = 0, covered = 0;
  for (const DataSet& d : DataSets()) {
    const Vocabulary& v = *d.vocabulary;
    for (size_t r = 0; r < d.rule_sets.size(); ++r) {
      const RuleSet& rules = d.rule_sets[r];
      GroundingCache cache;
      for (size_t i = 0; i < d.experiences.size(); i += d.coverage_stride) {
        const State pre = PreState(d.experiences[i]);
        ASSERT_OK_AND_ASSIGN(auto model, cache.Get(v, rules, pre));
        ASSERT_OK_AND_ASSIGN(Facts facts, Facts::Derive(v, pre));
        const BeliefProgram program(*model, Task{});
        const Belief belief = program.FromState(pre);
        std::vector<double> apply;
        for (size_t a = 0; a < model->actions().size(); ++a) {
          const GroundAction& action = model->actions()[a];
          const std::string where = d.name + " rules " + std::to_string(r) + " experience " + std::to_string(i) +
                                    " action " + ToString(v, action.atom);
          const int g = model->CoveringRule(facts, static_cast<int>(a));
          const Prediction p = Predict(rules, pre, facts, action.atom);
          ++checked;
          if (g < 0) {
            EXPECT_EQ(p.rule, -1) << where;
          } else {
            ++covered;
            const GroundRule& gr = model->rules()[static_cast<size_t>(g)];
            ASSERT_EQ(gr.rule, p.rule) << where;
            // The same binding: the rule's outcomes produce the predicted successors.
            const Rule& rule = rules.rules[static_cast<size_t>(gr.rule)];
            for (const Outcome& o : rule.outcomes) {
              EXPECT_TRUE(p.Contains(ApplyOutcome(pre, facts, o, gr.binding))) << where;
            }
          }
          // The belief of the state gives the covering ground rule probability 1, the rest 0.
          RuleProbabilities(*model, static_cast<int>(a), belief, 0.03, apply);
          for (size_t k = 0; k < action.ground_rules.size(); ++k) {
            EXPECT_EQ(apply[k], static_cast<int>(action.ground_rules[k]) == g ? 1.0 : 0.0) << where;
          }
        }
        // An action without ground rules always falls to the default rule.
        if (model->FindAction(d.experiences[i].action) < 0) {
          EXPECT_EQ(Predict(rules, pre, facts, d.experiences[i].action).rule, -1) << d.name << " experience " << i;
        }
      }
      EXPECT_GT(cache.hits(), 0u) << d.name;  // states with the same static facts share a grounding
    }
  }
  EXPECT_GT(checked, 10000u);
  EXPECT_GT(covered, 1000u);
}

TEST(Grounding, CacheKeysOnStaticFactsAndRules) {
  const auto p = testing::LibpradaDemo();
  GroundingCache cache;
  ASSERT_OK_AND_ASSIGN(auto a, cache.Get(p.v(), p.rules, p.state));
  State moved = p.state;  // a fluent change: the same grounding
  moved.SetAtom(GroundAtom(*p.v().Find("inhand"), {69}), true);
  ASSERT_OK_AND_ASSIGN(auto b, cache.Get(p.v(), p.rules, moved));
  EXPECT_EQ(a.get(), b.get());
  State other = p.state;  // a static change (ball 65 becomes a block): grounded again
  other.SetAtom(GroundAtom(*p.v().Find("block"), {65}), true);
  ASSERT_OK_AND_ASSIGN(auto c, cache.Get(p.v(), p.rules, other));
  EXPECT_NE(a.get(), c.get());
  RuleSet fewer = p.rules;
  fewer.rules.pop_back();
  ASSERT_OK_AND_ASSIGN(auto d, cache.Get(p.v(), fewer, p.state));
  EXPECT_NE(a.get(), d.get());
  EXPECT_EQ(cache.hits(), 1u);
  EXPECT_EQ(cache.misses(), 3u);
}

TEST(Grounding, LibpradaDemoGroundsLikeLibprada) {
  // libPRADA reports 106 ground rules and 14 ground actions for the demo, counting its
  // default and do-nothing rules and the do-nothing action, which rulelab does not add.
  const auto p = testing::LibpradaDemo();
  ASSERT_OK_AND_ASSIGN(GroundModel m, GroundModel::Build(p.v(), p.rules, p.state));
  EXPECT_EQ(m.rules().size(), 104u);
  EXPECT_EQ(m.actions().size(), 13u);
  for (const GroundRule& g : m.rules()) {
    const GroundAtom& a = m.actions()[static_cast<size_t>(g.action)].atom;
    // A deictic reference never binds an action argument.
    for (int var : p.rules.rules[static_cast<size_t>(g.rule)].DeicticReferences()) {
      EXPECT_NE(m.objects()[static_cast<size_t>(g.binding.object[static_cast<size_t>(var)])], a.args[0]);
    }
  }
}

TEST(Belief, DerivesWhatFactsDerive) {
  for (const DataSet& d : DataSets()) {
    const Vocabulary& v = *d.vocabulary;
    for (size_t i = 0; i < d.experiences.size(); i += d.stride) {
      const State pre = PreState(d.experiences[i]);
      ASSERT_OK_AND_ASSIGN(GroundModel m, GroundModel::Build(v, d.rule_sets[0], pre));
      ASSERT_OK_AND_ASSIGN(Facts facts, Facts::Derive(v, pre));
      const BeliefProgram program(m, Task{}, BeliefProgram::Scope::kAll);
      const Belief b = program.FromState(pre);
      for (SymbolId s : v.derivation_order()) {
        const TableLayout& t = m.table(s);
        ForEachTuple(m.num_objects(), t.arity, [&](const int* idx) {
          const uint32_t k = m.Index(s, idx);
          if (t.function) {
            const double* value = facts.Value(s, idx);
            EXPECT_EQ(b[t.defined + (k - t.base)], value ? 1.0 : 0.0) << d.name << " " << v.at(s).name;
            if (value) {
              EXPECT_EQ(b[k], *value) << d.name << " " << v.at(s).name;
            }
          } else {
            EXPECT_EQ(b[k], facts.Holds(s, idx) ? 1.0 : 0.0) << d.name << " " << v.at(s).name << " experience " << i;
          }
        });
      }
    }
  }
}

TEST(Belief, OneStepFromAStateIsThePredictedDistribution) {
  for (const DataSet& d : DataSets()) {
    const Vocabulary& v = *d.vocabulary;
    for (const RuleSet& rules : d.rule_sets) {
      for (size_t i = 0; i < d.experiences.size(); i += 2 * d.stride) {
        const State pre = PreState(d.experiences[i]);
        ASSERT_OK_AND_ASSIGN(GroundModel m, GroundModel::Build(v, rules, pre));
        ASSERT_OK_AND_ASSIGN(Facts facts, Facts::Derive(v, pre));
        const BeliefProgram program(m, Task{});
        const Belief b = program.FromState(pre);
        Belief next;
        std::vector<double> apply;
        for (size_t a = 0; a < m.actions().size(); ++a) {
          RuleProbabilities(m, static_cast<int>(a), b, 0.03, apply);
          Propagate(m, static_cast<int>(a), apply, b, next);
          const Prediction p = Predict(rules, pre, facts, m.actions()[a].atom);
          // Noise changes nothing in the belief: its mass stays on the pre-state.
          for (SymbolId s : v.PrimitiveSymbols()) {
            const TableLayout& t = m.table(s);
            ForEachTuple(m.num_objects(), t.arity, [&](const int* idx) {
              GroundAtom atom;
              atom.symbol = s;
              atom.arity = static_cast<uint8_t>(t.arity);
              for (int j = 0; j < t.arity; ++j) atom.args[static_cast<size_t>(j)] = m.objects()[static_cast<size_t>(idx[j])];
              double expected = 0;
              bool all_defined = true;
              auto add = [&](const State& s2, double q) {
                if (t.function) {
                  const double* val = s2.Value(atom);
                  all_defined = all_defined && val;
                  expected += q * (val ? *val : 0);
                } else {
                  expected += q * (s2.Holds(atom) ? 1 : 0);
                }
              };
              double listed = 0;
              for (const auto& [s2, q] : p.successors) {
                add(s2, q);
                listed += q;
              }
              add(pre, 1 - listed);  // the noise outcome's mass, however the file rounded it
              const uint32_t k = m.Index(s, idx);
              if (!t.function || all_defined) {
                EXPECT_NEAR(next[k], expected, 1e-12) << d.name << " " << ToString(v, m.actions()[a].atom) << " "
                                                      << ToString(v, atom);
              }
            });
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace rulelab::plan
