#include "engine/plan/symbols.h"

namespace rulelab::plan {

std::vector<SymbolId> DefinitionSymbols(const Vocabulary& v, SymbolId s) {
  std::vector<SymbolId> out;
  const Symbol& sym = v.at(s);
  if (!sym.is_derived()) return out;
  const Definition& d = sym.definition;
  auto add = [&](SymbolId x) {
    for (SymbolId y : out) {
      if (y == x) return;
    }
    out.push_back(x);
  };
  for (const DefinitionLiteral& l : d.body) add(l.symbol);
  switch (sym.kind) {
    case SymbolKind::kTransClosure:
    case SymbolKind::kSum:
    case SymbolKind::kAvg:
    case SymbolKind::kMax: add(d.base); break;
    case SymbolKind::kFunctionDifference:
      add(d.minuend);
      add(d.subtrahend);
      break;
    default: break;
  }
  return out;
}

std::vector<bool> FluentSymbols(const Vocabulary& v, const RuleSet& rules) {
  std::vector<bool> fluent(v.size(), false);
  for (const Rule& r : rules.rules) {
    for (const Outcome& o : r.outcomes) {
      for (const Literal& l : o.changes) fluent[l.symbol] = true;
    }
  }
  // The derivation order lists every derived symbol after those it is defined from.
  for (SymbolId s : v.derivation_order()) {
    for (SymbolId d : DefinitionSymbols(v, s)) {
      if (fluent[d]) fluent[s] = true;
    }
  }
  return fluent;
}

std::vector<bool> WithDependencies(const Vocabulary& v, const std::vector<SymbolId>& roots) {
  std::vector<bool> needed(v.size(), false);
  std::vector<SymbolId> stack(roots.begin(), roots.end());
  while (!stack.empty()) {
    const SymbolId s = stack.back();
    stack.pop_back();
    if (s >= v.size() || needed[s]) continue;
    needed[s] = true;
    for (SymbolId d : DefinitionSymbols(v, s)) stack.push_back(d);
  }
  return needed;
}

}  // namespace rulelab::plan
