// Tests for engine/formats/prada_symbols.h: reading libPRADA's symbols files, writing them
// back, and one test per class of error (each message names the file, the line and the
// problem).
#include "engine/formats/prada_symbols.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace rulelab::prada {
namespace {

using testing::DataPath;
using testing::Sym;

TEST(PradaSymbolsTest, ReadsDesktopSymbols) {
  ASSERT_OK_AND_ASSIGN(Vocabulary v, ReadSymbols(DataPath("desktop/symbols.dat")));
  ASSERT_EQ(v.size(), 16u);
  EXPECT_EQ(v.ActionSymbols().size(), 2u);
  EXPECT_EQ(v.PrimitiveSymbols().size(), 8u);
  const Symbol& size = v.at(Sym(v, "size"));
  EXPECT_EQ(size.kind, SymbolKind::kPrimitive);
  EXPECT_EQ(size.range, SymbolRange::kIntegers);
  const Symbol& clear = v.at(Sym(v, "clear"));
  EXPECT_EQ(clear.kind, SymbolKind::kConjunction);
  EXPECT_EQ(clear.definition.quantifier, Quantifier::kAll);
  EXPECT_EQ(clear.definition.num_vars, 2);
  ASSERT_EQ(clear.definition.body.size(), 1u);
  EXPECT_FALSE(clear.definition.body[0].positive);
  EXPECT_EQ(clear.definition.body[0].symbol, Sym(v, "on"));
  EXPECT_EQ(clear.definition.body[0].vars[0], 1);  // -on(Y X)
  EXPECT_EQ(clear.definition.body[0].vars[1], 0);
  const Symbol& an = v.at(Sym(v, "aboveNotable"));
  EXPECT_EQ(an.definition.quantifier, Quantifier::kExists);  // libPRADA's default
  EXPECT_FALSE(an.definition.quantifier_written);
  EXPECT_EQ(v.at(Sym(v, "above")).definition.base, Sym(v, "on"));
  EXPECT_EQ(v.at(Sym(v, "sum_height")).definition.base, Sym(v, "height"));
  EXPECT_EQ(v.at(Sym(v, "height")).kind, SymbolKind::kCount);
  EXPECT_EQ(v.derivation_order().size(), 6u);
  EXPECT_EQ(WriteDefinition(v, clear), "All Y -on(Y X)");
  EXPECT_EQ(WriteDefinition(v, v.at(Sym(v, "height"))), "Num Y aboveNotable(X Y)");
  EXPECT_EQ(WriteDefinition(v, v.at(Sym(v, "above"))), "+ on");
  EXPECT_EQ(WriteDefinition(v, v.at(Sym(v, "sum_height"))), "Sum height");
  EXPECT_EQ(WriteDefinition(v, an), "above(X Y) -table(Y)");
}

TEST(PradaSymbolsTest, ReadsScaleSymbolsWithCrlfAndComments) {
  ASSERT_OK_AND_ASSIGN(Vocabulary v, ReadSymbols(DataPath("scale/scaleSymbols.dat")));
  EXPECT_EQ(v.size(), 23u);  // 28 lines, 5 commented out
  EXPECT_FALSE(v.Find("upright").has_value());
  EXPECT_FALSE(v.Find("height").has_value());
  const Symbol& size = v.at(Sym(v, "size"));
  EXPECT_EQ(size.range, SymbolRange::kIntegerSet);
  EXPECT_EQ(size.range_values, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(v.at(Sym(v, "scaleBalance")).range_values, (std::vector<int>{1, 2, 3, 4, 5}));
  const Symbol& diff = v.at(Sym(v, "scaleTowerDiff"));
  EXPECT_EQ(diff.kind, SymbolKind::kFunctionDifference);
  EXPECT_EQ(diff.definition.subtrahend, Sym(v, "numAbove"));
  EXPECT_EQ(diff.definition.minuend, Sym(v, "numAbove"));
  EXPECT_EQ(diff.definition.subtrahend_var, 1);
  EXPECT_EQ(diff.definition.minuend_var, 2);
  EXPECT_EQ(diff.definition.body.size(), 2u);
  EXPECT_EQ(WriteDefinition(v, diff), "numAbove(Y) numAbove(Z) scalePart1(Y X) scalePart2(Z X)");
  EXPECT_EQ(v.at(Sym(v, "aboveScalePart1")).definition.num_vars, 3);
}

// Write, read, write again: equal vocabularies and equal text.
void ExpectRoundTrip(const Vocabulary& v) {
  const std::string text = WriteSymbols(v);
  ASSERT_OK_AND_ASSIGN(Vocabulary again, ParseSymbols(text, "written.dat"));
  EXPECT_EQ(again, v) << text;
  EXPECT_EQ(WriteSymbols(again), text);
}

TEST(PradaSymbolsTest, RoundTrips) {
  ASSERT_OK_AND_ASSIGN(Vocabulary desktop, ReadSymbols(DataPath("desktop/symbols.dat")));
  ExpectRoundTrip(desktop);
  ASSERT_OK_AND_ASSIGN(Vocabulary scale, ReadSymbols(DataPath("scale/scaleSymbols.dat")));
  ExpectRoundTrip(scale);
  ExpectRoundTrip(testing::DeskVocabulary());
  ExpectRoundTrip(testing::MustParseSymbols(
      "size 1 primitive integer_set []\nf 1 primitive integers\n"
      "avg_f 0 avg integers <-- Avg f\nmax_f 0 max integers <-- Max f\n"
      "on 2 primitive binary\nc 1 conjunction binary <-- E Y Z on(X Y) on(Y Z)\n"
      "n 1 count integers <-- Num Y Z on(X Y) on(Y Z)\n"));
}

TEST(PradaSymbolsTest, QuantifierSpellingsAndIntegerSetLists) {
  const Vocabulary v = testing::MustParseSymbols(
      "# a comment\n\n   # an indented comment\n"
      "on 2 primitive binary\n"
      "a 1 conjunction binary <-- Ex Y on(X Y)\n"
      "b 1 conjunction binary <-- E Y on(X Y)\n"
      "c 1 conjunction binary <-- on(X Y)\n"
      "d 1 primitive integer_set [1, 2, 3]\n"
      "e 1 primitive integer_set [4,5,6]\n"
      "f 1 primitive integer_set [7 8 9]\n");
  ASSERT_EQ(v.size(), 7u);
  EXPECT_EQ(v.at(Sym(v, "a")).definition.quantifier, Quantifier::kExists);
  EXPECT_TRUE(v.at(Sym(v, "a")).definition.quantifier_written);
  EXPECT_EQ(v.at(Sym(v, "a")).definition, v.at(Sym(v, "b")).definition);
  EXPECT_FALSE(v.at(Sym(v, "c")).definition.quantifier_written);
  EXPECT_EQ(v.at(Sym(v, "d")).range_values, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(v.at(Sym(v, "e")).range_values, (std::vector<int>{4, 5, 6}));
  EXPECT_EQ(v.at(Sym(v, "f")).range_values, (std::vector<int>{7, 8, 9}));  // blanks separate too
  const Vocabulary limits = testing::MustParseSymbols("g 1 primitive integer_set [-2147483648, 2147483647]\n");
  EXPECT_EQ(limits.at(0).range_values, (std::vector<int>{-2147483648, 2147483647}));
  EXPECT_FALSE(ParseSymbols("g 1 primitive integer_set [2147483648]\n", "x").ok());
}

// Parses `text` as "bad.dat" and checks that it fails with a message containing "bad.dat:<line>"
// and `problem`.
void ExpectError(const std::string& text, int line, const std::string& problem) {
  auto r = ParseSymbols(text, "bad.dat");
  ASSERT_FALSE(r.ok()) << "parsed without error:\n" << text;
  const std::string& m = r.error().message();
  EXPECT_NE(m.find("bad.dat:" + std::to_string(line) + ":"), std::string::npos) << m;
  EXPECT_NE(m.find(problem), std::string::npos) << "expected '" << problem << "' in: " << m;
}

TEST(PradaSymbolsErrorTest, TooFewWords) {
  ExpectError("on 2 primitive binary\nfoo 1\n", 2, "expected 'name arity kind range'");
}
TEST(PradaSymbolsErrorTest, BadArity) {
  ExpectError("foo x primitive binary\n", 1, "arity 'x' is not a non-negative integer");
  ExpectError("foo -1 primitive binary\n", 1, "arity '-1' is not a non-negative integer");
}
TEST(PradaSymbolsErrorTest, ArityTooLarge) { ExpectError("foo 5 primitive binary\n", 1, "has arity 5"); }
TEST(PradaSymbolsErrorTest, UnknownKind) {
  ExpectError("# header\nfoo 1 function_reward binary\n", 2, "unknown symbol kind 'function_reward'");
}
TEST(PradaSymbolsErrorTest, UnknownRange) { ExpectError("foo 1 primitive reals\n", 1, "unknown range 'reals'"); }
TEST(PradaSymbolsErrorTest, IntegerSetWithoutValues) {
  ExpectError("foo 1 primitive integer_set\n", 1, "integer_set needs its values");
}
TEST(PradaSymbolsErrorTest, BadIntegerSetValue) {
  ExpectError("foo 1 primitive integer_set [1,x]\n", 1, "bad value 'x' in the integer set");
  ExpectError("foo 1 primitive integer_set [1,2.5]\n", 1, "bad value '2.5' in the integer set");
  ExpectError("foo 1 primitive integer_set [1e300]\n", 1, "bad value '1e300' in the integer set");
  ExpectError("foo 1 primitive integer_set [1,,2]\n", 1, "bad value '' in the integer set");
  ExpectError("foo 1 primitive integer_set [1,2,]\n", 1, "bad value '' in the integer set");
}
TEST(PradaSymbolsErrorTest, TrailingWords) {
  ExpectError("foo 1 primitive binary extra\n", 1, "unexpected 'extra' after the range");
}
TEST(PradaSymbolsErrorTest, DuplicateSymbol) {
  ExpectError("on 2 primitive binary\non 2 primitive binary\n", 2, "symbol 'on' defined twice");
}
TEST(PradaSymbolsErrorTest, BadName) { ExpectError("1on 2 primitive binary\n", 1, "bad symbol name '1on'"); }
TEST(PradaSymbolsErrorTest, MissingDefinition) {
  ExpectError("on 2 primitive binary\nclear 1 conjunction binary\n", 2, "derived symbol 'clear' needs a definition");
}
TEST(PradaSymbolsErrorTest, DefinitionOnAPrimitive) {
  ExpectError("on 2 primitive binary <-- + on\n", 1, "primitive symbol 'on' cannot have a definition");
}
TEST(PradaSymbolsErrorTest, DefinitionReferringToALaterSymbol) {
  ExpectError("clear 1 conjunction binary <-- All Y -on(Y X)\non 2 primitive binary\n", 1, "unknown symbol 'on'");
}
TEST(PradaSymbolsErrorTest, DefinitionReferringToItself) {
  ExpectError("on 2 primitive binary\nc 1 conjunction binary <-- on(X Y) c(Y)\n", 2, "unknown symbol 'c'");
}
TEST(PradaSymbolsErrorTest, BaseSymbolUnknown) {
  ExpectError("above 2 transclosure binary <-- + on\n", 1, "unknown symbol 'on'");
  ExpectError("s 0 sum integers <-- Sum height\n", 1, "unknown symbol 'height'");
}
TEST(PradaSymbolsErrorTest, WrongArityInDefinition) {
  ExpectError("on 2 primitive binary\nclear 1 conjunction binary <-- All Y -on(Y)\n", 2,
              "'on' takes 2 arguments, found 1");
}
TEST(PradaSymbolsErrorTest, NotAVariableInDefinition) {
  ExpectError("on 2 primitive binary\nc 1 conjunction binary <-- on(X 65)\n", 2, "'65' is not a variable");
}
TEST(PradaSymbolsErrorTest, BadQuantifier) {
  ExpectError("on 2 primitive binary\nc 1 conjunction binary <-- Some Y on(X Y)\n", 2,
              "expected 'All' or 'E' before the variables, found 'Some'");
}
TEST(PradaSymbolsErrorTest, QuantifiedArgument) {
  ExpectError("on 2 primitive binary\nc 1 conjunction binary <-- All X on(X Y)\n", 2,
              "quantified variable X is an argument of the symbol");
}
TEST(PradaSymbolsErrorTest, UnclosedParenthesis) {
  ExpectError("on 2 primitive binary\nc 1 conjunction binary <-- All Y -on(Y X\n", 2, "unclosed parenthesis");
}
TEST(PradaSymbolsErrorTest, ComparisonInDefinition) {
  ExpectError("size 1 primitive integers\non 2 primitive binary\nc 1 conjunction binary <-- on(X Y) size(X)=2\n",
              3, "no comparison allowed in a definition");
}
TEST(PradaSymbolsErrorTest, FunctionInAConjunction) {
  ExpectError("size 1 primitive integers\nc 1 conjunction binary <-- size(X)\n", 2,
              "'size' is a function; only predicates may appear here");
}
TEST(PradaSymbolsErrorTest, ConjunctionWithoutLiterals) {
  ExpectError("c 1 conjunction binary <-- All Y\n", 1, "no literals");
}
TEST(PradaSymbolsErrorTest, ConjunctionThatIsAFunction) {
  ExpectError("on 2 primitive binary\nc 1 conjunction integers <-- on(X Y)\n", 2,
              "a conjunction is a predicate");
}
TEST(PradaSymbolsErrorTest, CountWithoutCountedVariable) {
  ExpectError("on 2 primitive binary\nn 1 count integers <-- Num on(X X)\n", 2, "a count needs a counted variable");
  ExpectError("on 2 primitive binary\nn 1 count integers <-- on(X Y)\n", 2, "expected 'Num <variables> <literals>'");
}
TEST(PradaSymbolsErrorTest, TransClosureShape) {
  ExpectError("block 1 primitive binary\nt 2 transclosure binary <-- + block\n", 2, "must be a predicate of arity 2");
  ExpectError("on 2 primitive binary\nt 2 transclosure binary <-- on\n", 2, "expected '+ <relation>'");
}
TEST(PradaSymbolsErrorTest, AggregateShape) {
  ExpectError("on 2 primitive binary\ns 0 sum integers <-- Sum on\n", 2, "'on' must be a function of arity 1");
  ExpectError("f 1 primitive integers\ns 1 sum integers <-- Sum f\n", 2, "an aggregate is a function of arity 0");
  ExpectError("f 1 primitive integers\ns 0 max integers <-- Avg f\n", 2, "expected 'Max <function>'");
  ExpectError("f 1 primitive integers\ns 0 sum integers <-- Sum f g\n", 2, "expected 'Sum <symbol>'");
}
TEST(PradaSymbolsErrorTest, FunctionDifferenceShape) {
  ExpectError("on 2 primitive binary\nf 1 primitive integers\nd 1 function_difference integers <-- f(Y)\n", 3,
              "expected two function literals");
  ExpectError("on 2 primitive binary\nb 1 primitive binary\nd 1 function_difference integers <-- b(Y) b(Z) on(Y X)\n",
              3, "'b' must be a function of arity 1");
}

}  // namespace
}  // namespace rulelab::prada
