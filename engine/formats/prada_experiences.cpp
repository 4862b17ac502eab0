#include "engine/formats/prada_experiences.h"

#include <algorithm>

#include "engine/formats/prada_text.h"

namespace rulelab::prada {

namespace {

Result<GroundAtom> GroundArgs(const RawLiteral& raw, SymbolId id, const std::string& where) {
  GroundAtom a;
  a.symbol = id;
  a.arity = static_cast<uint8_t>(raw.args.size());
  for (size_t i = 0; i < raw.args.size(); ++i) {
    const auto o = ParseObjectId(raw.args[i]);
    if (!o) {
      return Error::Parse(where + ":" + std::to_string(raw.column) + ": argument '" + raw.args[i] +
                          "' of '" + raw.name + "' is not an object id (a non-negative integer)");
    }
    a.args[i] = *o;
  }
  return a;
}

bool IsBlankOrComment(std::string_view line) {
  const size_t i = line.find_first_not_of(" \t");
  return i == std::string_view::npos || line[i] == '#';
}

}  // namespace

Result<StateLine> ParseStateLine(const Vocabulary& v, std::string_view line, const std::string& where) {
  RULELAB_ASSIGN_OR_RETURN(std::vector<RawLiteral> raws, ParseLiterals(line, where));
  StateLine out;
  std::vector<GroundAtom> atoms;
  std::vector<FunctionValue> values;
  for (const RawLiteral& raw : raws) {
    const std::string at = where + ":" + std::to_string(raw.column) + ": ";
    RULELAB_ASSIGN_OR_RETURN(SymbolId id, ResolveSymbol(v, raw, where));
    const Symbol& s = v.at(id);
    if (s.is_action()) return Error::Parse(at + "action '" + raw.name + "' in a state line");
    if (raw.negated) {
      return Error::Parse(at + "negated literal '-" + raw.name +
                          "(...)' in a state: states are closed-world, list only what holds");
    }
    RULELAB_ASSIGN_OR_RETURN(GroundAtom atom, GroundArgs(raw, id, where));
    if (s.is_function()) {
      if (raw.op != "=") {
        return Error::Parse(at + "function '" + raw.name + "' needs a value, as in " + raw.name + "(...)=3");
      }
      const double value = *ParseNumber(raw.value);
      if (s.range == SymbolRange::kIntegerSet &&
          std::find(s.range_values.begin(), s.range_values.end(), value) == s.range_values.end()) {
        return Error::Parse(at + "value " + raw.value + " is not in the declared set of '" + raw.name + "'");
      }
      (s.is_derived() ? out.listed_derived_values : values).push_back({atom, value});
    } else {
      if (!raw.op.empty()) {
        return Error::Parse(at + "'" + raw.name + "' is a predicate and takes no value (found '" + raw.op + "')");
      }
      (s.is_derived() ? out.listed_derived_atoms : atoms).push_back(atom);
    }
  }
  // Objects: every id the line mentions, including in derived literals.
  std::vector<ObjectId> objects;
  for (const auto& a : out.listed_derived_atoms) objects.insert(objects.end(), a.args.begin(), a.args.begin() + a.arity);
  for (const auto& fv : out.listed_derived_values) {
    objects.insert(objects.end(), fv.atom.args.begin(), fv.atom.args.begin() + fv.atom.arity);
  }
  std::sort(out.listed_derived_atoms.begin(), out.listed_derived_atoms.end());
  std::sort(out.listed_derived_values.begin(), out.listed_derived_values.end());
  out.state = State(std::move(objects), std::move(atoms), std::move(values));
  return out;
}

Result<GroundAtom> ParseAction(const Vocabulary& v, std::string_view text, const std::string& where) {
  RULELAB_ASSIGN_OR_RETURN(std::vector<RawLiteral> raws, ParseLiterals(text, where));
  if (raws.size() != 1) {
    return Error::Parse(where + ": expected exactly one action, found " + std::to_string(raws.size()) + " literals");
  }
  const RawLiteral& raw = raws[0];
  RULELAB_ASSIGN_OR_RETURN(SymbolId id, ResolveSymbol(v, raw, where));
  const std::string at = where + ":" + std::to_string(raw.column) + ": ";
  if (!v.at(id).is_action()) return Error::Parse(at + "'" + raw.name + "' is not an action symbol");
  if (raw.negated || !raw.op.empty()) return Error::Parse(at + "an action is a plain atom such as grab(65)");
  return GroundArgs(raw, id, where);
}

Result<ExperienceFile> ParseExperiences(const Vocabulary& v, std::string_view text, const std::string& source) {
  ExperienceFile file;
  const auto lines = SplitLines(text);
  bool pending_action = false;  // an action line was read; a state must follow
  GroundAtom action;
  size_t action_line = 0;
  for (size_t li = 0; li < lines.size(); ++li) {
    const std::string_view line = lines[li];
    if (IsBlankOrComment(line)) continue;
    const std::string where = Where(source, li);
    // Classify by the first literal's symbol.
    const size_t name_start = line.find_first_not_of(" \t");
    const size_t paren = line.find('(', name_start);
    const std::string first(line.substr(name_start, paren == std::string_view::npos ? std::string_view::npos : paren - name_start));
    const auto first_id = v.Find(first);
    if (first_id && v.at(*first_id).is_action()) {
      if (pending_action) return Error::Parse(where + ": two action lines in a row");
      if (file.states.empty()) return Error::Parse(where + ": an action before the first state");
      RULELAB_ASSIGN_OR_RETURN(action, ParseAction(v, line, where));
      pending_action = true;
      action_line = li;
      continue;
    }
    RULELAB_ASSIGN_OR_RETURN(StateLine state, ParseStateLine(v, line, where));
    state.line = li;
    file.states.push_back(std::move(state));
    if (pending_action) {
      Experience e;
      e.pre = file.states[file.states.size() - 2].state;
      e.action = action;
      e.post = file.states.back().state;
      e.UnifyObjects();
      file.experiences.push_back(std::move(e));
      file.pre_state.push_back(file.states.size() - 2);
      file.action_line.push_back(action_line);
      pending_action = false;
    }
  }
  if (pending_action) {
    return Error::Parse(Where(source, action_line) + ": the action has no following state line");
  }
  return file;
}

Result<ExperienceFile> ReadExperiences(const Vocabulary& v, const std::string& path) {
  RULELAB_ASSIGN_OR_RETURN(std::string text, ReadFile(path));
  return ParseExperiences(v, text, path);
}

std::string WriteExperiences(const Vocabulary& v, const std::vector<Experience>& experiences) {
  std::string out;
  size_t t = 0;
  for (size_t i = 0; i < experiences.size(); ++i) {
    const Experience& e = experiences[i];
    const bool chained = i > 0 && experiences[i - 1].post == e.pre;
    if (!chained) {
      if (i > 0) out += "\n";
      t = 0;
      out += "# t=" + std::to_string(t) + "\n" + ToString(v, e.pre) + "\n";
    }
    out += ToString(v, e.action) + "\n";
    out += "# t=" + std::to_string(++t) + "\n" + ToString(v, e.post) + "\n";
  }
  return out;
}

}  // namespace rulelab::prada
