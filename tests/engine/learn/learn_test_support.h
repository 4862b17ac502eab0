// Fixtures for the learner tests: a dataset with its evaluator, and ways to find a rule among
// an operator's candidates by how it is written.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/learn/operators.h"
#include "engine/learn/rule_edit.h"
#include "test_support.h"

namespace rulelab::testing {

// A vocabulary, a dataset over it, and the evaluator and context the operators need.
class LearnFixture {
 public:
  explicit LearnFixture(Vocabulary v) : vocabulary_(std::make_unique<Vocabulary>(std::move(v))) { Reset(); }

  // Loads a libPRADA symbols and data file pair.
  static std::unique_ptr<LearnFixture> FromFiles(const std::string& symbols, const std::string& data) {
    auto v = prada::ReadSymbols(symbols);
    EXPECT_TRUE(v.ok()) << v.error().message();
    auto fixture = std::make_unique<LearnFixture>(std::move(v).value());
    auto file = prada::ReadExperiences(fixture->vocabulary(), data);
    EXPECT_TRUE(file.ok()) << file.error().message();
    for (const auto& e : file.value().experiences) fixture->Add(e);
    return fixture;
  }

  const Vocabulary& vocabulary() const { return *vocabulary_; }
  learn::Dataset& data() { return *data_; }
  learn::RuleEvaluator& evaluator() { return *evaluator_; }
  learn::SearchContext& context() { return *context_; }
  ScoreParameters& score() { return score_; }
  learn::OperatorParameters& parameters() { return parameters_; }

  void Add(const Experience& e) {
    const Status s = data_->Add(e);
    EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message());
  }
  // The evaluation of a rule given as text; fails the test when it covers nothing.
  learn::EvaluationPtr Evaluate(const std::string& action, const std::string& context) {
    Rule r = MustParseRule(*vocabulary_, action, context, {"1 <noise>"});
    learn::EvaluationPtr e = evaluator_->Evaluate(r);
    EXPECT_TRUE(e) << action << " : " << context << " covers nothing";
    return e;
  }

  void Reset() {
    data_ = std::make_unique<learn::Dataset>(*vocabulary_);
    learn::OutcomeParameters op;
    op.alpha = score_.alpha;
    op.p_min = score_.p_min;
    evaluator_ = std::make_unique<learn::RuleEvaluator>(*data_, op, &profile_);
    context_ = std::make_unique<learn::SearchContext>(learn::SearchContext{*data_, *evaluator_, score_, parameters_});
  }

 private:
  std::unique_ptr<Vocabulary> vocabulary_;
  ScoreParameters score_;
  learn::OperatorParameters parameters_;
  learn::PhaseProfile profile_;
  std::unique_ptr<learn::Dataset> data_;
  std::unique_ptr<learn::RuleEvaluator> evaluator_;
  std::unique_ptr<learn::SearchContext> context_;
};

// "grab(X) : on(X Y) clear(X)" for a rule's action and context.
inline std::string ContextText(const Vocabulary& v, const Rule& r) {
  return ToString(v, r.action) + " : " + (r.context.empty() ? "--" : ToString(v, r.context));
}

// The context texts of every rule each candidate adds, one string per candidate
// ("a | b" when it adds two rules; "drop k" for a dropped rule).
inline std::vector<std::string> CandidateTexts(const Vocabulary& v, const std::vector<learn::Candidate>& cs) {
  std::vector<std::string> out;
  for (const auto& c : cs) {
    std::string s = c.drop >= 0 ? "drop " + std::to_string(c.drop) : "";
    for (const auto& r : c.add) s += (s.empty() ? "" : " | ") + ContextText(v, r->rule);
    out.push_back(s);
  }
  return out;
}

inline bool Contains(const std::vector<std::string>& texts, const std::string& text) {
  for (const auto& t : texts) {
    if (t == text) return true;
  }
  return false;
}

}  // namespace rulelab::testing
