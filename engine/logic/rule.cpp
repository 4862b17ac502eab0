#include "engine/logic/rule.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <tuple>

namespace rulelab {

bool IsComparison(Relation r) {
  return r == Relation::kEqual || r == Relation::kLess || r == Relation::kLessEqual ||
         r == Relation::kGreater || r == Relation::kGreaterEqual || r == Relation::kAnyValue;
}

int Rule::NumVariables() const {
  int n = 0;
  auto visit = [&](const Literal& l) {
    for (int i = 0; i < l.arity; ++i) {
      if (l.args[static_cast<size_t>(i)].is_var()) n = std::max(n, l.args[static_cast<size_t>(i)].var() + 1);
    }
  };
  visit(action);
  for (const auto& l : context) visit(l);
  for (const auto& o : outcomes) {
    for (const auto& l : o.changes) visit(l);
  }
  return n;
}

std::vector<int> Rule::DeicticReferences() const {
  std::vector<bool> is_action_var(kMaxVariables, false);
  for (int i = 0; i < action.arity; ++i) {
    if (action.args[static_cast<size_t>(i)].is_var()) is_action_var[static_cast<size_t>(action.args[static_cast<size_t>(i)].var())] = true;
  }
  std::vector<int> refs;
  for (const auto& l : context) {
    for (int i = 0; i < l.arity; ++i) {
      const Term t = l.args[static_cast<size_t>(i)];
      if (t.is_var() && !is_action_var[static_cast<size_t>(t.var())] &&
          std::find(refs.begin(), refs.end(), t.var()) == refs.end()) {
        refs.push_back(t.var());
      }
    }
  }
  std::sort(refs.begin(), refs.end());
  return refs;
}

std::vector<int> Rule::NegatedOnlyReferences() const {
  std::vector<int> refs = DeicticReferences();
  std::erase_if(refs, [&](int var) {
    for (const auto& l : context) {
      if (l.relation == Relation::kFalse) continue;
      for (int i = 0; i < l.arity; ++i) {
        if (l.args[static_cast<size_t>(i)] == Term::Var(var)) return true;
      }
    }
    return false;
  });
  return refs;
}

int Rule::Penalty() const {
  size_t n = context.size();
  for (const auto& o : outcomes) n += o.changes.size();
  return static_cast<int>(n);
}

namespace {

// libPRADA's order: positive predicate literals, then function literals, then negated ones.
int LiteralClass(const Literal& l) {
  if (l.relation == Relation::kTrue) return 0;
  if (l.relation == Relation::kFalse) return 2;
  return 1;
}

}  // namespace

bool CanonicalLess(const Literal& a, const Literal& b) {
  return std::forward_as_tuple(LiteralClass(a), a.symbol, a.args, a.relation, a.value) <
         std::forward_as_tuple(LiteralClass(b), b.symbol, b.args, b.relation, b.value);
}

void CanonicalizeLiterals(std::vector<Literal>& ls) {
  // Rules are mostly edited one literal at a time, so the list is often sorted already.
  if (!std::is_sorted(ls.begin(), ls.end(), CanonicalLess)) std::sort(ls.begin(), ls.end(), CanonicalLess);
  ls.erase(std::unique(ls.begin(), ls.end()), ls.end());
}

void Canonicalize(Rule& rule) {
  CanonicalizeLiterals(rule.context);
  for (auto& o : rule.outcomes) CanonicalizeLiterals(o.changes);
}

Status ValidateRule(const Vocabulary& v, const Rule& r, double tolerance) {
  auto arity_ok = [&](const Literal& l) -> Status {
    if (l.symbol >= v.size()) return Error::InvalidArgument("unknown symbol id " + std::to_string(l.symbol));
    const Symbol& s = v.at(l.symbol);
    if (l.arity != s.arity) {
      return Error::InvalidArgument("'" + s.name + "' takes " + std::to_string(s.arity) + " arguments, not " +
                                    std::to_string(l.arity));
    }
    for (int i = 0; i < l.arity; ++i) {
      const Term t = l.args[static_cast<size_t>(i)];
      if (t.is_var() && t.var() >= kMaxVariables) return Error::Unsupported("too many variables");
    }
    return Status::Ok();
  };
  RULELAB_RETURN_IF_ERROR(arity_ok(r.action));
  if (!v.at(r.action.symbol).is_action()) {
    return Error::InvalidArgument("'" + v.at(r.action.symbol).name + "' is not an action symbol");
  }
  if (r.action.relation != Relation::kTrue) return Error::InvalidArgument("the action is a plain atom");
  std::vector<bool> bound(kMaxVariables, false);
  auto bind = [&](const Literal& l) {
    for (int i = 0; i < l.arity; ++i) {
      if (l.args[static_cast<size_t>(i)].is_var()) bound[static_cast<size_t>(l.args[static_cast<size_t>(i)].var())] = true;
    }
  };
  bind(r.action);
  for (const Literal& l : r.context) {
    RULELAB_RETURN_IF_ERROR(arity_ok(l));
    const Symbol& s = v.at(l.symbol);
    const std::string text = ToString(v, l);
    if (s.is_action()) return Error::InvalidArgument("action '" + s.name + "' used in a context");
    if (s.is_predicate() && l.is_function_literal()) {
      return Error::InvalidArgument("'" + text + "': predicate '" + s.name + "' cannot be compared with a number");
    }
    if (s.is_function() && !IsComparison(l.relation)) {
      return Error::InvalidArgument("'" + text + "': a context compares function '" + s.name +
                                    "' with = < <= > >= or =?");
    }
    bind(l);
  }
  double sum = r.noise_probability;
  auto probability_ok = [&](double p) { return p >= 0 && p <= 1 + tolerance; };
  if (!probability_ok(r.noise_probability)) {
    return Error::InvalidArgument("noise probability " + FormatNumber(r.noise_probability) + " is not in [0, 1]");
  }
  for (const Outcome& o : r.outcomes) {
    if (!probability_ok(o.probability)) {
      return Error::InvalidArgument("outcome probability " + FormatNumber(o.probability) + " is not in [0, 1]");
    }
    sum += o.probability;
    for (const Literal& l : o.changes) {
      RULELAB_RETURN_IF_ERROR(arity_ok(l));
      const Symbol& s = v.at(l.symbol);
      const std::string text = ToString(v, l);
      if (!s.is_primitive()) {
        return Error::InvalidArgument("outcome '" + text + "' changes " + SymbolKindName(s.kind) + " symbol '" +
                                      s.name + "'; outcomes change only primitives");
      }
      if (s.is_predicate() && l.is_function_literal()) {
        return Error::InvalidArgument("outcome '" + text + "': predicate '" + s.name + "' takes no value");
      }
      if (s.is_function() && l.relation != Relation::kEqual && l.relation != Relation::kIncrement) {
        return Error::InvalidArgument("outcome '" + text + "': a function is set with '=' or changed with '+='");
      }
      for (int i = 0; i < l.arity; ++i) {
        const Term t = l.args[static_cast<size_t>(i)];
        if (t.is_var() && !bound[static_cast<size_t>(t.var())]) {
          return Error::InvalidArgument("outcome variable " + VariableName(t.var()) + " in '" + text +
                                        "' is bound by neither the action nor the context");
        }
      }
    }
  }
  if (std::fabs(sum - 1.0) > tolerance) {
    return Error::InvalidArgument("outcome probabilities sum to " + FormatNumber(sum) + ", not 1");
  }
  return Status::Ok();
}

std::string ToString(const Vocabulary&, const Term& t) {
  return t.is_var() ? VariableName(t.var()) : std::to_string(t.object());
}

std::string ToString(const Vocabulary& v, const Literal& l) {
  std::string s;
  if (l.relation == Relation::kFalse) s += '-';
  s += v.at(l.symbol).name;
  s += '(';
  for (int i = 0; i < l.arity; ++i) {
    if (i) s += ' ';
    s += ToString(v, l.args[static_cast<size_t>(i)]);
  }
  s += ')';
  switch (l.relation) {
    case Relation::kTrue:
    case Relation::kFalse: break;
    case Relation::kEqual: s += "=" + FormatNumber(l.value); break;
    case Relation::kLess: s += "<" + FormatNumber(l.value); break;
    case Relation::kLessEqual: s += "<=" + FormatNumber(l.value); break;
    case Relation::kGreater: s += ">" + FormatNumber(l.value); break;
    case Relation::kGreaterEqual: s += ">=" + FormatNumber(l.value); break;
    case Relation::kAnyValue: s += "=?"; break;
    case Relation::kIncrement: s += "+=" + FormatNumber(l.value); break;
  }
  return s;
}

std::string ToString(const Vocabulary& v, const std::vector<Literal>& ls) {
  std::string s;
  for (size_t i = 0; i < ls.size(); ++i) {
    if (i) s += ' ';
    s += ToString(v, ls[i]);
  }
  return s;
}

}  // namespace rulelab

namespace rulelab {

namespace {
std::string Probability(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", p);
  return buf;
}
}  // namespace

std::string FormatRule(const Vocabulary& v, const Rule& rule) {
  std::string s = ToString(v, rule.action) + " : " + (rule.context.empty() ? "--" : ToString(v, rule.context)) + "\n";
  for (const Outcome& o : rule.outcomes) {
    s += "    " + Probability(o.probability) + "  " + (o.changes.empty() ? "<no-change>" : ToString(v, o.changes)) + "\n";
  }
  s += "    " + Probability(rule.noise_probability) + "  <noise>\n";
  return s;
}

std::string FormatRuleSet(const Vocabulary& v, const RuleSet& rules) {
  std::string s;
  for (const Rule& r : rules.rules) s += FormatRule(v, r) + "\n";
  s += "default : --\n    " + Probability(1 - rules.default_noise_probability) + "  <no-change>\n    " +
       Probability(rules.default_noise_probability) + "  <noise>\n";
  return s;
}

}  // namespace rulelab
