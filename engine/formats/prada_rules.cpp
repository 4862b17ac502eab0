#include "engine/formats/prada_rules.h"

#include <algorithm>
#include <cmath>

#include "engine/formats/prada_text.h"

namespace rulelab::prada {

namespace {

constexpr double kProbabilitySumTolerance = 1e-6;
// In libPRADA's rules files ids below 10 are variables (X Y Z V W U, or the digits 0-9) and
// objects are 10 and up.
constexpr ObjectId kFirstObjectId = 10;

std::string_view Trim(std::string_view s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string_view::npos) return {};
  const size_t b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

// Maps the literal syntax to a rule literal: symbol, arity and arguments (variables or
// objects), and the relation its operator denotes. Whether that relation is allowed where
// the literal stands (context or outcome) is ValidateRule's business.
Result<Literal> ToRuleLiteral(const Vocabulary& v, const RawLiteral& raw, const std::string& where) {
  RULELAB_ASSIGN_OR_RETURN(SymbolId id, ResolveSymbol(v, raw, where));
  const std::string at = where + ":" + std::to_string(raw.column) + ": ";
  Literal l;
  l.symbol = id;
  l.arity = static_cast<uint8_t>(raw.args.size());
  for (size_t i = 0; i < raw.args.size(); ++i) {
    const auto o = ParseObjectId(raw.args[i]);
    if (const auto var = ParseVariableName(raw.args[i])) {
      l.args[i] = Term::Var(*var);
    } else if (o && *o < kFirstObjectId) {
      l.args[i] = Term::Var(*o);  // libPRADA writes variables 6..9 as digits
    } else if (o) {
      l.args[i] = Term::Object(*o);
    } else {
      return Error::Parse(at + "argument '" + raw.args[i] + "' of '" + raw.name +
                          "' is neither a variable (X Y Z V W U ...) nor an object id");
    }
  }
  const std::string& op = raw.op;
  if (op.empty()) {
    l.relation = raw.negated ? Relation::kFalse : Relation::kTrue;
    return l;
  }
  if (op == "=?") {
    l.relation = Relation::kAnyValue;
    return l;
  }
  l.value = *ParseNumber(raw.value);  // ParseLiterals has checked the number
  if (op == "=") l.relation = Relation::kEqual;
  else if (op == "<") l.relation = Relation::kLess;
  else if (op == "<=") l.relation = Relation::kLessEqual;
  else if (op == ">") l.relation = Relation::kGreater;
  else if (op == ">=") l.relation = Relation::kGreaterEqual;
  else if (op == "+=") l.relation = Relation::kIncrement;
  else return Error::Parse(at + "unknown operator '" + op + "'");
  return l;
}

// A rule as read, before validation.
struct RuleText {
  size_t line = 0;
  bool has_action = false;
  bool is_default = false;
  Rule rule;
  bool has_noise = false;
  double no_change = 0;     // default rule
  bool has_no_change = false;
};

}  // namespace

Result<RuleSet> ParseRules(const Vocabulary& v, std::string_view text, const std::string& source) {
  RuleSet out;
  bool have_default = false;
  long declared = -1;
  const auto lines = SplitLines(text);
  std::vector<RuleText> rules;
  enum class Section { kNone, kAction, kContext, kOutcomes } section = Section::kNone;
  size_t declared_line = 0;
  for (size_t li = 0; li < lines.size(); ++li) {
    const std::string_view line = Trim(lines[li]);
    const std::string where = Where(source, li);
    if (line.empty()) continue;
    if (line.front() == '#') {
      // "#rules = N" declares the count; other comment lines ("# Rule #k ...") are skipped.
      const std::string_view body = Trim(line.substr(1));
      if (body.substr(0, 5) == "rules") {
        const std::string_view rest = Trim(body.substr(5));
        if (!rest.empty() && rest.front() == '=') {
          const auto n = ParseObjectId(Trim(rest.substr(1)));
          if (!n) return Error::Parse(where + ": bad rule count '" + std::string(Trim(rest.substr(1))) + "'");
          declared = *n;
          declared_line = li;
        }
      }
      continue;
    }
    if (line == "ACTION:") {
      rules.emplace_back();
      rules.back().line = li;
      section = Section::kAction;
      continue;
    }
    if (line == "CONTEXT:" || line == "OUTCOMES:") {
      if (rules.empty() || !rules.back().has_action) {
        return Error::Parse(where + ": '" + std::string(line) + "' before the rule's ACTION:");
      }
      section = line == "CONTEXT:" ? Section::kContext : Section::kOutcomes;
      continue;
    }
    const int column = static_cast<int>(line.data() - lines[li].data()) + 1;
    switch (section) {
      case Section::kNone:
        return Error::Parse(where + ": expected 'ACTION:', found '" + std::string(line) + "'");
      case Section::kAction: {
        RuleText& rt = rules.back();
        if (rt.has_action) return Error::Parse(where + ": a rule has one action; expected 'CONTEXT:'");
        rt.has_action = true;
        if (line == "default()") {
          rt.is_default = true;
          break;
        }
        RULELAB_ASSIGN_OR_RETURN(auto raws, ParseLiterals(line, where, column));
        if (raws.size() != 1) return Error::Parse(where + ": expected one action literal");
        RULELAB_ASSIGN_OR_RETURN(rt.rule.action, ToRuleLiteral(v, raws[0], where));
        break;
      }
      case Section::kContext: {
        if (line == "--") break;
        RULELAB_ASSIGN_OR_RETURN(auto raws, ParseLiterals(line, where, column));
        for (const RawLiteral& raw : raws) {
          RULELAB_ASSIGN_OR_RETURN(Literal l, ToRuleLiteral(v, raw, where));
          rules.back().rule.context.push_back(l);
        }
        if (rules.back().is_default && !rules.back().rule.context.empty()) {
          return Error::Parse(where + ": the default rule has no context");
        }
        break;
      }
      case Section::kOutcomes: {
        RuleText& rt = rules.back();
        const size_t space = line.find_first_of(" \t");
        const std::string_view number = line.substr(0, space);
        const auto p = ParseNumber(number);
        if (!p || *p < 0 || *p > 1 + kProbabilitySumTolerance) {
          return Error::Parse(where + ":" + std::to_string(column) + ": bad outcome probability '" +
                              std::string(number) + "' (a number in [0, 1])");
        }
        const std::string_view rest = space == std::string_view::npos ? std::string_view{} : Trim(line.substr(space));
        if (rest == "<noise>") {
          if (rt.has_noise) return Error::Parse(where + ": a second <noise> outcome");
          rt.has_noise = true;
          rt.rule.noise_probability = *p;
        } else if (rt.is_default) {
          if (rest != "<no-change>") return Error::Parse(where + ": the default rule has only <no-change> and <noise>");
          rt.has_no_change = true;
          rt.no_change = *p;
        } else {
          Outcome o;
          o.probability = *p;
          if (rest != "<no-change>") {
            if (rest.empty()) return Error::Parse(where + ": outcome without changes (write <no-change>)");
            const int rest_column = static_cast<int>(rest.data() - lines[li].data()) + 1;
            RULELAB_ASSIGN_OR_RETURN(auto raws, ParseLiterals(rest, where, rest_column));
            for (const RawLiteral& raw : raws) {
              RULELAB_ASSIGN_OR_RETURN(Literal l, ToRuleLiteral(v, raw, where));
              o.changes.push_back(l);
            }
          }
          rt.rule.outcomes.push_back(std::move(o));
        }
        break;
      }
    }
  }
  for (RuleText& rt : rules) {
    const std::string where = Where(source, rt.line);
    if (!rt.has_action) return Error::Parse(where + ": rule without an action");
    if (rt.is_default) {
      if (have_default) return Error::Parse(where + ": a second default rule");
      have_default = true;
      if (std::fabs(rt.no_change + rt.rule.noise_probability - 1.0) > kProbabilitySumTolerance) {
        return Error::Parse(where + ": default rule probabilities do not sum to 1");
      }
      // Within the tolerance the noise may exceed 1 by rounding; keep it a probability, since
      // the default rule is written back as 1 - noise and noise.
      out.default_noise_probability = std::clamp(rt.rule.noise_probability, 0.0, 1.0);
      continue;
    }
    if (Status ok = ValidateRule(v, rt.rule, kProbabilitySumTolerance); !ok) {
      return Error::Parse(where + ": " + ok.error().message());
    }
    Canonicalize(rt.rule);
    out.rules.push_back(std::move(rt.rule));
  }
  if (declared >= 0 && static_cast<size_t>(declared) != rules.size()) {
    return Error::Parse(Where(source, declared_line) + ": the file declares " + std::to_string(declared) +
                        " rules but holds " + std::to_string(rules.size()));
  }
  return out;
}

Result<RuleSet> ReadRules(const Vocabulary& v, const std::string& path) {
  RULELAB_ASSIGN_OR_RETURN(std::string text, ReadFile(path));
  return ParseRules(v, text, path);
}

namespace {

std::string WriteRule(const Vocabulary& v, const Rule* r, double default_noise, size_t k, size_t n) {
  std::string s = "# Rule #" + std::to_string(k) + "  (" + std::to_string(k + 1) + " out of " + std::to_string(n) + ")\n";
  s += "ACTION:\n  ";
  s += r ? ToString(v, r->action) : "default()";
  s += "\nCONTEXT:\n  ";
  if (!r || r->context.empty()) {
    s += "--";
  } else {
    for (const auto& l : r->context) s += ToString(v, l) + " ";
  }
  s += "\nOUTCOMES:\n";
  if (!r) {
    s += "  " + FormatNumber(1 - default_noise) + " <no-change>\n";
    s += "  " + FormatNumber(default_noise) + " <noise>\n";
    return s;
  }
  for (const auto& o : r->outcomes) {
    s += "  " + FormatNumber(o.probability) + " ";
    if (o.changes.empty()) {
      s += "<no-change>";
    } else {
      for (const auto& l : o.changes) s += ToString(v, l) + " ";
    }
    s += "\n";
  }
  s += "  " + FormatNumber(r->noise_probability) + " <noise>\n";
  return s;
}

}  // namespace

std::vector<PradaReaderProblem> PradaReaderProblems(const Vocabulary& v, const RuleSet& rules) {
  // libPRADA's reader knows these variable letters only (variable__char2digit).
  constexpr int kReadableVariables = 6;
  constexpr ObjectId kLastObjectId = 99;
  std::vector<PradaReaderProblem> out;
  for (size_t k = 0; k < rules.rules.size(); ++k) {
    const Rule& r = rules.rules[k];
    const std::string name = "rule #" + std::to_string(k + 1) + " (" + ToString(v, r.action) + " : " +
                             (r.context.empty() ? std::string("--") : ToString(v, r.context)) + ")";
    std::vector<bool> variable_used(kMaxVariables, false);
    std::vector<ObjectId> bad_objects;
    auto visit = [&](const Literal& l) {
      for (int i = 0; i < l.arity; ++i) {
        const Term t = l.args[static_cast<size_t>(i)];
        if (t.is_var()) {
          variable_used[static_cast<size_t>(t.var())] = true;
        } else if ((t.object() < kFirstObjectId || t.object() > kLastObjectId) &&
                   std::find(bad_objects.begin(), bad_objects.end(), t.object()) == bad_objects.end()) {
          bad_objects.push_back(t.object());
        }
      }
    };
    visit(r.action);
    for (const Literal& l : r.context) visit(l);
    for (const Outcome& o : r.outcomes) {
      for (const Literal& l : o.changes) visit(l);
    }
    std::string unreadable;
    for (int var = kReadableVariables; var < kMaxVariables; ++var) {
      if (variable_used[static_cast<size_t>(var)]) unreadable += (unreadable.empty() ? "" : " ") + VariableName(var);
    }
    if (!unreadable.empty()) {
      out.push_back({k + 1, name + ": variable " + unreadable + " (libPRADA reads only X Y Z V W U)"});
    }
    for (ObjectId o : bad_objects) {
      out.push_back({k + 1, name + ": object " + std::to_string(o) +
                                " (libPRADA reads objects 10 to 99; below 10 an id is a variable)"});
    }
    for (int var : r.NegatedOnlyReferences()) {
      out.push_back({k + 1, name + ": deictic reference " + VariableName(var) +
                                " occurs only in negated literals (libPRADA refuses negated free deictic references)"});
    }
  }
  return out;
}

std::string WriteRules(const Vocabulary& v, const RuleSet& rules) {
  const size_t n = rules.rules.size() + 1;
  std::string out = "#rules = " + std::to_string(n) + "\n";
  out += WriteRule(v, nullptr, rules.default_noise_probability, 0, n);
  for (size_t i = 0; i < rules.rules.size(); ++i) {
    out += "\n" + WriteRule(v, &rules.rules[i], 0, i + 1, n);
  }
  return out;
}

}  // namespace rulelab::prada
