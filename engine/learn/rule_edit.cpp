#include "engine/learn/rule_edit.h"

#include <algorithm>
#include <array>
#include <cstring>

namespace rulelab::learn {

namespace {

void Rename(Literal& l, const std::array<int, kMaxVariables>& map) {
  for (int i = 0; i < l.arity; ++i) {
    Term& t = l.args[static_cast<size_t>(i)];
    if (t.is_var()) t = Term::Var(map[static_cast<size_t>(t.var())]);
  }
}

// The rule's action and context (its outcomes are dropped by Normalize anyway: copying them
// is most of the cost of an edit).
Rule ContextOnly(const Rule& rule) {
  Rule r;
  r.action = rule.action;
  r.context = rule.context;
  return r;
}

bool SameAtom(const Literal& a, const Literal& b) {
  return a.symbol == b.symbol && a.arity == b.arity && a.args == b.args;
}

}  // namespace

std::vector<int> ActionVariables(const Rule& rule) {
  std::vector<int> vars;
  for (int i = 0; i < rule.action.arity; ++i) {
    const Term t = rule.action.args[static_cast<size_t>(i)];
    if (t.is_var() && std::find(vars.begin(), vars.end(), t.var()) == vars.end()) vars.push_back(t.var());
  }
  std::sort(vars.begin(), vars.end());
  return vars;
}

std::vector<int> RuleVariables(const Rule& rule) {
  std::vector<int> vars = ActionVariables(rule);
  for (int v : rule.DeicticReferences()) vars.push_back(v);
  return vars;
}

std::array<bool, kMaxVariables> UsedVariables(const Rule& rule) {
  std::array<bool, kMaxVariables> used{};
  auto mark = [&](const Literal& l) {
    for (int i = 0; i < l.arity; ++i) {
      if (l.args[static_cast<size_t>(i)].is_var()) used[static_cast<size_t>(l.args[static_cast<size_t>(i)].var())] = true;
    }
  };
  mark(rule.action);
  for (const auto& l : rule.context) mark(l);
  return used;
}

int FreshVariable(const Rule& rule) {
  const std::array<bool, kMaxVariables> used = UsedVariables(rule);
  for (int v = 0; v < kMaxVariables; ++v) {
    if (!used[static_cast<size_t>(v)]) return v;
  }
  return -1;
}

void Normalize(Rule& rule) { Normalize(rule, nullptr); }

void Normalize(Rule& rule, std::array<int, kMaxVariables>* renamed) {
  rule.outcomes.clear();
  rule.noise_probability = 0;
  std::array<int, kMaxVariables> map;
  map.fill(-1);
  int next = 0;
  for (int i = 0; i < rule.action.arity; ++i) {
    const Term t = rule.action.args[static_cast<size_t>(i)];
    if (t.is_var() && map[static_cast<size_t>(t.var())] < 0) map[static_cast<size_t>(t.var())] = next++;
  }
  // Sort the context with every reference replaced by one placeholder, then number the
  // references by first appearance in that order (ties keep their original order).
  constexpr int kPlaceholder = kMaxVariables - 1;
  const size_t n = rule.context.size();
  bool has_references = false;
  std::vector<Literal> masked(rule.context);
  for (Literal& l : masked) {
    for (int a = 0; a < l.arity; ++a) {
      Term& t = l.args[static_cast<size_t>(a)];
      if (!t.is_var()) continue;
      if (map[static_cast<size_t>(t.var())] < 0) {
        t = Term::Var(kPlaceholder);
        has_references = true;
      } else {
        t = Term::Var(map[static_cast<size_t>(t.var())]);
      }
    }
  }
  if (has_references) {
    std::vector<uint32_t> order(n);
    for (uint32_t i = 0; i < n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
      if (CanonicalLess(masked[a], masked[b])) return true;
      if (CanonicalLess(masked[b], masked[a])) return false;
      return a < b;
    });
    for (uint32_t k : order) {
      const Literal& l = rule.context[k];
      for (int a = 0; a < l.arity; ++a) {
        const Term t = l.args[static_cast<size_t>(a)];
        if (t.is_var() && map[static_cast<size_t>(t.var())] < 0) map[static_cast<size_t>(t.var())] = next++;
      }
    }
  }
  Rename(rule.action, map);
  for (auto& l : rule.context) Rename(l, map);
  CanonicalizeLiterals(rule.context);
  if (renamed) *renamed = map;
}

std::string ContextKey(const Rule& rule) {
  std::string key;
  auto put = [&](const Literal& l) {
    char buf[4 + kMaxArity * 4 + 1 + 8];
    size_t n = 0;
    std::memcpy(buf + n, &l.symbol, sizeof l.symbol);
    n += sizeof l.symbol;
    buf[n++] = static_cast<char>(l.arity);
    buf[n++] = static_cast<char>(l.relation);
    for (int i = 0; i < l.arity; ++i) {
      const int32_t raw = l.args[static_cast<size_t>(i)].raw();
      std::memcpy(buf + n, &raw, sizeof raw);
      n += sizeof raw;
    }
    std::memcpy(buf + n, &l.value, sizeof l.value);
    n += sizeof l.value;
    key.append(buf, n);
  };
  put(rule.action);
  for (const auto& l : rule.context) put(l);
  return key;
}

bool ContextHas(const Rule& rule, const Literal& l) {
  return std::find(rule.context.begin(), rule.context.end(), l) != rule.context.end();
}

bool ContradictsContext(const Rule& rule, const Literal& l) {
  for (const Literal& c : rule.context) {
    if (!SameAtom(c, l)) continue;
    if (!l.is_function_literal() && !c.is_function_literal() && c.relation != l.relation) return true;
    if (l.relation == Relation::kEqual && c.relation == Relation::kEqual && c.value != l.value) return true;
  }
  return false;
}

Rule WithLiteral(const Rule& rule, const Literal& l) {
  Rule r = ContextOnly(rule);
  r.context.push_back(l);
  Normalize(r);
  return r;
}

Rule WithoutLiteral(const Rule& rule, size_t i) {
  Rule r = ContextOnly(rule);
  r.context.erase(r.context.begin() + static_cast<long>(i));
  Normalize(r);
  return r;
}

Rule WithoutVariable(const Rule& rule, int var) {
  Rule r = ContextOnly(rule);
  std::erase_if(r.context, [&](const Literal& l) {
    for (int i = 0; i < l.arity; ++i) {
      const Term t = l.args[static_cast<size_t>(i)];
      if (t.is_var() && t.var() == var) return true;
    }
    return false;
  });
  Normalize(r);
  return r;
}

Rule WithReplacedLiteral(const Rule& rule, size_t i, const Literal& l) {
  Rule r = ContextOnly(rule);
  r.context[i] = l;
  Normalize(r);
  return r;
}

Literal PredicateLiteral(SymbolId s, const std::vector<int>& vars, bool positive) {
  Literal l;
  l.symbol = s;
  l.arity = static_cast<uint8_t>(vars.size());
  for (size_t i = 0; i < vars.size(); ++i) l.args[i] = Term::Var(vars[i]);
  l.relation = positive ? Relation::kTrue : Relation::kFalse;
  return l;
}

Literal PredicateLiteral(SymbolId s, std::initializer_list<int> vars, bool positive) {
  return PredicateLiteral(s, std::vector<int>(vars), positive);
}

Literal Comparison(SymbolId f, const std::vector<int>& vars, Relation r, double value) {
  Literal l = PredicateLiteral(f, vars, true);
  l.relation = r;
  l.value = r == Relation::kAnyValue ? 0 : value;
  return l;
}

}  // namespace rulelab::learn
