// Helpers shared by the unit tests: where the reference data lives, assertions on Result and
// Status, and small builders for vocabularies, states and rules written in libPRADA's syntax.
#pragma once

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>
#include <utility>

#include "engine/core/result.h"
#include "engine/formats/prada_experiences.h"
#include "engine/formats/prada_rules.h"
#include "engine/formats/prada_symbols.h"
#include "engine/logic/state.h"

#ifndef RULELAB_SOURCE_DIR
#error "RULELAB_SOURCE_DIR must name the source tree (set in tests/CMakeLists.txt)"
#endif

namespace rulelab::testing {

// A file of the libPRADA reference data, e.g. DataPath("desktop/symbols.dat").
inline std::string DataPath(const std::string& relative) {
  return std::string(RULELAB_SOURCE_DIR) + "/data/libprada/" + relative;
}

}  // namespace rulelab::testing

#define RULELAB_TEST_CONCAT_INNER_(a, b) a##b
#define RULELAB_TEST_CONCAT_(a, b) RULELAB_TEST_CONCAT_INNER_(a, b)

// Asserts that a Result or Status is ok, printing its error otherwise.
#define ASSERT_OK(expr)                                                  \
  do {                                                                   \
    const auto& rulelab_test_status_ = (expr);                           \
    ASSERT_TRUE(rulelab_test_status_.ok()) << rulelab_test_status_.error().message(); \
  } while (0)

// Declares `lhs` from the value of a Result, failing the test (and returning) on an error.
#define ASSERT_OK_AND_ASSIGN(lhs, expr)                                                       \
  auto RULELAB_TEST_CONCAT_(rulelab_test_result_, __LINE__) = (expr);                         \
  ASSERT_TRUE(RULELAB_TEST_CONCAT_(rulelab_test_result_, __LINE__).ok())                      \
      << RULELAB_TEST_CONCAT_(rulelab_test_result_, __LINE__).error().message();              \
  lhs = std::move(RULELAB_TEST_CONCAT_(rulelab_test_result_, __LINE__)).value()

namespace rulelab::testing {

// The 20 state symbols of the thesis's desk world (docs/design.md §1.5) and its four actions, plus
// `move`, a two-argument action for the unification tests, and `level`, an integer_set
// function for the clamping tests.
inline constexpr const char* kDeskSymbols = R"(grab 1 action binary
puton 1 action binary
open 1 action binary
close 1 action binary
move 2 action binary
table 1 primitive binary
block 1 primitive binary
ball 1 primitive binary
box 1 primitive binary
on 2 primitive binary
contains 2 primitive binary
closed 1 primitive binary
inhand 1 primitive binary
upright 1 primitive binary
out 1 primitive binary
size 1 primitive integers
level 1 primitive integer_set [1,2,3]
clear 1 conjunction binary  <-- All Y  -on(Y X)
inhandNil 0 conjunction binary  <-- All X  -inhand(X)
above 2 transclosure binary  <-- + on
aboveNotable 2 conjunction binary  <-- above(X Y) -table(Y)
height 1 count integers  <-- Num Y  aboveNotable(X Y)
sum_height 0 sum integers  <--  Sum height
onBox 1 conjunction binary  <-- E Y  on(X Y) box(Y)
filled 1 conjunction binary  <-- E Y  box(X) contains(X Y)
inClosedBox 1 conjunction binary  <-- Ex Y  closed(Y) contains(Y X)
)";

// REQUIRES: `text` is a valid symbols file (the test fails otherwise).
inline Vocabulary MustParseSymbols(const std::string& text) {
  auto v = prada::ParseSymbols(text, "symbols.test");
  EXPECT_TRUE(v.ok()) << v.error().message();
  return v.ok() ? std::move(v).value() : Vocabulary{};
}

inline Vocabulary DeskVocabulary() { return MustParseSymbols(kDeskSymbols); }

inline SymbolId Sym(const Vocabulary& v, const std::string& name) {
  const auto id = v.Find(name);
  EXPECT_TRUE(id.has_value()) << "no symbol " << name;
  return id.value_or(0);
}

inline GroundAtom Atom(const Vocabulary& v, const std::string& name, std::initializer_list<ObjectId> args) {
  return GroundAtom(Sym(v, name), args);
}

// A state from one line of libPRADA's syntax, e.g. "on(11 10) table(10) size(11)=3", plus
// extra objects that no literal mentions.
inline State MustParseState(const Vocabulary& v, const std::string& line,
                            std::initializer_list<ObjectId> extra_objects = {}) {
  auto s = prada::ParseStateLine(v, line, "state.test:1");
  EXPECT_TRUE(s.ok()) << s.error().message();
  if (!s.ok()) return {};
  State state = s.value().state;
  for (ObjectId o : extra_objects) state.AddObject(o);
  return state;
}

// A rule set from rules-file text (the default rule may be left out).
inline RuleSet MustParseRules(const Vocabulary& v, const std::string& text) {
  auto r = prada::ParseRules(v, text, "rules.test");
  EXPECT_TRUE(r.ok()) << r.error().message();
  return r.ok() ? std::move(r).value() : RuleSet{};
}

// One rule from its three parts, e.g. MustParseRule(v, "grab(X)", "on(X Y)",
// {"0.8 inhand(X) -on(X Y)", "0.2 <noise>"}).
inline Rule MustParseRule(const Vocabulary& v, const std::string& action, const std::string& context,
                          std::initializer_list<std::string> outcomes) {
  std::string text = "ACTION:\n  " + action + "\nCONTEXT:\n  " + (context.empty() ? "--" : context) +
                     "\nOUTCOMES:\n";
  for (const auto& o : outcomes) text += "  " + o + "\n";
  RuleSet rs = MustParseRules(v, text);
  EXPECT_EQ(rs.rules.size(), 1u);
  return rs.rules.empty() ? Rule{} : rs.rules[0];
}

}  // namespace rulelab::testing
