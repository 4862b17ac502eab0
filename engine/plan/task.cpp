#include "engine/plan/task.h"

#include <algorithm>

#include "engine/formats/prada_text.h"
#include "engine/plan/symbols.h"

namespace rulelab::plan {

const char* TaskKindName(TaskKind kind) {
  switch (kind) {
    case TaskKind::kGoal: return "goal";
    case TaskKind::kLiteralReward: return "literals";
    case TaskKind::kMaximize: return "maximize";
  }
  return "?";
}

namespace {

// The literal as the user wrote it, for error messages.
std::string Written(const prada::RawLiteral& raw) {
  std::string s = raw.negated ? "-" : "";
  s += raw.name + "(";
  for (size_t i = 0; i < raw.args.size(); ++i) s += (i ? " " : "") + raw.args[i];
  s += ")";
  if (!raw.op.empty()) s += raw.op + raw.value;
  return s;
}

Error LiteralError(const prada::RawLiteral& raw, const std::string& what) {
  return Error::Semantic("goal literal '" + Written(raw) + "': " + what, "goal");
}

}  // namespace

Result<std::vector<GoalLiteral>> ParseGoal(const Vocabulary& v, const State& state, std::string_view text) {
  auto raws = prada::ParseLiterals(text, "goal");
  if (!raws.ok()) return Error(ErrorCode::kParseError, raws.error().message(), "goal");
  if (raws->empty()) return Error::InvalidArgument("the goal has no literals", "goal");
  std::vector<GoalLiteral> out;
  std::vector<std::string> written;
  for (const prada::RawLiteral& raw : raws.value()) {
    const auto id = v.Find(raw.name);
    if (!id) return LiteralError(raw, "unknown symbol '" + raw.name + "'");
    const Symbol& s = v.at(*id);
    if (s.is_action()) return LiteralError(raw, "'" + raw.name + "' is an action, not a state symbol");
    if (s.is_function()) {
      return LiteralError(raw, "'" + raw.name + "' is a function; a goal holds predicates (maximise a function with a reward task)");
    }
    if (!raw.op.empty()) return LiteralError(raw, "a goal literal cannot compare ('" + raw.op + "')");
    if (static_cast<int>(raw.args.size()) != s.arity) {
      return LiteralError(raw, "'" + raw.name + "' takes " + std::to_string(s.arity) + " argument" +
                                   (s.arity == 1 ? "" : "s") + ", not " + std::to_string(raw.args.size()));
    }
    GoalLiteral g;
    g.positive = !raw.negated;
    g.atom.symbol = *id;
    g.atom.arity = static_cast<uint8_t>(s.arity);
    for (size_t i = 0; i < raw.args.size(); ++i) {
      const auto o = prada::ParseObjectId(raw.args[i]);
      if (!o) return LiteralError(raw, "'" + raw.args[i] + "' is not an object id");
      if (!state.HasObject(*o)) return LiteralError(raw, "object " + raw.args[i] + " is not in the state");
      g.atom.args[i] = *o;
    }
    for (size_t i = 0; i < out.size(); ++i) {
      if (out[i].atom == g.atom && out[i].positive != g.positive) {
        return Error::Semantic("goal literals '" + written[i] + "' and '" + Written(raw) +
                                   "' contradict each other: the goal can never hold",
                               "goal");
      }
    }
    out.push_back(g);
    written.push_back(Written(raw));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

Result<Task> ParseGoalTask(const Vocabulary& v, const State& state, std::string_view text) {
  Task t;
  t.kind = TaskKind::kGoal;
  RULELAB_ASSIGN_OR_RETURN(t.literals, ParseGoal(v, state, text));
  t.name = std::string(text);
  return t;
}

Status CheckReachable(const Vocabulary& v, const RuleSet& rules, const State& state, const Task& task) {
  if (task.kind == TaskKind::kMaximize) return Status::Ok();
  const std::vector<bool> fluent = FluentSymbols(v, rules);
  RULELAB_ASSIGN_OR_RETURN(Facts facts, Facts::Derive(v, state));
  for (const GoalLiteral& l : task.literals) {
    if (fluent[l.atom.symbol] || Holds(facts, l)) continue;
    return Error::Semantic("goal literal '" + ToString(v, l) + "' can never hold: no rule changes '" +
                               v.at(l.atom.symbol).name + "'" +
                               (v.at(l.atom.symbol).is_derived() ? " or what it is defined from" : "") +
                               ", and it does not hold now",
                           "goal");
  }
  return Status::Ok();
}

bool Holds(const Facts& facts, const GoalLiteral& literal) { return facts.Holds(literal.atom) == literal.positive; }

bool Satisfied(const Facts& facts, const Task& task) {
  if (task.kind == TaskKind::kMaximize) return false;
  for (const GoalLiteral& l : task.literals) {
    if (!Holds(facts, l)) return false;
  }
  return true;
}

double Reward(const Facts& facts, const Task& task) {
  switch (task.kind) {
    case TaskKind::kGoal: return Satisfied(facts, task) ? 1.0 : 0.0;
    case TaskKind::kLiteralReward: {
      double n = 0;
      for (const GoalLiteral& l : task.literals) n += Holds(facts, l) ? 1.0 : 0.0;
      return n;
    }
    case TaskKind::kMaximize: return facts.Value(task.function).value_or(0.0);
  }
  return 0;
}

std::vector<SymbolId> TaskSymbols(const Task& task) {
  std::vector<SymbolId> out;
  if (task.kind == TaskKind::kMaximize) {
    out.push_back(task.function.symbol);
    return out;
  }
  for (const GoalLiteral& l : task.literals) {
    if (std::find(out.begin(), out.end(), l.atom.symbol) == out.end()) out.push_back(l.atom.symbol);
  }
  return out;
}

std::string ToString(const Vocabulary& v, const GoalLiteral& literal) {
  return (literal.positive ? "" : "-") + rulelab::ToString(v, literal.atom);
}

std::string FormatGoal(const Vocabulary& v, const std::vector<GoalLiteral>& literals) {
  std::string s;
  for (size_t i = 0; i < literals.size(); ++i) s += (i ? " " : "") + ToString(v, literals[i]);
  return s;
}

std::string FormatTask(const Vocabulary& v, const Task& task) {
  switch (task.kind) {
    case TaskKind::kGoal: return FormatGoal(v, task.literals);
    case TaskKind::kLiteralReward: return "literals " + FormatGoal(v, task.literals);
    case TaskKind::kMaximize: return "maximize " + rulelab::ToString(v, task.function);
  }
  return "";
}

}  // namespace rulelab::plan
