#include "engine/logic/rule.h"

#include <algorithm>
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

bool CanonicalLess(const Literal& a, const Literal& b) {
  return std::forward_as_tuple(LiteralClass(a), a.symbol, a.args, a.relation, a.value) <
         std::forward_as_tuple(LiteralClass(b), b.symbol, b.args, b.relation, b.value);
}

void SortUnique(std::vector<Literal>& ls) {
  std::sort(ls.begin(), ls.end(), CanonicalLess);
  ls.erase(std::unique(ls.begin(), ls.end()), ls.end());
}

}  // namespace

void Canonicalize(Rule& rule) {
  SortUnique(rule.context);
  for (auto& o : rule.outcomes) SortUnique(o.changes);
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
