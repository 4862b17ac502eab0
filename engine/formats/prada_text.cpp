#include "engine/formats/prada_text.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace rulelab::prada {

std::vector<std::string_view> SplitLines(std::string_view text) {
  std::vector<std::string_view> lines;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    if (end == text.size()) break;
    start = end + 1;
  }
  if (!lines.empty() && lines.back().empty()) lines.pop_back();
  return lines;
}

std::string Where(const std::string& source, size_t line_index) {
  return source + ":" + std::to_string(line_index + 1);
}

std::string WhereColumn(const std::string& source, size_t line_index, int column) {
  return Where(source, line_index) + ":" + std::to_string(column);
}

std::optional<double> ParseNumber(std::string_view s) {
  if (s.empty() || s.size() > 64) return std::nullopt;
  if (s.front() == '+') s.remove_prefix(1);
  double v = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<ObjectId> ParseObjectId(std::string_view s) {
  if (s.empty() || s.size() > 10) return std::nullopt;
  for (char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
  }
  long long v = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || v > 2147483647LL) return std::nullopt;
  return static_cast<ObjectId>(v);
}

namespace {

bool IsNameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
}

}  // namespace

Result<std::vector<RawLiteral>> ParseLiterals(std::string_view text, const std::string& where,
                                              int first_column) {
  std::vector<RawLiteral> out;
  size_t i = 0;
  auto col = [&](size_t at) { return std::to_string(static_cast<int>(at) + first_column); };
  auto err = [&](size_t at, const std::string& what) {
    return Error::Parse(where + ":" + col(at) + ": " + what);
  };
  while (true) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == ',')) ++i;
    if (i == text.size()) break;
    RawLiteral lit;
    lit.column = static_cast<int>(i) + first_column;
    const size_t start = i;
    if (text[i] == '-') {
      lit.negated = true;
      ++i;
    }
    const size_t name_start = i;
    while (i < text.size() && text[i] != '(' && IsNameChar(text[i])) ++i;
    lit.name = std::string(text.substr(name_start, i - name_start));
    if (lit.name.empty()) {
      const std::string found = i < text.size() ? "'" + std::string(1, text[i]) + "'" : "the end of the line";
      return err(start, "expected a literal such as on(1 2), found " + found);
    }
    if (i == text.size() || text[i] != '(') {
      return err(start, "literal '" + lit.name + "' needs an argument list in parentheses");
    }
    ++i;  // (
    while (true) {
      while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == ',')) ++i;
      if (i == text.size()) return err(start, "unclosed parenthesis in '" + lit.name + "('");
      if (text[i] == ')') {
        ++i;
        break;
      }
      const size_t arg_start = i;
      while (i < text.size() && text[i] != ')' && text[i] != ',' && text[i] != ' ' && text[i] != '\t' &&
             text[i] != '(') {
        ++i;
      }
      if (i < text.size() && text[i] == '(') return err(i, "unexpected '(' inside an argument list");
      lit.args.emplace_back(text.substr(arg_start, i - arg_start));
      if (lit.args.size() > kMaxArity) {
        return err(start, "'" + lit.name + "' has more than " + std::to_string(kMaxArity) + " arguments");
      }
    }
    // Optional comparison / assignment.
    if (i < text.size() && (text[i] == '=' || text[i] == '<' || text[i] == '>' || text[i] == '+')) {
      const size_t op_start = i;
      if (text[i] == '+') {
        if (i + 1 >= text.size() || text[i + 1] != '=') return err(i, "expected '+=' after '" + lit.name + "(...)'");
        lit.op = "+=";
        i += 2;
      } else if ((text[i] == '<' || text[i] == '>') && i + 1 < text.size() && text[i + 1] == '=') {
        lit.op = std::string(text.substr(i, 2));
        i += 2;
      } else {
        lit.op = std::string(1, text[i]);
        ++i;
      }
      const size_t value_start = i;
      while (i < text.size() && text[i] != ' ' && text[i] != '\t' && text[i] != ',') ++i;
      lit.value = std::string(text.substr(value_start, i - value_start));
      if (lit.op == "=" && lit.value == "?") {
        lit.op = "=?";
        lit.value.clear();
      } else if (!ParseNumber(lit.value)) {
        return err(value_start, "bad number '" + lit.value + "' after '" + lit.name + "(...)" +
                                    std::string(text.substr(op_start, value_start - op_start)) + "'");
      }
    }
    if (i < text.size() && text[i] != ' ' && text[i] != '\t' && text[i] != ',') {
      return err(i, std::string("unexpected '") + text[i] + "' after literal '" + lit.name + "(...)'");
    }
    if (lit.negated && !lit.op.empty()) {
      return err(start, "a function literal cannot be negated: '" + std::string(text.substr(start, i - start)) + "'");
    }
    out.push_back(std::move(lit));
  }
  return out;
}

Result<SymbolId> ResolveSymbol(const Vocabulary& v, const RawLiteral& raw, const std::string& where) {
  const auto id = v.Find(raw.name);
  const std::string at = where + ":" + std::to_string(raw.column) + ": ";
  if (!id) return Error::Parse(at + "unknown symbol '" + raw.name + "'");
  const Symbol& s = v.at(*id);
  if (static_cast<int>(raw.args.size()) != s.arity) {
    return Error::Parse(at + "'" + raw.name + "' takes " + std::to_string(s.arity) + " argument" +
                        (s.arity == 1 ? "" : "s") + ", found " + std::to_string(raw.args.size()));
  }
  return *id;
}

Result<std::string> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error::Io("cannot open '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Error::Io("cannot read '" + path + "'");
  return ss.str();
}

}  // namespace rulelab::prada
