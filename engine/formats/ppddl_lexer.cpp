#include "engine/formats/ppddl_lexer.h"

#include <cctype>
#include <charconv>
#include <cmath>

namespace rulelab::ppddl {

std::string Where(const std::string& source, const Pos& pos) {
  return source + ":" + std::to_string(pos.line) + ":" + std::to_string(pos.column);
}

std::string Lower(const std::string& name) {
  std::string s = name;
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

namespace {

bool IsAlpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsIdentChar(char c) { return IsAlpha(c) || IsDigit(c) || c == '-' || c == '_'; }

}  // namespace

Result<std::vector<Token>> Tokenize(std::string_view text, const std::string& source) {
  std::vector<Token> tokens;
  int line = 1;
  size_t line_start = 0;
  size_t i = 0;
  auto pos_of = [&](size_t at) { return Pos{line, static_cast<int>(at - line_start) + 1}; };
  auto ident_end = [&](size_t from) {
    size_t j = from;
    while (j < text.size() && IsIdentChar(text[j])) ++j;
    return j;
  };
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      line_start = ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++i;
      continue;
    }
    if (c == ';') {
      while (i < text.size() && text[i] != '\n') ++i;
      continue;
    }
    Token t;
    t.pos = pos_of(i);
    size_t end = i + 1;
    if (c == '(') {
      t.kind = TokenKind::kOpen;
    } else if (c == ')') {
      t.kind = TokenKind::kClose;
    } else if (IsAlpha(c)) {
      t.kind = TokenKind::kName;
      end = ident_end(i + 1);
    } else if ((c == '?' || c == ':') && i + 1 < text.size() && IsAlpha(text[i + 1])) {
      t.kind = c == '?' ? TokenKind::kVariable : TokenKind::kKeyword;
      end = ident_end(i + 2);
    } else if (IsDigit(c) || ((c == '.' || c == '/') && i + 1 < text.size() && IsDigit(text[i + 1]))) {
      // [0-9]*[./]?[0-9]+ : digits, then optionally one '.' or '/' and more digits.
      t.kind = TokenKind::kNumber;
      end = i;
      while (end < text.size() && IsDigit(text[end])) ++end;
      if (end + 1 < text.size() && (text[end] == '.' || text[end] == '/') && IsDigit(text[end + 1])) {
        ++end;
        while (end < text.size() && IsDigit(text[end])) ++end;
      }
    } else if (c == '<' || c == '>') {
      t.kind = TokenKind::kOperator;
      if (i + 1 < text.size() && text[i + 1] == '=') end = i + 2;
    } else if (c == '=' || c == '-' || c == '+' || c == '*' || c == '/') {
      t.kind = TokenKind::kOperator;
    } else {
      const unsigned char u = static_cast<unsigned char>(c);
      const std::string shown = std::isprint(u) ? std::string(1, c) : "\\x" + std::string(1, "0123456789abcdef"[u >> 4]) +
                                                                         std::string(1, "0123456789abcdef"[u & 15]);
      return Error::Parse(Where(source, t.pos) + ": unexpected character '" + shown + "'");
    }
    t.text = std::string(text.substr(i, end - i));
    tokens.push_back(std::move(t));
    i = end;
  }
  Token last;
  last.kind = TokenKind::kEnd;
  last.pos = pos_of(i);
  tokens.push_back(last);
  return tokens;
}

Result<double> NumberValue(const Token& token, const std::string& source) {
  const std::string& s = token.text;
  auto bad = [&](const std::string& why) { return Error::Parse(Where(source, token.pos) + ": " + why); };
  const size_t slash = s.find('/');
  auto parse = [](std::string_view part, double& out) {
    if (part.empty()) {
      out = 0;
      return true;
    }
    auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), out);
    return ec == std::errc() && ptr == part.data() + part.size() && std::isfinite(out);
  };
  double value = 0;
  if (slash == std::string::npos) {
    if (!parse(s, value)) return bad("bad number '" + s + "'");
    return value;
  }
  double num = 0, den = 0;
  if (!parse(std::string_view(s).substr(0, slash), num) || !parse(std::string_view(s).substr(slash + 1), den)) {
    return bad("bad number '" + s + "'");
  }
  if (den == 0) return bad("division by zero in '" + s + "'");
  return num / den;
}

}  // namespace rulelab::ppddl
