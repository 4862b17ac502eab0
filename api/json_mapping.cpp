#include "api/json_mapping.h"

#include <cctype>
#include <cmath>
#include <limits>
#include <set>

#include "api/json_check.h"
#include "engine/formats/prada_symbols.h"
#include "engine/formats/prada_text.h"

namespace rulelab::api {

namespace {

using namespace check;

Result<SymbolId> GetSymbol(const Vocabulary& v, const Json& j, const std::string& path) {
  RULELAB_ASSIGN_OR_RETURN(std::string name, GetString(j, path));
  const auto id = v.Find(name);
  if (!id) return Bad(path, "unknown symbol '" + name + "'");
  return *id;
}

Json AtomArgs(const GroundAtom& a) {
  Json args = Json::array();
  for (int i = 0; i < a.arity; ++i) args.push_back(a.args[static_cast<size_t>(i)]);
  return args;
}

Result<GroundAtom> ReadAtom(const Vocabulary& v, const Json& j, const std::string& path, bool with_value,
                            double* value) {
  if (with_value) {
    RULELAB_RETURN_IF_ERROR(CheckObject(j, path, {"symbol", "args", "value"}, {"symbol", "args", "value"}));
  } else {
    RULELAB_RETURN_IF_ERROR(CheckObject(j, path, {"symbol", "args"}, {"symbol", "args"}));
  }
  GroundAtom a;
  RULELAB_ASSIGN_OR_RETURN(a.symbol, GetSymbol(v, j["symbol"], Member(path, "symbol")));
  RULELAB_ASSIGN_OR_RETURN(const Json* args, GetArray(j["args"], Member(path, "args")));
  const Symbol& s = v.at(a.symbol);
  if (static_cast<int>(args->size()) != s.arity) {
    return Bad(Member(path, "args"), "'" + s.name + "' takes " + std::to_string(s.arity) + " arguments");
  }
  a.arity = static_cast<uint8_t>(s.arity);
  for (size_t i = 0; i < args->size(); ++i) {
    RULELAB_ASSIGN_OR_RETURN(long long o, GetInteger((*args)[i], Index(Member(path, "args"), i), 0, 2147483647));
    a.args[i] = static_cast<ObjectId>(o);
  }
  if (with_value) {
    RULELAB_ASSIGN_OR_RETURN(*value, GetNumber(j["value"], Member(path, "value")));
  }
  return a;
}

const char* RelationText(Relation r) {
  switch (r) {
    case Relation::kTrue: return "true";
    case Relation::kFalse: return "false";
    case Relation::kEqual: return "=";
    case Relation::kLess: return "<";
    case Relation::kLessEqual: return "<=";
    case Relation::kGreater: return ">";
    case Relation::kGreaterEqual: return ">=";
    case Relation::kAnyValue: return "=?";
    case Relation::kIncrement: return "+=";
  }
  return "true";
}

bool HasValue(Relation r) {
  return r != Relation::kTrue && r != Relation::kFalse && r != Relation::kAnyValue;
}

}  // namespace

Json Number(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json ErrorJson(const Error& e) { return ErrorJson(ErrorCodeName(e.code()), e.message(), e.field()); }

Json ErrorJson(const std::string& code, const std::string& message, const std::string& field) {
  Json err = {{"code", code}, {"message", message}, {"field", field.empty() ? Json(nullptr) : Json(field)}};
  return {{"error", err}};
}

// ---- vocabulary ----------------------------------------------------------------------------

Json ToJson(const Vocabulary& v) {
  Json symbols = Json::array();
  for (const Symbol& s : v.symbols()) {
    Json j = {{"name", s.name}, {"arity", s.arity}, {"kind", SymbolKindName(s.kind)}, {"range", SymbolRangeName(s.range)}};
    if (s.range == SymbolRange::kIntegerSet) j["values"] = s.range_values;
    if (s.is_derived()) j["definition"] = prada::WriteDefinition(v, s);
    symbols.push_back(std::move(j));
  }
  return {{"symbols", symbols}};
}

Result<Vocabulary> VocabularyFromJson(const Json& j, const std::string& path) {
  // Symbols in JSON reuse the symbols-file grammar, line by line, so that there is one parser
  // for definitions; the JSON path still names the offending symbol.
  const Json* list = &j;
  std::string base = path;
  if (j.is_object()) {
    RULELAB_RETURN_IF_ERROR(CheckObject(j, path, {"symbols"}, {"symbols"}));
    list = &j["symbols"];
  }
  if (!list->is_array()) return Bad(base, "expected an array of symbols");
  std::string text;
  for (size_t i = 0; i < list->size(); ++i) {
    const Json& s = (*list)[i];
    const std::string p = Index(base, i);
    RULELAB_RETURN_IF_ERROR(CheckObject(s, p, {"name", "arity", "kind", "range", "values", "definition"},
                                        {"name", "arity", "kind"}));
    RULELAB_ASSIGN_OR_RETURN(std::string name, GetString(s["name"], Member(p, "name")));
    RULELAB_ASSIGN_OR_RETURN(long long arity, GetInteger(s["arity"], Member(p, "arity"), 0, kMaxArity));
    RULELAB_ASSIGN_OR_RETURN(std::string kind, GetString(s["kind"], Member(p, "kind")));
    std::string range = "binary";
    if (s.contains("range")) {
      RULELAB_ASSIGN_OR_RETURN(range, GetString(s["range"], Member(p, "range")));
    }
    for (const std::string* word : {&name, &kind, &range}) {
      if (word->empty() || word->find_first_of(" \t\r\n#[<") != std::string::npos) {
        return Bad(p, "bad name, kind or range '" + *word + "'");
      }
    }
    std::string line = name + " " + std::to_string(arity) + " " + kind + " " + range;
    if (s.contains("values")) {
      RULELAB_ASSIGN_OR_RETURN(const Json* values, GetArray(s["values"], Member(p, "values")));
      line += " [";
      for (size_t k = 0; k < values->size(); ++k) {
        RULELAB_ASSIGN_OR_RETURN(long long x, GetInteger((*values)[k], Index(Member(p, "values"), k),
                                                       std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
        line += (k ? "," : "") + std::to_string(x);
      }
      line += "]";
    }
    if (s.contains("definition")) {
      RULELAB_ASSIGN_OR_RETURN(std::string def, GetString(s["definition"], Member(p, "definition")));
      if (def.find_first_of("\r\n#") != std::string::npos) return Bad(Member(p, "definition"), "must be one line");
      line += " <-- " + def;
    }
    text += line + "\n";
  }
  // One parse of all the lines (parsing every prefix again would be quadratic in the number
  // of symbols). Symbol i is line i + 1, so the line of an error names the symbol.
  const std::string source = "symbols";
  auto parsed = prada::ParseSymbols(text, source);
  if (parsed.ok()) return std::move(parsed).value();
  const Error& e = parsed.error();
  std::string message = e.message();  // "symbols:<line>: ..." or "symbols:<line>:<column>: ..."
  size_t end = source.size() + 1;
  size_t line = 0;
  while (end < message.size() && std::isdigit(static_cast<unsigned char>(message[end]))) {
    line = line * 10 + static_cast<size_t>(message[end++] - '0');
  }
  if (message.rfind(source + ":", 0) != 0 || line == 0 || line > list->size()) return Error(e.code(), message, base);
  const std::string p = Index(base, line - 1);
  return Error(e.code(), p + message.substr(end), p);
}

// ---- atoms, states, experiences ------------------------------------------------------------

Json ToJson(const Vocabulary& v, const GroundAtom& atom) {
  return {{"symbol", v.at(atom.symbol).name}, {"args", AtomArgs(atom)}};
}

Result<GroundAtom> AtomFromJson(const Vocabulary& v, const Json& j, const std::string& path) {
  return ReadAtom(v, j, path, false, nullptr);
}

Json ToJson(const Vocabulary& v, const State& s) {
  Json atoms = Json::array(), values = Json::array();
  for (const auto& a : s.atoms()) atoms.push_back(ToJson(v, a));
  for (const auto& fv : s.values()) {
    values.push_back({{"symbol", v.at(fv.atom.symbol).name}, {"args", AtomArgs(fv.atom)}, {"value", fv.value}});
  }
  return {{"objects", s.objects()}, {"atoms", atoms}, {"values", values}};
}

Result<State> StateFromJson(const Vocabulary& v, const Json& j, const std::string& path) {
  RULELAB_RETURN_IF_ERROR(CheckObject(j, path, {"objects", "atoms", "values"}, {"atoms"}));
  std::vector<ObjectId> objects;
  std::vector<GroundAtom> atoms;
  std::vector<FunctionValue> values;
  if (j.contains("objects")) {
    RULELAB_ASSIGN_OR_RETURN(const Json* list, GetArray(j["objects"], Member(path, "objects")));
    for (size_t i = 0; i < list->size(); ++i) {
      RULELAB_ASSIGN_OR_RETURN(long long o, GetInteger((*list)[i], Index(Member(path, "objects"), i), 0, 2147483647));
      objects.push_back(static_cast<ObjectId>(o));
    }
  }
  RULELAB_ASSIGN_OR_RETURN(const Json* list, GetArray(j["atoms"], Member(path, "atoms")));
  for (size_t i = 0; i < list->size(); ++i) {
    const std::string p = Index(Member(path, "atoms"), i);
    RULELAB_ASSIGN_OR_RETURN(GroundAtom a, AtomFromJson(v, (*list)[i], p));
    const Symbol& s = v.at(a.symbol);
    if (!s.is_primitive() || s.is_function()) {
      return Bad(Member(p, "symbol"), "'" + s.name + "' is not a primitive predicate (derived facts are never stored)");
    }
    atoms.push_back(a);
  }
  if (j.contains("values")) {
    RULELAB_ASSIGN_OR_RETURN(const Json* vlist, GetArray(j["values"], Member(path, "values")));
    for (size_t i = 0; i < vlist->size(); ++i) {
      const std::string p = Index(Member(path, "values"), i);
      double value = 0;
      RULELAB_ASSIGN_OR_RETURN(GroundAtom a, ReadAtom(v, (*vlist)[i], p, true, &value));
      const Symbol& s = v.at(a.symbol);
      if (!s.is_primitive() || !s.is_function()) {
        return Bad(Member(p, "symbol"), "'" + s.name + "' is not a primitive function (derived facts are never stored)");
      }
      values.push_back({a, value});
    }
  }
  return State(std::move(objects), std::move(atoms), std::move(values));
}

Json ToJson(const Vocabulary& v, const Experience& e) {
  return {{"pre", ToJson(v, e.pre)}, {"action", ToJson(v, e.action)}, {"post", ToJson(v, e.post)}, {"weight", e.weight}};
}

Result<Experience> ExperienceFromJson(const Vocabulary& v, const Json& j, const std::string& path) {
  RULELAB_RETURN_IF_ERROR(CheckObject(j, path, {"pre", "action", "post", "weight"}, {"pre", "action", "post"}));
  Experience e;
  RULELAB_ASSIGN_OR_RETURN(e.pre, StateFromJson(v, j["pre"], Member(path, "pre")));
  RULELAB_ASSIGN_OR_RETURN(e.action, AtomFromJson(v, j["action"], Member(path, "action")));
  if (!v.at(e.action.symbol).is_action()) {
    return Bad(Member(Member(path, "action"), "symbol"), "'" + v.at(e.action.symbol).name + "' is not an action");
  }
  RULELAB_ASSIGN_OR_RETURN(e.post, StateFromJson(v, j["post"], Member(path, "post")));
  if (j.contains("weight")) {
    RULELAB_ASSIGN_OR_RETURN(e.weight, GetNumber(j["weight"], Member(path, "weight")));
    if (e.weight <= 0) return Bad(Member(path, "weight"), "must be positive");
  }
  e.UnifyObjects();
  return e;
}

Json ToJson(const Vocabulary& v, const std::vector<Experience>& es) {
  Json out = Json::array();
  for (const auto& e : es) out.push_back(ToJson(v, e));
  return out;
}

Result<std::vector<Experience>> ExperiencesFromJson(const Vocabulary& v, const Json& j, const std::string& path) {
  RULELAB_ASSIGN_OR_RETURN(const Json* list, GetArray(j, path));
  std::vector<Experience> out;
  for (size_t i = 0; i < list->size(); ++i) {
    RULELAB_ASSIGN_OR_RETURN(Experience e, ExperienceFromJson(v, (*list)[i], Index(path, i)));
    out.push_back(std::move(e));
  }
  return out;
}

// ---- literals and rules --------------------------------------------------------------------

Json ToJson(const Vocabulary& v, const Literal& l) {
  Json args = Json::array();
  for (int i = 0; i < l.arity; ++i) {
    const Term t = l.args[static_cast<size_t>(i)];
    if (t.is_var()) {
      args.push_back(VariableName(t.var()));
    } else {
      args.push_back(t.object());
    }
  }
  Json j = {{"symbol", v.at(l.symbol).name}, {"args", args}, {"relation", RelationText(l.relation)}};
  if (HasValue(l.relation)) j["value"] = l.value;
  return j;
}

Result<Literal> LiteralFromJson(const Vocabulary& v, const Json& j, const std::string& path) {
  RULELAB_RETURN_IF_ERROR(CheckObject(j, path, {"symbol", "args", "relation", "value"}, {"symbol", "args"}));
  Literal l;
  RULELAB_ASSIGN_OR_RETURN(l.symbol, GetSymbol(v, j["symbol"], Member(path, "symbol")));
  const Symbol& s = v.at(l.symbol);
  RULELAB_ASSIGN_OR_RETURN(const Json* args, GetArray(j["args"], Member(path, "args")));
  if (static_cast<int>(args->size()) != s.arity) {
    return Bad(Member(path, "args"), "'" + s.name + "' takes " + std::to_string(s.arity) + " arguments");
  }
  l.arity = static_cast<uint8_t>(s.arity);
  for (size_t i = 0; i < args->size(); ++i) {
    const Json& a = (*args)[i];
    const std::string p = Index(Member(path, "args"), i);
    if (a.is_string()) {
      const auto var = ParseVariableName(a.get<std::string>());
      if (!var) return Bad(p, "'" + a.get<std::string>() + "' is not a variable (X Y Z V W U ...)");
      l.args[i] = Term::Var(*var);
    } else {
      RULELAB_ASSIGN_OR_RETURN(long long o, GetInteger(a, p, 0, 2147483647));
      l.args[i] = Term::Object(static_cast<ObjectId>(o));
    }
  }
  std::string rel = "true";
  if (j.contains("relation")) {
    RULELAB_ASSIGN_OR_RETURN(rel, GetString(j["relation"], Member(path, "relation")));
  }
  static const std::pair<const char*, Relation> kRelations[] = {
      {"true", Relation::kTrue},      {"false", Relation::kFalse},  {"=", Relation::kEqual},
      {"<", Relation::kLess},         {"<=", Relation::kLessEqual}, {">", Relation::kGreater},
      {">=", Relation::kGreaterEqual}, {"=?", Relation::kAnyValue}, {"+=", Relation::kIncrement}};
  bool found = false;
  for (const auto& [text, r] : kRelations) {
    if (rel == text) {
      l.relation = r;
      found = true;
    }
  }
  if (!found) return Bad(Member(path, "relation"), "unknown relation '" + rel + "' (true false = < <= > >= =? +=)");
  if (HasValue(l.relation)) {
    if (!j.contains("value")) return Bad(Member(path, "value"), "missing for relation '" + rel + "'");
    RULELAB_ASSIGN_OR_RETURN(l.value, GetNumber(j["value"], Member(path, "value")));
  } else if (j.contains("value")) {
    return Bad(Member(path, "value"), "relation '" + rel + "' takes no value");
  }
  return l;
}

Json ToJson(const Vocabulary& v, const Rule& r) {
  Json context = Json::array(), outcomes = Json::array();
  for (const auto& l : r.context) context.push_back(ToJson(v, l));
  for (const auto& o : r.outcomes) {
    Json changes = Json::array();
    for (const auto& l : o.changes) changes.push_back(ToJson(v, l));
    outcomes.push_back({{"probability", o.probability}, {"changes", changes}});
  }
  Json action = ToJson(v, r.action);
  action.erase("relation");
  return {{"action", action}, {"context", context}, {"outcomes", outcomes}, {"noise", r.noise_probability}};
}

Result<Rule> RuleFromJson(const Vocabulary& v, const Json& j, const std::string& path) {
  RULELAB_RETURN_IF_ERROR(CheckObject(j, path, {"action", "context", "outcomes", "noise"}, {"action", "outcomes"}));
  Rule r;
  RULELAB_ASSIGN_OR_RETURN(r.action, LiteralFromJson(v, j["action"], Member(path, "action")));
  if (j.contains("context")) {
    RULELAB_ASSIGN_OR_RETURN(const Json* list, GetArray(j["context"], Member(path, "context")));
    for (size_t i = 0; i < list->size(); ++i) {
      RULELAB_ASSIGN_OR_RETURN(Literal l, LiteralFromJson(v, (*list)[i], Index(Member(path, "context"), i)));
      r.context.push_back(l);
    }
  }
  RULELAB_ASSIGN_OR_RETURN(const Json* outcomes, GetArray(j["outcomes"], Member(path, "outcomes")));
  for (size_t i = 0; i < outcomes->size(); ++i) {
    const std::string p = Index(Member(path, "outcomes"), i);
    const Json& o = (*outcomes)[i];
    RULELAB_RETURN_IF_ERROR(CheckObject(o, p, {"probability", "changes"}, {"probability", "changes"}));
    Outcome out;
    RULELAB_ASSIGN_OR_RETURN(out.probability, GetNumber(o["probability"], Member(p, "probability")));
    RULELAB_ASSIGN_OR_RETURN(const Json* changes, GetArray(o["changes"], Member(p, "changes")));
    for (size_t k = 0; k < changes->size(); ++k) {
      RULELAB_ASSIGN_OR_RETURN(Literal l, LiteralFromJson(v, (*changes)[k], Index(Member(p, "changes"), k)));
      out.changes.push_back(l);
    }
    r.outcomes.push_back(std::move(out));
  }
  if (j.contains("noise")) {
    RULELAB_ASSIGN_OR_RETURN(r.noise_probability, GetNumber(j["noise"], Member(path, "noise")));
  }
  if (Status ok = ValidateRule(v, r); !ok) return Bad(path, ok.error().message());
  Canonicalize(r);
  return r;
}

Json ToJson(const Vocabulary& v, const RuleSet& rs) {
  Json rules = Json::array();
  for (const auto& r : rs.rules) rules.push_back(ToJson(v, r));
  return {{"rules", rules},
          {"default_rule", {{"no_change", 1 - rs.default_noise_probability}, {"noise", rs.default_noise_probability}}}};
}

Result<RuleSet> RuleSetFromJson(const Vocabulary& v, const Json& j, const std::string& path) {
  RULELAB_RETURN_IF_ERROR(CheckObject(j, path, {"rules", "default_rule"}, {"rules"}));
  RuleSet rs;
  RULELAB_ASSIGN_OR_RETURN(const Json* rules, GetArray(j["rules"], Member(path, "rules")));
  for (size_t i = 0; i < rules->size(); ++i) {
    RULELAB_ASSIGN_OR_RETURN(Rule r, RuleFromJson(v, (*rules)[i], Index(Member(path, "rules"), i)));
    rs.rules.push_back(std::move(r));
  }
  if (j.contains("default_rule")) {
    const std::string p = Member(path, "default_rule");
    const Json& d = j["default_rule"];
    RULELAB_RETURN_IF_ERROR(CheckObject(d, p, {"no_change", "noise"}, {"noise"}));
    RULELAB_ASSIGN_OR_RETURN(rs.default_noise_probability, GetNumber(d["noise"], Member(p, "noise")));
    if (rs.default_noise_probability < 0 || rs.default_noise_probability > 1) {
      return Bad(Member(p, "noise"), "must be in [0, 1]");
    }
    if (d.contains("no_change")) {
      RULELAB_ASSIGN_OR_RETURN(double nc, GetNumber(d["no_change"], Member(p, "no_change")));
      if (std::fabs(nc + rs.default_noise_probability - 1) > 1e-6) return Bad(p, "no_change + noise must be 1");
    }
  }
  return rs;
}

Json ToJson(const RuleSetScore& s, size_t num_experiences) {
  Json coverage = Json::array();
  for (size_t r = 0; r < s.covered_count.size(); ++r) {
    const bool is_default = r + 1 == s.covered_count.size();
    coverage.push_back({{"rule", is_default ? Json("default") : Json(r + 1)},
                        {"experiences", s.covered_count[r]},
                        {"weight", s.covered_weight[r]}});
  }
  return {{"score", Number(s.score)},
          {"log_likelihood", Number(s.log_likelihood)},
          {"penalty", s.penalty},
          {"experiences", num_experiences},
          {"rules", s.covered_count.size()},
          {"default_noise", s.default_noise_probability},
          {"coverage", coverage}};
}

}  // namespace rulelab::api
