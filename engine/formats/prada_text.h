// The literal syntax shared by libPRADA's three text formats, and the line reader they use.
//
//   [-]name(arg arg ...)[op value]     args separated by spaces or commas
//   op: = < <= > >= += and the context-only "=?"
//
// Errors carry "file:line:column: what is wrong", so a user can go straight to the spot.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/result.h"
#include "engine/logic/rule.h"

namespace rulelab::prada {

struct RawLiteral {
  bool negated = false;
  std::string name;
  std::vector<std::string> args;
  std::string op;     // "" for a plain predicate literal
  std::string value;  // "" for "=?" and plain literals
  int column = 1;     // 1-based column of the literal's first character
};

// Splits text into lines, dropping a trailing '\r' from each (the scale data is CRLF).
std::vector<std::string_view> SplitLines(std::string_view text);

// Reads the literals of one line (or of a part of one). Stops at end of text.
// `where` is "file:line" and prefixes errors.
Result<std::vector<RawLiteral>> ParseLiterals(std::string_view text, const std::string& where,
                                              int first_column = 1);

// Numbers as libPRADA writes them: integers, decimals, exponents; rejects inf/nan.
std::optional<double> ParseNumber(std::string_view s);
// Non-negative object ids (libPRADA uses 10-99; any id in [0, 2^31) is accepted).
std::optional<ObjectId> ParseObjectId(std::string_view s);

// Resolves a raw literal to a symbol of the vocabulary, checking arity.
Result<SymbolId> ResolveSymbol(const Vocabulary& v, const RawLiteral& raw, const std::string& where);

// "file:line" (1-based line).
std::string Where(const std::string& source, size_t line_index);
std::string WhereColumn(const std::string& source, size_t line_index, int column);

// Reads a whole file. Errors name the file.
Result<std::string> ReadFile(const std::string& path);

}  // namespace rulelab::prada
