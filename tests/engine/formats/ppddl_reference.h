// A direct reading of PPDDL's semantics, for the import tests: formulas evaluated on a state of
// named atoms, an action's effect turned into its distribution over successor states by
// enumerating every probabilistic branch (deletes applied before adds, as mdpsim does). Slow
// and obviously correct; the imported rules are checked against it.
#pragma once

#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/rng.h"
#include "engine/formats/ppddl_check.h"
#include "engine/formats/ppddl_model.h"
#include "engine/logic/prediction.h"

namespace rulelab::testing {

// Atoms as "predicate arg arg", lowercased.
using NamedState = std::set<std::string>;
using NamedDist = std::map<NamedState, double>;

class PpddlReference {
 public:
  PpddlReference(const ppddl::Domain& d, const ppddl::Problem& p, ppddl::Signature sig)
      : domain_(d), problem_(p), sig_(std::move(sig)) {}

  NamedState Initial() const {
    NamedState s;
    for (const auto& a : problem_.init) s.insert(AtomName(a.predicate, a.terms, {}));
    return s;
  }
  const std::vector<std::string>& Objects() const { return sig_.object_order; }

  bool Holds(const ppddl::Formula& f, const NamedState& s, std::map<std::string, std::string>& b) const {
    using K = ppddl::FormulaKind;
    switch (f.kind) {
      case K::kAtom: return s.count(AtomName(f.predicate, f.terms, b)) > 0;
      case K::kEqual: return Value(f.terms[0], b) == Value(f.terms[1], b);
      case K::kNot: return !Holds(f.children[0], s, b);
      case K::kAnd:
        for (const auto& c : f.children) {
          if (!Holds(c, s, b)) return false;
        }
        return true;
      case K::kOr:
        for (const auto& c : f.children) {
          if (Holds(c, s, b)) return true;
        }
        return false;
      case K::kImply: return !Holds(f.children[0], s, b) || Holds(f.children[1], s, b);
      case K::kExists:
      case K::kForall: {
        const bool exists = f.kind == K::kExists;
        bool result = !exists;
        ForEachBinding(f.variables, 0, b, [&]() {
          const bool h = Holds(f.children[0], s, b);
          if (exists && h) result = true;
          if (!exists && !h) result = false;
        });
        return result;
      }
    }
    return false;
  }

  // The successors of `action` with arguments `args` (lowercased object names); an action
  // whose arguments do not fit its parameters' types or whose precondition fails changes
  // nothing.
  NamedDist Successors(const ppddl::Action& a, const std::vector<std::string>& args, const NamedState& s) const {
    std::map<std::string, std::string> b;
    for (size_t i = 0; i < a.parameters.size(); ++i) {
      if (!Fits(args[i], a.parameters[i].type)) return {{s, 1.0}};
      b[ppddl::Lower(a.parameters[i].name)] = args[i];
    }
    if (a.precondition && !Holds(*a.precondition, s, b)) return {{s, 1.0}};
    if (!a.effect) return {{s, 1.0}};
    NamedDist out;
    for (const auto& [change, p] : Effect(*a.effect, s, b)) {
      NamedState next = s;
      for (const auto& d : change.second) next.erase(d);
      for (const auto& x : change.first) next.insert(x);
      out[next] += p;
    }
    return out;
  }

  bool Applicable(const ppddl::Action& a, const std::vector<std::string>& args, const NamedState& s) const {
    std::map<std::string, std::string> b;
    for (size_t i = 0; i < a.parameters.size(); ++i) {
      if (!Fits(args[i], a.parameters[i].type)) return false;
      b[ppddl::Lower(a.parameters[i].name)] = args[i];
    }
    return !a.precondition || Holds(*a.precondition, s, b);
  }

 private:
  using Change = std::pair<std::set<std::string>, std::set<std::string>>;  // adds, deletes
  using ChangeDist = std::map<Change, double>;

  std::string Value(const ppddl::Term& t, const std::map<std::string, std::string>& b) const {
    const std::string l = ppddl::Lower(t.name);
    return t.variable ? b.at(l) : l;
  }
  std::string AtomName(const std::string& pred, const std::vector<ppddl::Term>& terms,
                       const std::map<std::string, std::string>& b) const {
    std::string s = ppddl::Lower(pred);
    for (const auto& t : terms) s += " " + Value(t, b);
    return s;
  }
  bool Fits(const std::string& object, const ppddl::Type& t) const {
    const auto types = ppddl::Signature::Simple(t);
    if (types.empty()) return true;
    for (const auto& type : types) {
      if (sig_.HasType(object, type)) return true;
    }
    return false;
  }
  template <class F>
  void ForEachBinding(const std::vector<ppddl::TypedName>& vars, size_t k, std::map<std::string, std::string>& b,
                      F&& f) const {
    if (k == vars.size()) {
      f();
      return;
    }
    const std::string name = ppddl::Lower(vars[k].name);
    const auto saved = b.find(name) != b.end() ? std::optional<std::string>(b[name]) : std::nullopt;
    for (const auto& o : sig_.object_order) {
      if (!Fits(o, vars[k].type)) continue;
      b[name] = o;
      ForEachBinding(vars, k + 1, b, f);
    }
    if (saved) {
      b[name] = *saved;
    } else {
      b.erase(name);
    }
  }

