// Tokens of PPDDL text, as mdpsim's tokenizer reads them: parentheses, names
// ([A-Za-z][A-Za-z0-9_-]*), variables (?name), keywords (:name), numbers ([0-9]*[./]?[0-9]+,
// so "0.4", ".4", "2/5"), and the operators = - < > <= >= + * /. ';' starts a comment that
// runs to the end of the line. Every token carries its 1-based line and column.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/core/result.h"
#include "engine/formats/ppddl_ast.h"

namespace rulelab::ppddl {

enum class TokenKind {
  kOpen,      // (
  kClose,     // )
  kName,      // define, and, on, b1, l-1-2 ...
  kVariable,  // ?x
  kKeyword,   // :requirements, :typing ...
  kNumber,    // 1, 0.4, .4, 2/5
  kOperator,  // = - < > <= >= + * /
  kEnd,       // end of text
};

struct Token {
  TokenKind kind = TokenKind::kEnd;
  std::string text;  // as spelled in the file
  Pos pos;
};

// Splits `text` into tokens, ending with one kEnd token. Fails on a character PPDDL does not
// use (naming it and its position), e.g. "d.pddl:3:7: unexpected character '#'".
Result<std::vector<Token>> Tokenize(std::string_view text, const std::string& source);

// The value of a number token ("2/5" → 0.4); fails on a zero denominator.
Result<double> NumberValue(const Token& token, const std::string& source);

}  // namespace rulelab::ppddl
