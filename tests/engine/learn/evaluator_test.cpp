// The fast paths of rule evaluation and scoring against the slow, obviously correct ones.
#include "engine/learn/evaluator.h"

#include <gtest/gtest.h>

#include "engine/learn/hypothesis.h"
#include "engine/learn/learner.h"
#include "learn_test_support.h"

namespace rulelab::learn {
namespace {

using testing::DataPath;
using testing::LearnFixture;

bool SameCoverage(const RuleEvaluation& a, const RuleEvaluation& b) {
  if (a.covered.size() != b.covered.size()) return false;
  for (size_t k = 0; k < a.covered.size(); ++k) {
    if (a.covered[k].index != b.covered[k].index || !(a.covered[k].binding == b.covered[k].binding)) return false;
  }
  return true;
}

// Specialize() derives coverage from the parent; a fresh evaluator scanning all data must agree.
void CheckSpecializations(LearnFixture& f, const std::string& action, const std::string& context) {
  EvaluationPtr parent = f.Evaluate(action, context);
  ASSERT_TRUE(parent);
  const Vocabulary& v = f.vocabulary();
  PhaseProfile profile;
  RuleEvaluator reference(f.data(), f.evaluator().parameters(), &profile);
  std::vector<int> vars = RuleVariables(parent->rule);
  vars.push_back(FreshVariable(parent->rule));
  int checked = 0;
  for (size_t s = 0; s < v.size(); ++s) {
    const Symbol& sym = v.at(static_cast<SymbolId>(s));
    if (sym.is_action() || sym.is_function()) continue;
    ForEachVariableTuple(vars, sym.arity, [&](const std::vector<int>& tuple) {
      for (bool positive : {true, false}) {
        const Literal l = PredicateLiteral(static_cast<SymbolId>(s), tuple, positive);
        if (ContextHas(parent->rule, l)) continue;
        EvaluationPtr fast = f.evaluator().Specialize(*parent, l);
        EvaluationPtr slow = reference.Evaluate(WithLiteral(parent->rule, l));
        ASSERT_EQ(fast == nullptr, slow == nullptr) << ToString(v, l);
        if (!fast) continue;
        EXPECT_TRUE(SameCoverage(*fast, *slow)) << ToString(v, l);
        EXPECT_EQ(fast->rule, slow->rule);
        EXPECT_DOUBLE_EQ(fast->log_likelihood, slow->log_likelihood);
        ++checked;
      }
    });
  }
  EXPECT_GT(checked, 5);
}

TEST(RuleEvaluator, SpecializeAgreesWithAFullScanOnDesktop) {
  auto f = LearnFixture::FromFiles(DataPath("desktop/symbols.dat"), DataPath("desktop/data.dat"));
  CheckSpecializations(*f, "grab(X)", "");
  CheckSpecializations(*f, "puton(X)", "inhand(Y)");
  CheckSpecializations(*f, "grab(X)", "on(X Y) clear(X)");
}

TEST(RuleEvaluator, SpecializeAgreesWithAFullScanOnScale) {
  auto f = LearnFixture::FromFiles(DataPath("scale/scaleSymbols.dat"), DataPath("scale/scaleSamples.dat"));
  CheckSpecializations(*f, "puton(X)", "inhand(Y)");
  CheckSpecializations(*f, "grab(X)", "on(X Y)");
}

TEST(RuleEvaluator, CachedEvaluationsAreSharedAndRefreshedWhenDataGrows) {
  auto f = LearnFixture::FromFiles(DataPath("desktop/symbols.dat"), DataPath("desktop/data.dat"));
  EvaluationPtr a = f->Evaluate("grab(X)", "clear(X)");
  EvaluationPtr b = f->Evaluate("grab(X)", "clear(X)");
  EXPECT_EQ(a.get(), b.get());
  const size_t before = a->covered.size();
  ASSERT_OK_AND_ASSIGN(prada::ExperienceFile file, prada::ReadExperiences(f->vocabulary(), DataPath("desktop/data.dat")));
  f->Add(file.experiences[0]);  // a grab of a clear block, once more
  EvaluationPtr c = f->evaluator().Refresh(a);
  EXPECT_EQ(c->scanned, f->data().size());
  EXPECT_EQ(c->covered.size(), before + 1);  // experience 0 is a grab of a clear block
}

TEST(Hypothesis, DecomposedScoreEqualsTheReferenceScore) {
  for (const auto& [symbols, data, p_min, p_min_default] :
       {std::tuple{"desktop/symbols.dat", "desktop/data.dat", 1e-10, 1e-11},
        std::tuple{"scale/scaleSymbols.dat", "scale/scaleSamples.dat", 1e-8, 1e-9}}) {
    ASSERT_OK_AND_ASSIGN(Vocabulary v, prada::ReadSymbols(DataPath(symbols)));
    ASSERT_OK_AND_ASSIGN(prada::ExperienceFile file, prada::ReadExperiences(v, DataPath(data)));
    LearnerParameters p;
    p.score.p_min = p_min;
    p.score.p_min_default = p_min_default;
    Learner learner(v, p);
    ASSERT_OK(learner.Fit(file.experiences));
    ASSERT_OK_AND_ASSIGN(auto prepared, PrepareAll(v, file.experiences));
    const RuleSetScore reference = ScoreRuleSet(learner.rules(), prepared, p.score);
    EXPECT_NEAR(learner.score(), reference.score, 1e-9 * std::fabs(reference.score)) << symbols;
    EXPECT_DOUBLE_EQ(learner.rules().default_noise_probability, reference.default_noise_probability);
  }
}

TEST(Hypothesis, OverlappingRulesSendSharedExperiencesToTheDefaultRule) {
  auto f = LearnFixture::FromFiles(DataPath("desktop/symbols.dat"), DataPath("desktop/data.dat"));
  // Both rules cover every clear grab; the reference scorer sends those to the default rule.
  const Hypothesis h({f->Evaluate("grab(X)", "clear(X)"), f->Evaluate("grab(X)", "on(X Y)"),
                      f->Evaluate("puton(X)", "inhand(Y)")});
  ASSERT_TRUE(h.HasOverlaps());
  ASSERT_OK_AND_ASSIGN(prada::ExperienceFile file, prada::ReadExperiences(f->vocabulary(), DataPath("desktop/data.dat")));
  ASSERT_OK_AND_ASSIGN(auto prepared, PrepareAll(f->vocabulary(), file.experiences));
  const RuleSetScore reference = ScoreRuleSet(h.ToRuleSet(f->data()), prepared, f->score());
  EXPECT_NEAR(h.Score(f->data(), f->score()), reference.score, 1e-9 * std::fabs(reference.score));
}

}  // namespace
}  // namespace rulelab::learn