  static ChangeDist Product(const ChangeDist& x, const ChangeDist& y) {
    ChangeDist out;
    for (const auto& [a, p] : x) {
      for (const auto& [c, q] : y) {
        Change u = a;
        u.first.insert(c.first.begin(), c.first.end());
        u.second.insert(c.second.begin(), c.second.end());
        out[u] += p * q;
      }
    }
    return out;
  }

  ChangeDist Effect(const ppddl::Effect& e, const NamedState& s, std::map<std::string, std::string>& b) const {
    using K = ppddl::EffectKind;
    ChangeDist none{{Change{}, 1.0}};
    switch (e.kind) {
      case K::kAdd: return {{Change{{AtomName(e.predicate, e.terms, b)}, {}}, 1.0}};
      case K::kDelete: return {{Change{{}, {AtomName(e.predicate, e.terms, b)}}, 1.0}};
      case K::kAnd: {
        ChangeDist out = none;
        for (const auto& c : e.children) out = Product(out, Effect(c, s, b));
        return out;
      }
      case K::kWhen: return Holds(e.condition[0], s, b) ? Effect(e.children[0], s, b) : none;
      case K::kForall: {
        ChangeDist out = none;
        ForEachBinding(e.variables, 0, b, [&]() { out = Product(out, Effect(e.children[0], s, b)); });
        return out;
      }
      case K::kProbabilistic: {
        ChangeDist out;
        double rest = 1;
        for (size_t i = 0; i < e.children.size(); ++i) {
          for (const auto& [c, q] : Effect(e.children[i], s, b)) out[c] += e.probabilities[i].value * q;
          rest -= e.probabilities[i].value;
        }
        if (rest > 1e-9) out[Change{}] += rest;
        return out;
      }
    }
    return none;
  }

  const ppddl::Domain& domain_;
  const ppddl::Problem& problem_;
  ppddl::Signature sig_;
};

// Converts between the reference's named states and an imported model's states.
class ModelStates {
 public:
  explicit ModelStates(const ppddl::Model& m) : m_(m) {
    for (const auto& [id, name] : m.objects) {
      ids_[ppddl::Lower(name)] = id;
      names_[id] = ppddl::Lower(name);
    }
    for (SymbolId s = 0; s < m.vocabulary->size(); ++s) symbols_[ppddl::Lower(m.vocabulary->at(s).name)] = s;
    for (SymbolId s : m.static_symbols) static_.insert(s);
  }

  State ToState(const NamedState& named) const {
    std::vector<GroundAtom> atoms;
    for (const std::string& a : named) {
      std::vector<std::string> parts;
      size_t start = 0;
      while (true) {
        const size_t sp = a.find(' ', start);
        parts.push_back(a.substr(start, sp - start));
        if (sp == std::string::npos) break;
        start = sp + 1;
      }
      GroundAtom g;
      g.symbol = symbols_.at(parts[0]);
      g.arity = static_cast<uint8_t>(parts.size() - 1);
      for (size_t i = 1; i < parts.size(); ++i) g.args[i - 1] = ids_.at(parts[i]);
      atoms.push_back(g);
    }
    return m_.WithStaticFacts(State({}, atoms, {}));
  }

  NamedState ToNamed(const State& s) const {
    NamedState out;
    for (const GroundAtom& g : s.atoms()) {
      if (static_.count(g.symbol)) continue;
      std::string a = ppddl::Lower(m_.vocabulary->at(g.symbol).name);
      for (int i = 0; i < g.arity; ++i) a += " " + names_.at(g.args[static_cast<size_t>(i)]);
      out.insert(a);
    }
    return out;
  }

  GroundAtom Action(const std::string& name, const std::vector<std::string>& args) const {
    GroundAtom g;
    g.symbol = symbols_.at(ppddl::Lower(name));
    g.arity = static_cast<uint8_t>(args.size());
    for (size_t i = 0; i < args.size(); ++i) g.args[i] = ids_.at(args[i]);
    return g;
  }

  // ½ Σ |P(s) − Q(s)| between the model's prediction and the reference's distribution.
  double Distance(const Prediction& p, const NamedDist& q) const {
    NamedDist mine;
    for (const auto& [s, prob] : p.successors) mine[ToNamed(s)] += prob;
    double d = p.noise;
    for (const auto& [s, prob] : mine) d += std::fabs(prob - (q.count(s) ? q.at(s) : 0.0));
    for (const auto& [s, prob] : q) {
      if (!mine.count(s)) d += prob;
    }
    return d / 2;
  }

 private:
  const ppddl::Model& m_;
  std::map<std::string, ObjectId> ids_;
  std::map<ObjectId, std::string> names_;
  std::map<std::string, SymbolId> symbols_;
  std::set<SymbolId> static_;
};

}  // namespace rulelab::testing
