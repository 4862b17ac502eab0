#include "engine/formats/prada_symbols.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/formats/prada_text.h"

namespace rulelab::prada {

namespace {

std::vector<std::string> Words(std::string_view s) {
  std::vector<std::string> out;
  std::istringstream in{std::string(s)};
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

// Leading words that carry no parenthesis (a quantifier, "Num", "+", "Sum", variable
// names) and the literal text after them.
struct DefinitionParts {
  std::vector<std::string> words;
  std::string_view literals;
  int literals_column = 1;
};

DefinitionParts SplitDefinition(std::string_view def, int column) {
  DefinitionParts parts;
  size_t i = 0;
  while (true) {
    while (i < def.size() && (def[i] == ' ' || def[i] == '\t')) ++i;
    size_t j = i;
    while (j < def.size() && def[j] != ' ' && def[j] != '\t') ++j;
    const std::string_view word = def.substr(i, j - i);
    if (word.empty() || word.find('(') != std::string_view::npos) break;
    parts.words.emplace_back(word);
    i = j;
  }
  parts.literals = def.substr(i);
  parts.literals_column = column + static_cast<int>(i);
  return parts;
}

Result<DefinitionLiteral> ToDefinitionLiteral(const Vocabulary& v, const RawLiteral& raw,
                                              const std::string& where, int* num_vars) {
  RULELAB_ASSIGN_OR_RETURN(SymbolId id, ResolveSymbol(v, raw, where));
  DefinitionLiteral lit;
  lit.symbol = id;
  lit.arity = static_cast<uint8_t>(raw.args.size());
  lit.positive = !raw.negated;
  for (size_t i = 0; i < raw.args.size(); ++i) {
    const auto var = ParseVariableName(raw.args[i]);
    if (!var) {
      return Error::Parse(where + ":" + std::to_string(raw.column) + ": '" + raw.args[i] +
                          "' is not a variable (X Y Z V W U ...)");
    }
    lit.vars[i] = static_cast<int8_t>(*var);
    *num_vars = std::max(*num_vars, *var + 1);
  }
  if (!raw.op.empty()) {
    return Error::Parse(where + ":" + std::to_string(raw.column) + ": no comparison allowed in a definition");
  }
  return lit;
}

Result<Definition> ParseDefinition(const Vocabulary& v, const Symbol& s, std::string_view text,
                                   const std::string& where, int column) {
  Definition d;
  d.num_vars = s.arity;
  const DefinitionParts parts = SplitDefinition(text, column);
  auto fail = [&](const std::string& why) { return Error::Parse(where + ": definition of '" + s.name + "': " + why); };
  auto body = [&]() -> Status {
    RULELAB_ASSIGN_OR_RETURN(auto raws, ParseLiterals(parts.literals, where, parts.literals_column));
    for (const RawLiteral& raw : raws) {
      RULELAB_ASSIGN_OR_RETURN(DefinitionLiteral lit, ToDefinitionLiteral(v, raw, where, &d.num_vars));
      d.body.push_back(lit);
    }
    return Status::Ok();
  };
  // Variables listed after a quantifier word must be free (not arguments).
  auto check_listed_vars = [&](size_t from) -> Status {
    for (size_t i = from; i < parts.words.size(); ++i) {
      const auto var = ParseVariableName(parts.words[i]);
      if (!var) return fail("'" + parts.words[i] + "' is not a variable");
      if (*var < s.arity) return fail("quantified variable " + parts.words[i] + " is an argument of the symbol");
      d.num_vars = std::max(d.num_vars, *var + 1);
    }
    return Status::Ok();
  };
  auto base_symbol = [&](size_t word) -> Result<SymbolId> {
    if (parts.words.size() != word + 1 || !parts.literals.empty()) {
      return fail("expected '" + (parts.words.empty() ? std::string("?") : parts.words[0]) + " <symbol>'");
    }
    const auto id = v.Find(parts.words[word]);
    if (!id) return fail("unknown symbol '" + parts.words[word] + "'");
    return *id;
  };
  switch (s.kind) {
    case SymbolKind::kConjunction: {
      size_t next = 0;
      if (!parts.words.empty()) {
        const std::string& q = parts.words[0];
        if (q == "All") {
          d.quantifier = Quantifier::kAll;
        } else if (q == "E" || q == "Ex") {
          d.quantifier = Quantifier::kExists;
        } else {
          return fail("expected 'All' or 'E' before the variables, found '" + q + "'");
        }
        d.quantifier_written = true;
        next = 1;
      }
      RULELAB_RETURN_IF_ERROR(check_listed_vars(next));
      RULELAB_RETURN_IF_ERROR(body());
      if (d.body.empty()) return fail("no literals");
      break;
    }
    case SymbolKind::kCount: {
      if (parts.words.empty() || parts.words[0] != "Num") return fail("expected 'Num <variables> <literals>'");
      RULELAB_RETURN_IF_ERROR(check_listed_vars(1));
      RULELAB_RETURN_IF_ERROR(body());
      if (d.body.empty()) return fail("no literals");
      break;
    }
    case SymbolKind::kTransClosure: {
      if (parts.words.empty() || parts.words[0] != "+") return fail("expected '+ <relation>'");
      RULELAB_ASSIGN_OR_RETURN(d.base, base_symbol(1));
      break;
    }
    case SymbolKind::kSum:
    case SymbolKind::kAvg:
    case SymbolKind::kMax: {
      const char* word = s.kind == SymbolKind::kSum ? "Sum" : s.kind == SymbolKind::kAvg ? "Avg" : "Max";
      if (parts.words.empty() || parts.words[0] != word) return fail(std::string("expected '") + word + " <function>'");
      RULELAB_ASSIGN_OR_RETURN(d.base, base_symbol(1));
      break;
    }
    case SymbolKind::kFunctionDifference: {
      if (!parts.words.empty()) return fail("expected 'f(Y) g(Z) <literals>'");
      RULELAB_ASSIGN_OR_RETURN(auto raws, ParseLiterals(parts.literals, where, parts.literals_column));
      if (raws.size() < 2) return fail("expected two function literals, then predicate literals");
      for (size_t k = 0; k < 2; ++k) {
        RULELAB_ASSIGN_OR_RETURN(SymbolId id, ResolveSymbol(v, raws[k], where));
        const Symbol& f = v.at(id);
        if (!f.is_function() || f.arity != 1) return fail("'" + f.name + "' must be a function of arity 1");
        const auto var = ParseVariableName(raws[k].args[0]);
        if (!var) return fail("'" + raws[k].args[0] + "' is not a variable");
        d.num_vars = std::max(d.num_vars, *var + 1);
        // libPRADA subtracts the first term from the second.
        (k == 0 ? d.subtrahend : d.minuend) = id;
        (k == 0 ? d.subtrahend_var : d.minuend_var) = static_cast<int8_t>(*var);
      }
      for (size_t k = 2; k < raws.size(); ++k) {
        RULELAB_ASSIGN_OR_RETURN(DefinitionLiteral lit, ToDefinitionLiteral(v, raws[k], where, &d.num_vars));
        d.body.push_back(lit);
      }
      break;
    }
    case SymbolKind::kAction:
    case SymbolKind::kPrimitive:
      return fail("a " + std::string(SymbolKindName(s.kind)) + " symbol has no definition");
  }
  if (d.num_vars > kMaxVariables) return fail("too many variables");
  return d;
}

}  // namespace

Result<Vocabulary> ParseSymbols(std::string_view text, const std::string& source) {
  Vocabulary v;
  const auto lines = SplitLines(text);
  for (size_t li = 0; li < lines.size(); ++li) {
    std::string_view line = lines[li];
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string_view::npos || line[first] == '#') continue;
    const std::string where = Where(source, li);
    const size_t arrow = line.find("<--");
    const std::string_view head = line.substr(0, arrow);
    std::vector<std::string> words = Words(head);
    if (words.size() < 4) {
      return Error::Parse(where + ": expected 'name arity kind range', found '" + std::string(head) + "'");
    }
    Symbol s;
    s.name = words[0];
    const auto arity = ParseObjectId(words[1]);
    if (!arity) return Error::Parse(where + ": arity '" + words[1] + "' is not a non-negative integer");
    s.arity = static_cast<int>(std::min<ObjectId>(*arity, 1000));
    const auto kind = ParseSymbolKind(words[2]);
    if (!kind) return Error::Parse(where + ": unknown symbol kind '" + words[2] + "'");
    s.kind = *kind;
    const std::string& range = words[3];
    if (range == "binary") {
      s.range = SymbolRange::kBinary;
    } else if (range == "integers" || range == "integer") {
      s.range = SymbolRange::kIntegers;
    } else if (range == "integer_set") {
      s.range = SymbolRange::kIntegerSet;
      // The value list: the rest of the head, e.g. "[1,2,3,4]", "[1, 2, 3]" or "[1 2 3]"
      // (MT array syntax: values separated by commas and/or blanks).
      std::string rest;
      for (size_t i = 4; i < words.size(); ++i) rest += (i > 4 ? " " : "") + words[i];
      words.resize(4);
      if (rest.size() < 2 || rest.front() != '[' || rest.back() != ']') {
        return Error::Parse(where + ": integer_set needs its values, as in [1,2,3]");
      }
      const std::string_view list = std::string_view(rest).substr(1, rest.size() - 2);
      size_t i = 0;
      auto skip_blanks = [&]() {
        while (i < list.size() && list[i] == ' ') ++i;
      };
      bool after_comma = false;
      while (true) {
        skip_blanks();
        if (i == list.size() && !after_comma) break;
        size_t j = i;
        while (j < list.size() && list[j] != ',' && list[j] != ' ') ++j;
        const std::string_view item = list.substr(i, j - i);
        const auto value = ParseNumber(item);
        // Range-check before converting: a double outside int's range does not convert.
        if (!value || *value != std::floor(*value) || *value < std::numeric_limits<int>::min() ||
            *value > std::numeric_limits<int>::max()) {
          return Error::Parse(where + ": bad value '" + std::string(item) + "' in the integer set");
        }
        s.range_values.push_back(static_cast<int>(*value));
        i = j;
        skip_blanks();
        after_comma = i < list.size() && list[i] == ',';
        if (after_comma) ++i;
      }
    } else {
      return Error::Parse(where + ": unknown range '" + range + "' (binary, integers or integer_set)");
    }
    if (words.size() > 4) return Error::Parse(where + ": unexpected '" + words[4] + "' after the range");
    if (s.is_derived()) {
      if (arrow == std::string_view::npos) {
        return Error::Parse(where + ": derived symbol '" + s.name + "' needs a definition after '<--'");
      }
      RULELAB_ASSIGN_OR_RETURN(s.definition, ParseDefinition(v, s, line.substr(arrow + 3), where,
                                                            static_cast<int>(arrow) + 4));
    } else if (arrow != std::string_view::npos) {
      return Error::Parse(where + ": " + std::string(SymbolKindName(s.kind)) + " symbol '" + s.name +
                          "' cannot have a definition");
    }
    auto added = v.Add(std::move(s));
    if (!added.ok()) return added.error().WithContext(where);
  }
  return v;
}

Result<Vocabulary> ReadSymbols(const std::string& path) {
  RULELAB_ASSIGN_OR_RETURN(std::string text, ReadFile(path));
  return ParseSymbols(text, path);
}

namespace {

std::string WriteDefinitionLiteral(const Vocabulary& v, const DefinitionLiteral& l) {
  std::string s = l.positive ? "" : "-";
  s += v.at(l.symbol).name + "(";
  for (int i = 0; i < l.arity; ++i) {
    if (i) s += ' ';
    s += VariableName(l.vars[static_cast<size_t>(i)]);
  }
  return s + ")";
}

std::string FreeVariables(const Symbol& s) {
  std::string out;
  for (int var = s.arity; var < s.definition.num_vars; ++var) out += VariableName(var) + " ";
  return out;
}

}  // namespace

std::string WriteDefinition(const Vocabulary& v, const Symbol& s) {
  const Definition& d = s.definition;
  std::string body;
  for (const auto& l : d.body) {
    if (!body.empty()) body += ' ';
    body += WriteDefinitionLiteral(v, l);
  }
  switch (s.kind) {
    case SymbolKind::kConjunction:
      if (!d.quantifier_written) return body;
      return std::string(d.quantifier == Quantifier::kAll ? "All " : "E ") + FreeVariables(s) + body;
    case SymbolKind::kCount: return "Num " + FreeVariables(s) + body;
    case SymbolKind::kTransClosure: return "+ " + v.at(d.base).name;
    case SymbolKind::kSum: return "Sum " + v.at(d.base).name;
    case SymbolKind::kAvg: return "Avg " + v.at(d.base).name;
    case SymbolKind::kMax: return "Max " + v.at(d.base).name;
    case SymbolKind::kFunctionDifference: {
      std::string s2 = v.at(d.subtrahend).name + "(" + VariableName(d.subtrahend_var) + ") " +
                       v.at(d.minuend).name + "(" + VariableName(d.minuend_var) + ")";
      return body.empty() ? s2 : s2 + " " + body;
    }
    case SymbolKind::kAction:
    case SymbolKind::kPrimitive: return "";
  }
  return "";
}

std::string WriteSymbols(const Vocabulary& v) {
  std::string out;
  for (const Symbol& s : v.symbols()) {
    out += s.name + " " + std::to_string(s.arity) + " " + SymbolKindName(s.kind) + " " + SymbolRangeName(s.range);
    if (s.range == SymbolRange::kIntegerSet) {
      out += " [";
      for (size_t i = 0; i < s.range_values.size(); ++i) {
        if (i) out += ',';
        out += std::to_string(s.range_values[i]);
      }
      out += "]";
    }
    if (s.is_derived()) out += "  <-- " + WriteDefinition(v, s);
    out += "\n";
  }
  return out;
}

}  // namespace rulelab::prada
