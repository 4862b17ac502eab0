// The vocabulary of a domain: its action, primitive and derived symbols (docs/design.md §1.1–1.2).
//
// A Vocabulary is a constant description, built once (from a libPRADA symbols file, from
// JSON, or by a world) and shared read-only by everything that reasons about that domain.
// Derived symbols carry a structured Definition over definition variables 0, 1, 2, ...
// (written X Y Z V W U ... in libPRADA's files); a derived symbol of arity k has variables
// 0..k-1 as its arguments and every further variable free.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/core/result.h"

namespace rulelab {

using SymbolId = uint16_t;
using ObjectId = int32_t;

// Atoms have at most this many arguments (libPRADA's domains use at most 2).
inline constexpr int kMaxArity = 4;
// A definition or a rule uses at most this many variables.
inline constexpr int kMaxVariables = 16;

enum class SymbolKind : uint8_t {
  kAction,              // an action the agent takes: grab(X)
  kPrimitive,           // observed directly: on(X Y), size(X)=3
  kConjunction,         // clear(X) <-- All Y -on(Y X)
  kTransClosure,        // above(X Y) <-- + on
  kCount,               // height(X) <-- Num Y aboveNotable(X Y)
  kSum,                 // sum_height() <-- Sum height
  kAvg,                 // mean of a function over the objects where it is defined
  kMax,                 // maximum of a function over the objects where it is defined
  kFunctionDifference,  // d(X) <-- f(Y) g(Z) p(Y X) q(Z X): g(Z) - f(Y) (libPRADA's order)
};

// What a symbol's atoms take as values: true/false (a predicate) or integers (a function).
enum class SymbolRange : uint8_t {
  kBinary,      // "binary" in libPRADA: a predicate
  kIntegers,    // "integers": a function with any integer value
  kIntegerSet,  // "integer_set [1,2,3]": a function with a declared value set
};

enum class Quantifier : uint8_t { kExists, kAll };

// One literal of a definition body: symbol applied to definition variables, maybe negated.
struct DefinitionLiteral {
  SymbolId symbol = 0;
  uint8_t arity = 0;
  std::array<int8_t, kMaxArity> vars{};
  bool positive = true;
  bool operator==(const DefinitionLiteral&) const = default;
};

// How a derived symbol is computed from others. Which members are used depends on the kind:
//  conjunction:          body, quantifier (over the free variables; libPRADA's default: exists)
//  count:                body; counts the assignments of the free variables that satisfy it
//  transclosure:         base (a binary predicate)
//  sum / avg / max:      base (a function of arity 1)
//  function_difference:  minuend(minuend_var) - subtrahend(subtrahend_var), the variables bound
//                        by body (predicate literals over the argument and free variables).
//                        In libPRADA's syntax "f(Y) g(Z) <body>" the FIRST term is subtracted
//                        from the second: subtrahend f(Y), minuend g(Z) (reason::derive_functiondiff).
struct Definition {
  std::vector<DefinitionLiteral> body;
  Quantifier quantifier = Quantifier::kExists;
  bool quantifier_written = false;  // "All"/"E" appeared in the file (kept for round trips)
  SymbolId base = 0;
  SymbolId minuend = 0;
  SymbolId subtrahend = 0;
  int8_t minuend_var = 0;
  int8_t subtrahend_var = 0;
  int num_vars = 0;  // 1 + the largest variable used (at least the arity)
  bool operator==(const Definition&) const = default;
};

struct Symbol {
  std::string name;
  int arity = 0;
  SymbolKind kind = SymbolKind::kPrimitive;
  SymbolRange range = SymbolRange::kBinary;
  std::vector<int> range_values;  // kIntegerSet only
  Definition definition;          // derived kinds only

  bool is_action() const { return kind == SymbolKind::kAction; }
  bool is_primitive() const { return kind == SymbolKind::kPrimitive; }
  bool is_derived() const { return !is_action() && !is_primitive(); }
  bool is_function() const { return range != SymbolRange::kBinary; }
  bool is_predicate() const { return !is_function(); }
  bool operator==(const Symbol&) const = default;
};

const char* SymbolKindName(SymbolKind kind);        // "primitive", "conjunction", ...
std::optional<SymbolKind> ParseSymbolKind(const std::string& name);
const char* SymbolRangeName(SymbolRange range);     // "binary", "integers", "integer_set"

// The standard variable names: X Y Z V W U, then A B C ... (libPRADA uses the first six).
std::string VariableName(int var);
std::optional<int> ParseVariableName(const std::string& name);

class Vocabulary {
 public:
  // Adds a symbol. Fails on a duplicate or malformed name, an arity outside [0, kMaxArity],
  // or a definition that has the wrong shape for its kind or refers to a symbol not added
  // before it (so the order of addition is always a valid derivation order).
  Result<SymbolId> Add(Symbol symbol);

  size_t size() const { return symbols_.size(); }
  const Symbol& at(SymbolId id) const { return symbols_[id]; }
  const std::vector<Symbol>& symbols() const { return symbols_; }
  std::optional<SymbolId> Find(const std::string& name) const;

  // The derived symbols in order of addition: every one comes after those it is defined from.
  const std::vector<SymbolId>& derivation_order() const { return derivation_order_; }

  std::vector<SymbolId> ActionSymbols() const;
  std::vector<SymbolId> PrimitiveSymbols() const;

  bool operator==(const Vocabulary& o) const { return symbols_ == o.symbols_; }

 private:
  std::vector<Symbol> symbols_;
  std::unordered_map<std::string, SymbolId> by_name_;
  std::vector<SymbolId> derivation_order_;
};

}  // namespace rulelab
