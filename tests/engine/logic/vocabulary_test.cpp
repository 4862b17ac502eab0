// Tests for engine/logic/vocabulary.h: adding symbols, the checks on definitions, variable
// names and the derivation order.
#include "engine/logic/vocabulary.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace rulelab {
namespace {

Symbol Primitive(const std::string& name, int arity, SymbolRange range = SymbolRange::kBinary) {
  Symbol s;
  s.name = name;
  s.arity = arity;
  s.kind = SymbolKind::kPrimitive;
  s.range = range;
  return s;
}

DefinitionLiteral Lit(SymbolId symbol, std::initializer_list<int> vars, bool positive = true) {
  DefinitionLiteral l;
  l.symbol = symbol;
  l.arity = static_cast<uint8_t>(vars.size());
  int i = 0;
  for (int var : vars) l.vars[static_cast<size_t>(i++)] = static_cast<int8_t>(var);
  l.positive = positive;
  return l;
}

TEST(VocabularyTest, AddAndFind) {
  Vocabulary v;
  ASSERT_OK_AND_ASSIGN(SymbolId on, v.Add(Primitive("on", 2)));
  ASSERT_OK_AND_ASSIGN(SymbolId size, v.Add(Primitive("size", 1, SymbolRange::kIntegers)));
  EXPECT_EQ(v.size(), 2u);
  EXPECT_EQ(v.Find("on"), on);
  EXPECT_EQ(v.Find("size"), size);
  EXPECT_FALSE(v.Find("clear").has_value());
  EXPECT_TRUE(v.at(size).is_function());
  EXPECT_TRUE(v.at(on).is_predicate());
  EXPECT_TRUE(v.derivation_order().empty());
  EXPECT_EQ(v.PrimitiveSymbols(), (std::vector<SymbolId>{on, size}));
}

TEST(VocabularyTest, RejectsDuplicatesBadNamesAndArities) {
  Vocabulary v;
  ASSERT_OK(v.Add(Primitive("on", 2)));
  auto dup = v.Add(Primitive("on", 1));
  ASSERT_FALSE(dup.ok());
  EXPECT_NE(dup.error().message().find("defined twice"), std::string::npos);
  EXPECT_FALSE(v.Add(Primitive("", 1)).ok());
  EXPECT_FALSE(v.Add(Primitive("1abc", 1)).ok());
  EXPECT_FALSE(v.Add(Primitive("a b", 1)).ok());
  auto big = v.Add(Primitive("wide", kMaxArity + 1));
  ASSERT_FALSE(big.ok());
  EXPECT_EQ(big.error().code(), ErrorCode::kUnsupported);
  EXPECT_FALSE(v.Add(Primitive("neg", -1)).ok());
  Symbol action = Primitive("grab", 1, SymbolRange::kIntegers);
  action.kind = SymbolKind::kAction;
  EXPECT_FALSE(v.Add(action).ok());
  Symbol listed = Primitive("f", 1, SymbolRange::kIntegers);
  listed.range_values = {1, 2};
  EXPECT_FALSE(v.Add(listed).ok());
}

TEST(VocabularyTest, HandBuiltDefinitionEqualsParsedOne) {
  Vocabulary v;
  ASSERT_OK_AND_ASSIGN(SymbolId on, v.Add(Primitive("on", 2)));
  Symbol clear;
  clear.name = "clear";
  clear.arity = 1;
  clear.kind = SymbolKind::kConjunction;
  clear.definition.body = {Lit(on, {1, 0}, false)};
  clear.definition.quantifier = Quantifier::kAll;
  clear.definition.quantifier_written = true;
  clear.definition.num_vars = 2;  // X (the argument) and Y (free)
  ASSERT_OK_AND_ASSIGN(SymbolId id, v.Add(clear));
  const Vocabulary parsed =
      testing::MustParseSymbols("on 2 primitive binary\nclear 1 conjunction binary <-- All Y -on(Y X)\n");
  EXPECT_EQ(v, parsed);
  EXPECT_EQ(v.derivation_order(), (std::vector<SymbolId>{id}));
}

TEST(VocabularyTest, DefinitionsMustReferToEarlierSymbolsOfTheRightShape) {
  Vocabulary v;
  ASSERT_OK_AND_ASSIGN(SymbolId on, v.Add(Primitive("on", 2)));
  ASSERT_OK_AND_ASSIGN(SymbolId size, v.Add(Primitive("size", 1, SymbolRange::kIntegers)));
  auto derived = [](const std::string& name, int arity, SymbolKind kind, SymbolRange range) {
    Symbol s;
    s.name = name;
    s.arity = arity;
    s.kind = kind;
    s.range = range;
    s.definition.num_vars = arity + 1;
    return s;
  };
  Symbol later = derived("c1", 1, SymbolKind::kConjunction, SymbolRange::kBinary);
  later.definition.body = {Lit(static_cast<SymbolId>(v.size() + 3), {0})};
  EXPECT_FALSE(v.Add(later).ok());
  Symbol wrong_arity = derived("c2", 1, SymbolKind::kConjunction, SymbolRange::kBinary);
  wrong_arity.definition.body = {Lit(on, {0})};
  EXPECT_FALSE(v.Add(wrong_arity).ok());
  Symbol over_function = derived("c3", 1, SymbolKind::kConjunction, SymbolRange::kBinary);
  over_function.definition.body = {Lit(size, {0})};
  EXPECT_FALSE(v.Add(over_function).ok());
  Symbol bad_var = derived("c4", 1, SymbolKind::kConjunction, SymbolRange::kBinary);
  bad_var.definition.body = {Lit(on, {0, 7})};
  EXPECT_FALSE(v.Add(bad_var).ok());
  Symbol closure = derived("t", 1, SymbolKind::kTransClosure, SymbolRange::kBinary);
  closure.definition.base = on;
  EXPECT_FALSE(v.Add(closure).ok());  // arity 1
  Symbol sum = derived("s", 0, SymbolKind::kSum, SymbolRange::kIntegers);
  sum.definition.base = on;
  EXPECT_FALSE(v.Add(sum).ok());  // a predicate
  sum.definition.base = size;
  EXPECT_TRUE(v.Add(sum).ok());
  Symbol count = derived("n", 1, SymbolKind::kCount, SymbolRange::kIntegers);
  count.definition.num_vars = 1;
  count.definition.body = {Lit(on, {0, 0})};
  EXPECT_FALSE(v.Add(count).ok());  // nothing counted
  Symbol diff = derived("d", 1, SymbolKind::kFunctionDifference, SymbolRange::kIntegers);
  diff.definition.minuend = on;
  diff.definition.subtrahend = size;
  EXPECT_FALSE(v.Add(diff).ok());
}

TEST(VocabularyTest, VariableNames) {
  EXPECT_EQ(VariableName(0), "X");
  EXPECT_EQ(VariableName(5), "U");
  EXPECT_EQ(VariableName(6), "A");
  for (int var = 0; var < kMaxVariables; ++var) {
    EXPECT_EQ(ParseVariableName(VariableName(var)), var) << var;
  }
  EXPECT_FALSE(ParseVariableName("x").has_value());
  EXPECT_FALSE(ParseVariableName("65").has_value());
}

TEST(VocabularyTest, KindNamesRoundTrip) {
  for (SymbolKind k : {SymbolKind::kAction, SymbolKind::kPrimitive, SymbolKind::kConjunction,
                       SymbolKind::kTransClosure, SymbolKind::kCount, SymbolKind::kSum, SymbolKind::kAvg,
                       SymbolKind::kMax, SymbolKind::kFunctionDifference}) {
    EXPECT_EQ(ParseSymbolKind(SymbolKindName(k)), k);
  }
  EXPECT_FALSE(ParseSymbolKind("function_reward").has_value());
}

}  // namespace
}  // namespace rulelab
