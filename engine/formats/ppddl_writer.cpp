#include "engine/formats/ppddl_writer.h"

namespace rulelab::ppddl {

namespace {

constexpr size_t kLineWidth = 96;

std::string TypeText(const Type& t) {
  if (t.either) {
    std::string s = "(either";
    for (const auto& n : t.names) s += " " + n;
    return s + ")";
  }
  return t.names.empty() ? "object" : t.names.front();
}

bool IsObject(const Type& t) { return !t.either && t.names.empty(); }

// "a b - t c d": runs of one type; a trailing run of type object is written without "- object".
std::string TypedListText(const std::vector<TypedName>& names) {
  std::string s;
  for (size_t i = 0; i < names.size();) {
    size_t j = i;
    while (j < names.size() && names[j].type == names[i].type) {
      if (!s.empty()) s += ' ';
      s += names[j++].name;
    }
    if (!(IsObject(names[i].type) && j == names.size())) s += " - " + TypeText(names[i].type);
    i = j;
  }
  return s;
}

std::string AtomText(const std::string& predicate, const std::vector<Term>& terms) {
  std::string s = "(" + predicate;
  for (const Term& t : terms) s += " " + t.name;
  return s + ")";
}

const char* Keyword(FormulaKind k) {
  switch (k) {
    case FormulaKind::kNot: return "not";
    case FormulaKind::kAnd: return "and";
    case FormulaKind::kOr: return "or";
    case FormulaKind::kImply: return "imply";
    case FormulaKind::kExists: return "exists";
    case FormulaKind::kForall: return "forall";
    default: return "";
  }
}

// A node written inline if it fits, else its head on the first line and each part on a line
// of its own, indented by two more spaces.
struct Block {
  std::string head;               // "(and", "(forall (?x)", "(probabilistic"
  std::vector<std::string> parts; // already laid out at depth + 1 (may contain newlines)
  std::vector<std::string> flat;  // the same parts on one line each
};

std::string Indent(int depth) { return std::string(static_cast<size_t>(2 * depth), ' '); }

std::string Lay(const Block& b, int depth) {
  std::string inline_text = b.head;
  for (const auto& f : b.flat) inline_text += " " + f;
  inline_text += ")";
  if (inline_text.size() + static_cast<size_t>(2 * depth) <= kLineWidth) return inline_text;
  std::string s = b.head;
  for (const auto& p : b.parts) s += "\n" + Indent(depth + 1) + p;
  return s + ")";
}

std::string FormulaText(const Formula& f, int depth, bool flat) {
  switch (f.kind) {
    case FormulaKind::kAtom: return AtomText(f.predicate, f.terms);
    case FormulaKind::kEqual: return AtomText("=", f.terms);
    default: break;
  }
  Block b;
  b.head = std::string("(") + Keyword(f.kind);
  if (f.kind == FormulaKind::kExists || f.kind == FormulaKind::kForall) {
    b.head += " (" + TypedListText(f.variables) + ")";
  }
  for (const Formula& c : f.children) {
    b.flat.push_back(FormulaText(c, 0, true));
    if (!flat) b.parts.push_back(FormulaText(c, depth + 1, false));
  }
  if (flat) {
    std::string s = b.head;
    for (const auto& p : b.flat) s += " " + p;
    return s + ")";
  }
  return Lay(b, depth);
}

std::string EffectText(const Effect& e, int depth, bool flat) {
  switch (e.kind) {
    case EffectKind::kAdd: return AtomText(e.predicate, e.terms);
    case EffectKind::kDelete: return "(not " + AtomText(e.predicate, e.terms) + ")";
    default: break;
  }
  Block b;
  switch (e.kind) {
    case EffectKind::kAnd: b.head = "(and"; break;
    case EffectKind::kWhen:
      b.head = "(when";
      b.flat.push_back(FormulaText(e.condition.front(), 0, true));
      if (!flat) b.parts.push_back(FormulaText(e.condition.front(), depth + 1, false));
      break;
    case EffectKind::kForall: b.head = "(forall (" + TypedListText(e.variables) + ")"; break;
    case EffectKind::kProbabilistic: b.head = "(probabilistic"; break;
    default: break;
  }
  for (size_t i = 0; i < e.children.size(); ++i) {
    const std::string p = e.kind == EffectKind::kProbabilistic ? e.probabilities[i].text + " " : "";
    b.flat.push_back(p + EffectText(e.children[i], 0, true));
    if (!flat) b.parts.push_back(p + EffectText(e.children[i], depth + 1, false));
  }
  if (flat) {
    std::string s = b.head;
    for (const auto& p : b.flat) s += " " + p;
    return s + ")";
  }
  return Lay(b, depth);
}

// Items separated by spaces, wrapped at the line width, continuation lines indented.
std::string Wrapped(const std::string& head, const std::vector<std::string>& items, int depth) {
  std::string s = head;
  size_t column = static_cast<size_t>(2 * depth) + head.size();
  for (const auto& item : items) {
    if (column + 1 + item.size() > kLineWidth && column > static_cast<size_t>(2 * depth) + head.size()) {
      s += "\n" + Indent(depth + 1);
      column = static_cast<size_t>(2 * (depth + 1));
    } else {
      s += ' ';
      ++column;
    }
    s += item;
    column += item.size();
  }
  return s + ")";
}

std::string RequirementsText(const std::vector<Requirement>& reqs) {
  std::vector<std::string> names;
  for (const auto& r : reqs) names.push_back(r.name);
  return Wrapped("(:requirements", names, 1);
}

}  // namespace

std::string WriteFormula(const Formula& f) { return FormulaText(f, 0, true); }
std::string WriteEffect(const Effect& e) { return EffectText(e, 0, true); }

std::string WriteDomain(const Domain& d) {
  std::string s = "(define (domain " + d.name + ")\n";
  if (!d.requirements.empty()) s += "  " + RequirementsText(d.requirements) + "\n";
  if (!d.types.empty()) {
    std::vector<TypedName> types;
    for (const auto& t : d.types) types.push_back(TypedName{t.name, t.parent, t.pos});
    s += "  (:types " + TypedListText(types) + ")\n";
  }
  if (!d.constants.empty()) s += "  (:constants " + TypedListText(d.constants) + ")\n";
  if (!d.predicates.empty()) {
    s += "  (:predicates";
    for (const auto& p : d.predicates) {
      s += "\n    (" + p.name;
      if (!p.parameters.empty()) s += " " + TypedListText(p.parameters);
      s += ")";
    }
    s += ")\n";
  }
  for (const Action& a : d.actions) {
    s += "  (:action " + a.name + "\n";
    s += "    :parameters (" + TypedListText(a.parameters) + ")";
    if (a.precondition) s += "\n    :precondition " + FormulaText(*a.precondition, 2, false);
    if (a.effect) s += "\n    :effect " + EffectText(*a.effect, 2, false);
    s += ")\n";
  }
  return s + ")\n";
}

std::string WriteProblem(const Problem& p) {
  std::string s = "(define (problem " + p.name + ")\n";
  s += "  (:domain " + p.domain + ")\n";
  if (!p.requirements.empty()) s += "  " + RequirementsText(p.requirements) + "\n";
  if (!p.objects.empty()) s += "  (:objects " + TypedListText(p.objects) + ")\n";
  std::vector<std::string> atoms;
  for (const InitAtom& a : p.init) atoms.push_back(AtomText(a.predicate, a.terms));
  s += "  " + Wrapped("(:init", atoms, 1) + "\n";
  if (p.goal) s += "  (:goal " + FormulaText(*p.goal, 1, false) + ")\n";
  if (p.goal_reward) s += "  (:goal-reward " + p.goal_reward->text + ")\n";
  if (p.metric) {
    s += std::string("  (:metric ") + (p.metric->maximize ? "maximize" : "minimize") + " (" + p.metric->fluent + "))\n";
  }
  return s + ")\n";
}

}  // namespace rulelab::ppddl
