#include "engine/logic/vocabulary.h"

#include <cctype>

namespace rulelab {

const char* SymbolKindName(SymbolKind kind) {
  switch (kind) {
    case SymbolKind::kAction: return "action";
    case SymbolKind::kPrimitive: return "primitive";
    case SymbolKind::kConjunction: return "conjunction";
    case SymbolKind::kTransClosure: return "transclosure";
    case SymbolKind::kCount: return "count";
    case SymbolKind::kSum: return "sum";
    case SymbolKind::kAvg: return "avg";
    case SymbolKind::kMax: return "max";
    case SymbolKind::kFunctionDifference: return "function_difference";
  }
  return "primitive";
}

std::optional<SymbolKind> ParseSymbolKind(const std::string& name) {
  static const std::pair<const char*, SymbolKind> kKinds[] = {
      {"action", SymbolKind::kAction},
      {"primitive", SymbolKind::kPrimitive},
      {"conjunction", SymbolKind::kConjunction},
      {"transclosure", SymbolKind::kTransClosure},
      {"count", SymbolKind::kCount},
      {"sum", SymbolKind::kSum},
      {"avg", SymbolKind::kAvg},
      {"max", SymbolKind::kMax},
      {"function_difference", SymbolKind::kFunctionDifference},
  };
  for (const auto& [n, k] : kKinds) {
    if (name == n) return k;
  }
  return std::nullopt;
}

const char* SymbolRangeName(SymbolRange range) {
  switch (range) {
    case SymbolRange::kBinary: return "binary";
    case SymbolRange::kIntegers: return "integers";
    case SymbolRange::kIntegerSet: return "integer_set";
  }
  return "binary";
}

namespace {
constexpr const char* kLibPradaNames[] = {"X", "Y", "Z", "V", "W", "U"};
constexpr int kNumLibPradaNames = 6;
}  // namespace

std::string VariableName(int var) {
  if (var < kNumLibPradaNames) return kLibPradaNames[var];
  // Then A, B, C, ... skipping the six above.
  int k = var - kNumLibPradaNames;
  for (char c = 'A'; c <= 'Z'; ++c) {
    if (c == 'X' || c == 'Y' || c == 'Z' || c == 'V' || c == 'W' || c == 'U') continue;
    if (k-- == 0) return std::string(1, c);
  }
  return "V" + std::to_string(var);
}

std::optional<int> ParseVariableName(const std::string& name) {
  for (int v = 0; v < kMaxVariables; ++v) {
    if (VariableName(v) == name) return v;
  }
  return std::nullopt;
}

std::optional<SymbolId> Vocabulary::Find(const std::string& name) const {
  auto it = by_name_.find(name);
  if (it == by_name_.end()) return std::nullopt;
  return it->second;
}

namespace {

bool ValidName(const std::string& name) {
  if (name.empty()) return false;
  if (!std::isalpha(static_cast<unsigned char>(name[0])) && name[0] != '_') return false;
  for (char c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') return false;
  }
  return true;
}

}  // namespace

Result<SymbolId> Vocabulary::Add(Symbol s) {
  if (!ValidName(s.name)) return Error::InvalidArgument("bad symbol name '" + s.name + "'");
  if (by_name_.count(s.name)) return Error::InvalidArgument("symbol '" + s.name + "' defined twice");
  if (s.arity < 0 || s.arity > kMaxArity) {
    return Error::Unsupported("symbol '" + s.name + "' has arity " + std::to_string(s.arity) +
                              "; rulelab supports arity 0 to " + std::to_string(kMaxArity));
  }
  if (symbols_.size() >= 65535) return Error::Unsupported("more than 65535 symbols");
  if (s.is_action() && s.is_function()) {
    return Error::InvalidArgument("action '" + s.name + "' must have range binary");
  }
  if (s.range != SymbolRange::kIntegerSet && !s.range_values.empty()) {
    return Error::InvalidArgument("symbol '" + s.name + "' lists values but is not integer_set");
  }
  const std::string& n = s.name;
  Definition& d = s.definition;
  auto known = [&](SymbolId id) { return id < symbols_.size(); };
  auto fail = [&](const std::string& why) {
    return Error::InvalidArgument("definition of '" + n + "': " + why);
  };
  if (s.is_derived()) {
    if (d.num_vars < s.arity) d.num_vars = s.arity;
    if (d.num_vars > kMaxVariables) return fail("uses more than " + std::to_string(kMaxVariables) + " variables");
    for (const auto& lit : d.body) {
      if (!known(lit.symbol)) return fail("refers to a symbol not defined before it");
      const Symbol& b = symbols_[lit.symbol];
      if (b.is_action()) return fail("uses action '" + b.name + "'");
      if (b.is_function()) return fail("'" + b.name + "' is a function; only predicates may appear here");
      if (lit.arity != b.arity) {
        return fail("'" + b.name + "' takes " + std::to_string(b.arity) + " arguments, not " +
                    std::to_string(lit.arity));
      }
      for (int i = 0; i < lit.arity; ++i) {
        if (lit.vars[i] < 0 || lit.vars[i] >= d.num_vars) return fail("bad variable");
      }
    }
  }
  switch (s.kind) {
    case SymbolKind::kAction:
    case SymbolKind::kPrimitive:
      break;
    case SymbolKind::kConjunction:
      if (s.is_function()) return fail("a conjunction is a predicate (range binary)");
      if (d.body.empty()) return fail("empty conjunction");
      break;
    case SymbolKind::kCount:
      if (!s.is_function()) return fail("a count is a function (range integers)");
      if (d.body.empty()) return fail("nothing to count");
      if (d.num_vars == s.arity) return fail("a count needs a counted variable");
      break;
    case SymbolKind::kTransClosure: {
      if (s.is_function() || s.arity != 2) return fail("a transitive closure is a binary predicate of arity 2");
      if (!known(d.base)) return fail("unknown base relation");
      const Symbol& b = symbols_[d.base];
      if (b.is_action() || b.is_function() || b.arity != 2) {
        return fail("base '" + b.name + "' must be a predicate of arity 2");
      }
      break;
    }
    case SymbolKind::kSum:
    case SymbolKind::kAvg:
    case SymbolKind::kMax: {
      if (!s.is_function() || s.arity != 0) return fail("an aggregate is a function of arity 0");
      if (!known(d.base)) return fail("unknown aggregated function");
      const Symbol& b = symbols_[d.base];
      if (!b.is_function() || b.arity != 1) return fail("'" + b.name + "' must be a function of arity 1");
      break;
    }
    case SymbolKind::kFunctionDifference: {
      if (!s.is_function()) return fail("a function difference is a function");
      for (SymbolId f : {d.minuend, d.subtrahend}) {
        if (!known(f)) return fail("unknown function");
        const Symbol& b = symbols_[f];
        if (!b.is_function() || b.arity != 1) return fail("'" + b.name + "' must be a function of arity 1");
      }
      if (d.minuend_var < 0 || d.minuend_var >= d.num_vars || d.subtrahend_var < 0 ||
          d.subtrahend_var >= d.num_vars) {
        return fail("bad variable");
      }
      break;
    }
  }
  const SymbolId id = static_cast<SymbolId>(symbols_.size());
  by_name_[s.name] = id;
  if (s.is_derived()) derivation_order_.push_back(id);
  symbols_.push_back(std::move(s));
  return id;
}

std::vector<SymbolId> Vocabulary::ActionSymbols() const {
  std::vector<SymbolId> out;
  for (size_t i = 0; i < symbols_.size(); ++i) {
    if (symbols_[i].is_action()) out.push_back(static_cast<SymbolId>(i));
  }
  return out;
}

std::vector<SymbolId> Vocabulary::PrimitiveSymbols() const {
  std::vector<SymbolId> out;
  for (size_t i = 0; i < symbols_.size(); ++i) {
    if (symbols_[i].is_primitive()) out.push_back(static_cast<SymbolId>(i));
  }
  return out;
}

}  // namespace rulelab
