// Tests for engine/logic/rule.h: terms, deictic references, the penalty, canonical order,
// validation and the thesis's notation.
#include "engine/logic/rule.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace rulelab {
namespace {

using testing::MustParseRule;
using testing::Sym;

class RuleTest : public ::testing::Test {
 protected:
  Vocabulary v_ = testing::DeskVocabulary();

  Literal Lit(const std::string& name, std::initializer_list<Term> args, Relation r = Relation::kTrue,
              double value = 0) const {
    Literal l;
    l.symbol = Sym(v_, name);
    l.arity = static_cast<uint8_t>(args.size());
    std::copy(args.begin(), args.end(), l.args.begin());
    l.relation = r;
    l.value = value;
    return l;
  }
  static Term X() { return Term::Var(0); }
  static Term Y() { return Term::Var(1); }
  static Term Z() { return Term::Var(2); }

  // grab(X) on(X Y) -> 0.8 inhand(X) -on(X Y), 0.2 noise.
  Rule Grab() const {
    Rule r;
    r.action = Lit("grab", {X()});
    r.context = {Lit("on", {X(), Y()})};
    r.outcomes = {{{Lit("inhand", {X()}), Lit("on", {X(), Y()}, Relation::kFalse)}, 0.8}};
    r.noise_probability = 0.2;
    return r;
  }
  std::string ValidationError(const Rule& r) const {
    const Status s = ValidateRule(v_, r);
    return s.ok() ? std::string("ok") : s.error().message();
  }
};

TEST_F(RuleTest, Terms) {
  EXPECT_TRUE(Term::Var(0).is_var());
  EXPECT_EQ(Term::Var(3).var(), 3);
  EXPECT_FALSE(Term::Object(65).is_var());
  EXPECT_EQ(Term::Object(65).object(), 65);
  EXPECT_NE(Term::Var(0), Term::Object(0));
  EXPECT_EQ(ToString(v_, Term::Var(1)), "Y");
  EXPECT_EQ(ToString(v_, Term::Object(60)), "60");
}

TEST_F(RuleTest, VariablesReferencesAndPenalty) {
  Rule r = Grab();
  r.context.push_back(Lit("size", {Z()}, Relation::kLessEqual, 2));
  r.context.push_back(Lit("block", {Term::Object(60)}));
  EXPECT_EQ(r.NumVariables(), 3);
  EXPECT_EQ(r.DeicticReferences(), (std::vector<int>{1, 2}));  // sorted; X is the action's
  EXPECT_EQ(r.Penalty(), 3 + 2);                              // 3 context + 2 outcome literals
  Rule empty;
  empty.action = Lit("grab", {X()});
  empty.noise_probability = 1;
  EXPECT_EQ(empty.Penalty(), 0);
  EXPECT_TRUE(empty.DeicticReferences().empty());
}

TEST_F(RuleTest, CanonicalizeOrdersPositivesFunctionsNegativesAndRemovesDuplicates) {
  Rule r = Grab();
  r.context = {Lit("clear", {X()}, Relation::kFalse), Lit("size", {X()}, Relation::kEqual, 3),
               Lit("on", {X(), Y()}), Lit("block", {Y()}), Lit("on", {X(), Y()})};
  r.outcomes[0].changes = {Lit("on", {X(), Y()}, Relation::kFalse), Lit("inhand", {X()}), Lit("inhand", {X()})};
  Canonicalize(r);
  EXPECT_EQ(ToString(v_, r.context), "block(Y) on(X Y) size(X)=3 -clear(X)");
  EXPECT_EQ(ToString(v_, r.outcomes[0].changes), "inhand(X) -on(X Y)");
  Rule again = r;
  std::reverse(again.context.begin(), again.context.end());
  Canonicalize(again);
  EXPECT_EQ(again, r);
}

TEST_F(RuleTest, LiteralNotation) {
  EXPECT_EQ(ToString(v_, Lit("on", {X(), Term::Object(60)}, Relation::kFalse)), "-on(X 60)");
  EXPECT_EQ(ToString(v_, Lit("size", {Y()}, Relation::kLessEqual, 2)), "size(Y)<=2");
  EXPECT_EQ(ToString(v_, Lit("size", {Y()}, Relation::kLess, 2)), "size(Y)<2");
  EXPECT_EQ(ToString(v_, Lit("size", {Y()}, Relation::kGreater, -2)), "size(Y)>-2");
  EXPECT_EQ(ToString(v_, Lit("size", {Y()}, Relation::kGreaterEqual, 1.5)), "size(Y)>=1.5");
  EXPECT_EQ(ToString(v_, Lit("size", {Y()}, Relation::kAnyValue)), "size(Y)=?");
  EXPECT_EQ(ToString(v_, Lit("size", {Y()}, Relation::kIncrement, -1)), "size(Y)+=-1");
  EXPECT_EQ(ToString(v_, Lit("inhandNil", {})), "inhandNil()");
}

TEST_F(RuleTest, IsComparison) {
  for (Relation r : {Relation::kEqual, Relation::kLess, Relation::kLessEqual, Relation::kGreater,
                     Relation::kGreaterEqual, Relation::kAnyValue}) {
    EXPECT_TRUE(IsComparison(r));
  }
  for (Relation r : {Relation::kTrue, Relation::kFalse, Relation::kIncrement}) EXPECT_FALSE(IsComparison(r));
}

TEST_F(RuleTest, ValidRuleValidates) {
  EXPECT_EQ(ValidationError(Grab()), "ok");
  Rule with_functions = Grab();
  with_functions.context.push_back(Lit("size", {Y()}, Relation::kAnyValue));
  with_functions.outcomes[0].changes.push_back(Lit("size", {Y()}, Relation::kIncrement, 1));
  with_functions.outcomes[0].changes.push_back(Lit("level", {X()}, Relation::kEqual, 2));
  EXPECT_EQ(ValidationError(with_functions), "ok");
}

TEST_F(RuleTest, ValidateRejectsEachClassOfMistake) {
  auto expect_error = [&](Rule r, const std::string& fragment) {
    const std::string e = ValidationError(r);
    EXPECT_NE(e.find(fragment), std::string::npos) << "expected '" << fragment << "', got '" << e << "'";
  };
  Rule r = Grab();
  r.action = Lit("block", {X()});
  expect_error(r, "'block' is not an action symbol");
  r = Grab();
  r.action.relation = Relation::kFalse;
  expect_error(r, "plain atom");
  r = Grab();
  r.context.push_back(Lit("puton", {X()}));
  expect_error(r, "action 'puton' used in a context");
  r = Grab();
  r.context.push_back(Lit("on", {X(), Y()}, Relation::kLess, 3));
  expect_error(r, "cannot be compared");
  r = Grab();
  r.context.push_back(Lit("size", {X()}));
  expect_error(r, "a context compares function 'size'");
  r = Grab();
  r.context.push_back(Lit("size", {X()}, Relation::kIncrement, 1));
  expect_error(r, "a context compares function 'size'");
  r = Grab();
  r.context.push_back(Lit("on", {X()}));
  expect_error(r, "'on' takes 2 arguments, not 1");
  r = Grab();
  r.outcomes[0].changes.push_back(Lit("clear", {X()}));
  expect_error(r, "changes conjunction symbol 'clear'");
  r = Grab();
  r.outcomes[0].changes.push_back(Lit("size", {X()}, Relation::kLess, 2));
  expect_error(r, "a function is set with '='");
  r = Grab();
  r.outcomes[0].changes.push_back(Lit("inhand", {X()}, Relation::kEqual, 2));
  expect_error(r, "takes no value");
  r = Grab();
  r.outcomes[0].changes.push_back(Lit("on", {Y(), Z()}));
  expect_error(r, "outcome variable Z in 'on(Y Z)' is bound by neither the action nor the context");
  r = Grab();
  r.outcomes[0].probability = 1.5;
  expect_error(r, "outcome probability 1.5 is not in [0, 1]");
  r = Grab();
  r.noise_probability = -0.1;
  expect_error(r, "noise probability -0.1 is not in [0, 1]");
  r = Grab();
  r.noise_probability = 0.3;
  expect_error(r, "outcome probabilities sum to 1.1, not 1");
  r = Grab();
  r.context[0].symbol = static_cast<SymbolId>(v_.size());
  expect_error(r, "unknown symbol id");
  r = Grab();
  r.context[0].args[1] = Term::Var(kMaxVariables);
  expect_error(r, "too many variables");
}

TEST_F(RuleTest, ProbabilityToleranceIsAParameter) {
  Rule r = Grab();
  r.noise_probability = 0.2001;
  EXPECT_FALSE(ValidateRule(v_, r).ok());
  EXPECT_TRUE(ValidateRule(v_, r, 1e-3).ok());
}

TEST_F(RuleTest, ParsedRuleEqualsHandBuiltRule) {
  EXPECT_EQ(MustParseRule(v_, "grab(X)", "on(X Y)", {"0.8 -on(X Y) inhand(X)", "0.2 <noise>"}), Grab());
}

}  // namespace
}  // namespace rulelab
