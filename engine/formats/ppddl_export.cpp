#include "engine/formats/ppddl_export.h"

#include <algorithm>
#include <charconv>
#include <set>

namespace rulelab::ppddl {

const char* NoiseMappingName(NoiseMapping m) { return m == NoiseMapping::kNoChange ? "nochange" : "deadend"; }

std::optional<NoiseMapping> ParseNoiseMapping(const std::string& name) {
  if (name == "nochange") return NoiseMapping::kNoChange;
  if (name == "deadend") return NoiseMapping::kDeadEnd;
  return std::nullopt;
}

std::string ProbabilityText(double p) {
  char buf[512];
  auto res = std::to_chars(buf, buf + sizeof buf, p, std::chars_format::fixed);
  return std::string(buf, res.ptr);
}

namespace {

// ---- Exact sums of decimal probabilities (mdpsim adds them as rationals) --------------------

// A non-negative decimal: whole part and fractional digits.
struct Decimal {
  long whole = 0;
  std::string frac;

  static Decimal Parse(const std::string& s) {
    Decimal d;
    const size_t dot = s.find('.');
    d.whole = std::stol(s.substr(0, dot));
    if (dot != std::string::npos) d.frac = s.substr(dot + 1);
    return d;
  }
  void Pad(size_t n) {
    if (frac.size() < n) frac.append(n - frac.size(), '0');
  }
  Decimal Plus(Decimal o) const {
    Decimal a = *this;
    const size_t n = std::max(a.frac.size(), o.frac.size());
    a.Pad(n);
    o.Pad(n);
    int carry = 0;
    for (size_t i = n; i-- > 0;) {
      const int s = (a.frac[i] - '0') + (o.frac[i] - '0') + carry;
      a.frac[i] = static_cast<char>('0' + s % 10);
      carry = s / 10;
    }
    a.whole += o.whole + carry;
    return a;
  }
  bool GreaterThanOne() const {
    return whole > 1 || (whole == 1 && frac.find_first_not_of('0') != std::string::npos);
  }
  // 1 - this, REQUIRES this <= 1.
  Decimal OneMinus() const {
    if (whole >= 1) return Decimal{0, ""};
    Decimal r;
    r.frac = frac;
    int borrow = 0;
    for (size_t i = frac.size(); i-- > 0;) {
      int d = 0 - (frac[i] - '0') - borrow;
      borrow = d < 0;
      if (d < 0) d += 10;
      r.frac[i] = static_cast<char>('0' + d);
    }
    r.whole = borrow ? 0 : 1;  // 1.000 - 0.000 = 1
    return r;
  }
  std::string Text() const {
    std::string f = frac;
    while (!f.empty() && f.back() == '0') f.pop_back();
    return std::to_string(whole) + (f.empty() ? "" : "." + f);
  }
};

// Texts for `ps` whose exact decimal sum is at most 1: when the shortest texts add up to more
// (possible when the doubles sum to 1 only within rounding), the largest gives way.
std::vector<std::string> ProbabilityTexts(const std::vector<double>& ps) {
  std::vector<std::string> texts;
  Decimal sum;
  for (double p : ps) {
    texts.push_back(ProbabilityText(std::clamp(p, 0.0, 1.0)));
    sum = sum.Plus(Decimal::Parse(texts.back()));
  }
  if (!sum.GreaterThanOne() || texts.empty()) return texts;
  const size_t largest = static_cast<size_t>(std::max_element(ps.begin(), ps.end()) - ps.begin());
  Decimal others;
  for (size_t i = 0; i < texts.size(); ++i) {
    if (i != largest) others = others.Plus(Decimal::Parse(texts[i]));
  }
  texts[largest] = others.OneMinus().Text();
  return texts;
}

// ---- Building formulas and effects ---------------------------------------------------------

Formula Atom(const std::string& predicate, std::vector<Term> terms) {
  Formula f;
  f.kind = FormulaKind::kAtom;
  f.predicate = predicate;
  f.terms = std::move(terms);
  return f;
}
Formula Not(Formula x) {
  if (x.kind == FormulaKind::kNot) return std::move(x.children.front());
  Formula f;
  f.kind = FormulaKind::kNot;
  f.children.push_back(std::move(x));
  return f;
}
Formula And(std::vector<Formula> parts) {
  std::vector<Formula> flat;
  for (Formula& p : parts) {
    if (p.kind == FormulaKind::kAnd) {
      for (Formula& c : p.children) flat.push_back(std::move(c));
    } else {
      flat.push_back(std::move(p));
    }
  }
  if (flat.size() == 1) return std::move(flat.front());
  Formula f;
  f.kind = FormulaKind::kAnd;
  f.children = std::move(flat);
  return f;
}
Formula Quantify(FormulaKind kind, const std::vector<Term>& vars, Formula body) {
  if (vars.empty()) return body;
  Formula f;
  f.kind = kind;
  for (const Term& t : vars) f.variables.push_back(TypedName{t.name, Type{}, {}});
  f.children.push_back(std::move(body));
  return f;
}
Formula Equal(const Term& a, const Term& b) {
  Formula f;
  f.kind = FormulaKind::kEqual;
  f.terms = {a, b};
  return f;
}
Term Var(const std::string& name) { return Term{name, true, {}}; }

bool ValidPpddlName(const std::string& n) {
  static const std::set<std::string> reserved = {"and", "or", "not", "imply", "exists", "forall", "when",
                                                 "probabilistic", "either", "object", "define", "domain",
                                                 "problem", "number", "assign", "increase", "decrease",
                                                 "scale-up", "scale-down", "maximize", "minimize"};
  if (n.empty() || !((n[0] >= 'a' && n[0] <= 'z') || (n[0] >= 'A' && n[0] <= 'Z'))) return false;
  for (char c : n) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
    if (!ok) return false;
  }
  return !reserved.count(Lower(n));
}

class Exporter {
 public:
  Exporter(const Vocabulary& v, const RuleSet& rules, const ExportOptions& options)
      : v_(v), rules_(rules), options_(options) {}

  Result<Exported> Run(const State* state, const std::vector<rulelab::Literal>* goal) {
    RULELAB_RETURN_IF_ERROR(CheckExpressible(goal));
    RULELAB_RETURN_IF_ERROR(Names());
    Exported out;
    Domain& d = out.domain;
    d.name = options_.domain_name;
    if (options_.noise == NoiseMapping::kDeadEnd) out.dead_predicate = dead_;
    for (SymbolId s = 0; s < v_.size(); ++s) {
      const Symbol& sym = v_.at(s);
      if (!sym.is_primitive() || sym.is_function()) continue;
      PredicateDeclaration p;
      p.name = sym.name;
      for (int i = 0; i < sym.arity; ++i) p.parameters.push_back(TypedName{"?" + Lower(VariableName(i)), Type{}, {}});
      d.predicates.push_back(std::move(p));
    }
    if (!dead_.empty()) d.predicates.push_back(PredicateDeclaration{dead_, {}, {}});
    for (size_t r = 0; r < rules_.rules.size(); ++r) {
      RULELAB_ASSIGN_OR_RETURN(Action a, RuleSchema(r, out.schemas));
      d.actions.push_back(std::move(a));
    }
    if (!dead_.empty() && rules_.default_noise_probability > 0) {
      for (SymbolId a : v_.ActionSymbols()) d.actions.push_back(DefaultSchema(a, out.schemas));
    }
    std::set<ObjectId> constants_set(constants_.begin(), constants_.end());
    for (ObjectId o : constants_set) d.constants.push_back(TypedName{ObjectName(o), Type{}, {}});
    if (state) {
      RULELAB_ASSIGN_OR_RETURN(Problem p, MakeProblem(*state, goal, constants_set));
      out.problem = std::move(p);
    }
    Requirements(out);
    return out;
  }

 private:
  // ---- What PPDDL 1.0 can say --------------------------------------------------------------
  // Fails when `s` (used by `user`) or a symbol its definition uses has no PPDDL form.
  Status Expressible(SymbolId s, const std::string& user, const std::string& through) const {
    const Symbol& sym = v_.at(s);
    auto refuse = [&](const std::string& why) {
      return Error::Unsupported(user + ": '" + sym.name + "'" + through + " is " + why +
                                ", which PPDDL 1.0 cannot express");
    };
    if (sym.is_function()) return refuse(std::string("a function (") + SymbolKindName(sym.kind) + ")");
    if (sym.is_primitive()) return Status::Ok();
    if (sym.kind != SymbolKind::kConjunction) return refuse(std::string("a ") + SymbolKindName(sym.kind));
    for (const DefinitionLiteral& l : sym.definition.body) {
      RULELAB_RETURN_IF_ERROR(Expressible(l.symbol, user, " (used by '" + sym.name + "')"));
    }
    return Status::Ok();
  }

  Status CheckExpressible(const std::vector<rulelab::Literal>* goal) {
    for (size_t r = 0; r < rules_.rules.size(); ++r) {
      const Rule& rule = rules_.rules[r];
      const std::string user = "rule " + std::to_string(r + 1) + " (" + ToString(v_, rule.action) + " : " +
                               (rule.context.empty() ? "--" : ToString(v_, rule.context)) + ")";
      for (const rulelab::Literal& l : rule.context) RULELAB_RETURN_IF_ERROR(Expressible(l.symbol, user, ""));
      for (const Outcome& o : rule.outcomes) {
        for (const rulelab::Literal& l : o.changes) RULELAB_RETURN_IF_ERROR(Expressible(l.symbol, user, ""));
      }
      for (int i = 0; i < rule.action.arity; ++i) {
        const rulelab::Term t = rule.action.args[static_cast<size_t>(i)];
        if (!t.is_var()) constants_.push_back(t.object());
      }
      auto visit = [&](const rulelab::Literal& l) {
        for (int i = 0; i < l.arity; ++i) {
          if (!l.args[static_cast<size_t>(i)].is_var()) constants_.push_back(l.args[static_cast<size_t>(i)].object());
        }
      };
      for (const rulelab::Literal& l : rule.context) visit(l);
      for (const Outcome& o : rule.outcomes) {
        for (const rulelab::Literal& l : o.changes) visit(l);
      }
    }
    if (goal) {
      for (const rulelab::Literal& l : *goal) RULELAB_RETURN_IF_ERROR(Expressible(l.symbol, "the goal", ""));
    }
    for (ObjectId o : constants_) {
      if (o < 0) return Error::Unsupported("object " + std::to_string(o) + " has no PPDDL name");
    }
    return Status::Ok();
  }

  // Every name the domain will use must be a PPDDL name, and unique when case is ignored.
  Status Names() {
    std::map<std::string, std::string> seen;
    auto claim = [&](const std::string& name, const char* what) -> Status {
      if (!ValidPpddlName(name)) return Error::Unsupported(std::string(what) + " '" + name + "' is not a PPDDL name");
      auto [it, fresh] = seen.emplace(Lower(name), name);
      if (!fresh) {
        return Error::Unsupported("names '" + it->second + "' and '" + name +
                                  "' differ only in case, which PPDDL does not distinguish");
      }
      return Status::Ok();
    };
    for (SymbolId s = 0; s < v_.size(); ++s) {
      const Symbol& sym = v_.at(s);
      if (sym.is_primitive() && sym.is_predicate()) RULELAB_RETURN_IF_ERROR(claim(sym.name, "predicate"));
    }
    if (options_.noise == NoiseMapping::kDeadEnd) {
      dead_ = "dead";
      for (int k = 2; seen.count(Lower(dead_)); ++k) dead_ = "dead-" + std::to_string(k);
      seen.emplace(dead_, dead_);
    }
    for (SymbolId a : v_.ActionSymbols()) RULELAB_RETURN_IF_ERROR(claim(v_.at(a).name, "action"));
    for (const auto& [id, name] : options_.object_names) {
      if (!ValidPpddlName(name)) return Error::Unsupported("object name '" + name + "' is not a PPDDL name");
    }
    if (!ValidPpddlName(options_.domain_name) || !ValidPpddlName(options_.problem_name)) {
      return Error::InvalidArgument("domain and problem names must be PPDDL names");
    }
    return Status::Ok();
  }

  std::string ObjectName(ObjectId o) const {
    auto it = options_.object_names.find(o);
    return it != options_.object_names.end() ? it->second : "o" + std::to_string(o);
  }

  // ---- Literals, contexts and coverage -----------------------------------------------------
  using VarMap = std::map<int, Term>;  // rule (or definition) variable → PPDDL term

  Term TermOf(const rulelab::Term& t, const VarMap& m) const {
    if (!t.is_var()) return Term{ObjectName(t.object()), false, {}};
    return m.at(t.var());
  }
  Term Fresh() { return Var("?q" + std::to_string(++fresh_)); }

  // A conjunction symbol over `args`, expanded into the formula it stands for.
  Formula Expand(SymbolId s, const std::vector<Term>& args) {
    const Symbol& sym = v_.at(s);
    const Definition& d = sym.definition;
    std::vector<Term> vars(args);
    std::vector<Term> bound;
    for (int i = sym.arity; i < d.num_vars; ++i) {
      bound.push_back(Fresh());
      vars.push_back(bound.back());
    }
    std::vector<Formula> body;
    for (const DefinitionLiteral& l : d.body) {
      std::vector<Term> la;
      for (int i = 0; i < l.arity; ++i) la.push_back(vars[static_cast<size_t>(l.vars[static_cast<size_t>(i)])]);
      Formula f = v_.at(l.symbol).is_primitive() ? Atom(v_.at(l.symbol).name, la) : Expand(l.symbol, la);
      body.push_back(l.positive ? std::move(f) : Not(std::move(f)));
    }
    return Quantify(d.quantifier == Quantifier::kAll ? FormulaKind::kForall : FormulaKind::kExists, bound,
                    And(std::move(body)));
  }

  Formula LiteralFormula(const rulelab::Literal& l, const VarMap& m) {
    std::vector<Term> args;
    for (int i = 0; i < l.arity; ++i) args.push_back(TermOf(l.args[static_cast<size_t>(i)], m));
    const Symbol& sym = v_.at(l.symbol);
    Formula f = sym.is_primitive() ? Atom(sym.name, args) : Expand(l.symbol, args);
    return l.relation == Relation::kFalse ? Not(std::move(f)) : f;
  }

  Formula Context(const Rule& r, const VarMap& m) {
    std::vector<Formula> parts;
    for (const rulelab::Literal& l : r.context) parts.push_back(LiteralFormula(l, m));
    return And(std::move(parts));
  }

  // Every deictic reference differs from every action argument (coverage.h).
  static Formula Distinct(const std::vector<Term>& refs, const std::vector<Term>& positions) {
    std::vector<Formula> parts;
    for (const Term& d : refs) {
      for (const Term& p : positions) parts.push_back(Not(Equal(d, p)));
    }
    return And(std::move(parts));
  }

  // No other binding of the references satisfies the context: forall refs' (not (context' and
  // distinct' and not refs' = refs)).
  Formula Unique(const Rule& r, const std::vector<int>& refs, const VarMap& m, const std::vector<Term>& positions) {
    if (refs.empty()) return And({});
    VarMap other = m;
    std::vector<Term> fresh;
    std::vector<Formula> same;
    for (int d : refs) {
      fresh.push_back(Fresh());
      other[d] = fresh.back();
      same.push_back(Equal(fresh.back(), m.at(d)));
    }
    Formula violation = And({Context(r, other), Distinct(fresh, positions), Not(And(std::move(same)))});
    return Quantify(FormulaKind::kForall, fresh, Not(std::move(violation)));
  }

  // Rule r covers the ground action whose arguments are `positions`.
  Formula Covers(const Rule& r, const std::vector<Term>& positions) {
    VarMap m;
    std::vector<Formula> parts;
    for (int i = 0; i < r.action.arity; ++i) {
      const rulelab::Term t = r.action.args[static_cast<size_t>(i)];
      const Term& p = positions[static_cast<size_t>(i)];
      if (!t.is_var()) {
        parts.push_back(Equal(p, TermOf(t, m)));
      } else if (m.count(t.var())) {
        parts.push_back(Equal(p, m.at(t.var())));
      } else {
        m[t.var()] = p;
      }
    }
    const std::vector<int> refs = r.DeicticReferences();
    std::vector<Term> ref_terms;
    for (int d : refs) {
      ref_terms.push_back(Fresh());
      m[d] = ref_terms.back();
    }
    parts.push_back(Context(r, m));
    parts.push_back(Distinct(ref_terms, positions));
    parts.push_back(Unique(r, refs, m, positions));
    return Quantify(FormulaKind::kExists, ref_terms, And(std::move(parts)));
  }

  // ---- Schemas -----------------------------------------------------------------------------
  Effect AtomEffect(const std::string& predicate, std::vector<Term> terms, bool add) const {
    Effect e;
    e.kind = add ? EffectKind::kAdd : EffectKind::kDelete;
    e.predicate = predicate;
    e.terms = std::move(terms);
    return e;
  }

  // An outcome's changes as PPDDL effects (see the header on the order of changes).
  Effect OutcomeEffect(const Outcome& o, const VarMap& m, const std::vector<int>& refs, const Rule& r) const {
    auto is_ref = [&](const rulelab::Term& t) {
      return t.is_var() && std::find(refs.begin(), refs.end(), t.var()) != refs.end();
    };
    auto is_arg = [&](const rulelab::Term& t) {
      for (int i = 0; i < r.action.arity; ++i) {
        if (r.action.args[static_cast<size_t>(i)] == t) return true;
      }
      return false;
    };
    Effect all;
    all.kind = EffectKind::kAnd;
    for (size_t i = 0; i < o.changes.size(); ++i) {
      const rulelab::Literal& l = o.changes[i];
      std::vector<Term> args;
      for (int k = 0; k < l.arity; ++k) args.push_back(TermOf(l.args[static_cast<size_t>(k)], m));
      Effect e = AtomEffect(v_.at(l.symbol).name, args, l.relation == Relation::kTrue);
      std::vector<Formula> guards;
      bool undone = false;
      for (size_t j = i + 1; l.relation == Relation::kTrue && j < o.changes.size(); ++j) {
        const rulelab::Literal& later = o.changes[j];
        if (later.relation != Relation::kFalse || later.symbol != l.symbol) continue;
        std::vector<Formula> same;
        bool never = false;
        for (int k = 0; k < l.arity; ++k) {
          const rulelab::Term a = l.args[static_cast<size_t>(k)], b = later.args[static_cast<size_t>(k)];
          if (a == b) continue;
          if ((!a.is_var() && !b.is_var()) || (is_ref(a) && is_arg(b)) || (is_ref(b) && is_arg(a))) never = true;
          same.push_back(Equal(TermOf(a, m), TermOf(b, m)));
        }
        if (never) continue;
        if (same.empty()) undone = true;
        guards.push_back(Not(And(std::move(same))));
      }
      if (undone) continue;
      if (!guards.empty()) {
        Effect w;
        w.kind = EffectKind::kWhen;
        w.condition.push_back(And(std::move(guards)));
        w.children.push_back(std::move(e));
        e = std::move(w);
      }
      all.children.push_back(std::move(e));
    }
    if (all.children.size() == 1) return std::move(all.children.front());
    return all;
  }

  Effect Probabilistic(std::vector<double> ps, std::vector<Effect> effects) const {
    if (ps.size() == 1 && ps[0] == 1) return std::move(effects.front());
    Effect e;
    e.kind = EffectKind::kProbabilistic;
    const std::vector<std::string> texts = ProbabilityTexts(ps);
    for (size_t i = 0; i < ps.size(); ++i) {
      e.probabilities.push_back(Number{texts[i], ps[i]});
      e.children.push_back(std::move(effects[i]));
    }
    if (e.children.empty()) e.kind = EffectKind::kAnd;
    return e;
  }

  Formula NotDead() const { return Not(Atom(dead_, {})); }

  // The precondition that no rule of `action` but `except` covers.
  std::vector<Formula> NoOtherCovers(SymbolId action, size_t except, const std::vector<Term>& positions) {
    std::vector<Formula> parts;
    for (size_t k = 0; k < rules_.rules.size(); ++k) {
      if (k != except && rules_.rules[k].action.symbol == action) parts.push_back(Not(Covers(rules_.rules[k], positions)));
    }
    return parts;
  }

  Result<Action> RuleSchema(size_t index, std::vector<ExportedSchema>& schemas) {
    const Rule& r = rules_.rules[index];
    fresh_ = 0;
    Action a;
    a.name = UniqueSchemaName(v_.at(r.action.symbol).name + "-rule" + std::to_string(index + 1));
    VarMap m;
    std::vector<Formula> pre;
    std::vector<Term> positions;
    for (int i = 0; i < r.action.arity; ++i) {
      const rulelab::Term t = r.action.args[static_cast<size_t>(i)];
      Term p;
      if (t.is_var() && !m.count(t.var())) {
        p = Var("?" + Lower(VariableName(t.var())));
        m[t.var()] = p;
      } else {
        p = Var("?a" + std::to_string(i + 1));
        pre.push_back(Equal(p, TermOf(t, m)));
      }
      positions.push_back(p);
      a.parameters.push_back(TypedName{p.name, Type{}, {}});
    }
    ExportedSchema info{a.name, r.action.symbol, static_cast<int>(index), r.DeicticReferences()};
    std::vector<Term> refs;
    for (int d : info.deictic) {
      refs.push_back(Var("?" + Lower(VariableName(d))));
      m[d] = refs.back();
      a.parameters.push_back(TypedName{refs.back().name, Type{}, {}});
    }
    pre.push_back(Context(r, m));
    pre.push_back(Distinct(refs, positions));
    pre.push_back(Unique(r, info.deictic, m, positions));
    for (Formula& f : NoOtherCovers(r.action.symbol, index, positions)) pre.push_back(std::move(f));
    if (!dead_.empty()) pre.push_back(NotDead());
    a.precondition = And(std::move(pre));
    std::vector<double> ps;
    std::vector<Effect> effects;
    for (const Outcome& o : r.outcomes) {
      if (o.probability <= 0) continue;
      ps.push_back(o.probability);
      effects.push_back(OutcomeEffect(o, m, info.deictic, r));
    }
    if (!dead_.empty() && r.noise_probability > 0) {
      ps.push_back(r.noise_probability);
      effects.push_back(AtomEffect(dead_, {}, true));
    }
    a.effect = Probabilistic(std::move(ps), std::move(effects));
    schemas.push_back(std::move(info));
    return a;
  }

  // kDeadEnd: the default rule of `action` as a schema that applies when not exactly one rule
  // covers, and dies with the default noise probability.
  Action DefaultSchema(SymbolId action, std::vector<ExportedSchema>& schemas) {
    fresh_ = 0;
    Action a;
    a.name = UniqueSchemaName(v_.at(action).name + "-default");
    std::vector<Term> positions;
    for (int i = 0; i < v_.at(action).arity; ++i) {
      positions.push_back(Var("?" + Lower(VariableName(i))));
      a.parameters.push_back(TypedName{positions.back().name, Type{}, {}});
    }
    std::vector<Formula> pre;
    for (size_t k = 0; k < rules_.rules.size(); ++k) {
      if (rules_.rules[k].action.symbol != action) continue;
      std::vector<Formula> only = NoOtherCovers(action, k, positions);
      only.insert(only.begin(), Covers(rules_.rules[k], positions));
      pre.push_back(Not(And(std::move(only))));
    }
    pre.push_back(NotDead());
    a.precondition = And(std::move(pre));
    std::vector<Effect> die;
    die.push_back(AtomEffect(dead_, {}, true));
    a.effect = Probabilistic({rules_.default_noise_probability}, std::move(die));
    schemas.push_back(ExportedSchema{a.name, action, -1, {}});
    return a;
  }

  std::string UniqueSchemaName(const std::string& stem) {
    std::string name = stem;
    for (int k = 2; !schema_names_.insert(Lower(name)).second; ++k) name = stem + "-" + std::to_string(k);
    return name;
  }

  // ---- The problem and the requirements ------------------------------------------------------
  Result<Problem> MakeProblem(const State& state, const std::vector<rulelab::Literal>* goal,
                              const std::set<ObjectId>& constants) {
    Problem p;
    p.name = options_.problem_name;
    p.domain = options_.domain_name;
    for (ObjectId o : state.objects()) {
      if (o < 0) return Error::Unsupported("object " + std::to_string(o) + " has no PPDDL name");
      if (!constants.count(o)) p.objects.push_back(TypedName{ObjectName(o), Type{}, {}});
    }
    for (const GroundAtom& g : state.atoms()) {
      if (g.symbol >= v_.size() || !v_.at(g.symbol).is_primitive() || v_.at(g.symbol).is_function()) continue;
      InitAtom a;
      a.predicate = v_.at(g.symbol).name;
      for (int i = 0; i < g.arity; ++i) a.terms.push_back(Term{ObjectName(g.args[static_cast<size_t>(i)]), false, {}});
      p.init.push_back(std::move(a));
    }
    if (goal) {
      fresh_ = 0;
      std::vector<Formula> parts;
      for (const rulelab::Literal& l : *goal) {
        for (int i = 0; i < l.arity; ++i) {
          if (l.args[static_cast<size_t>(i)].is_var()) return Error::InvalidArgument("the goal must be ground");
        }
        parts.push_back(LiteralFormula(l, {}));
      }
      p.goal = And(std::move(parts));
    }
    if (options_.goal_reward) {
      if (*options_.goal_reward < 0) return Error::InvalidArgument("a goal reward must not be negative in PPDDL");
      p.goal_reward = Number{ProbabilityText(*options_.goal_reward), *options_.goal_reward};
      p.metric = Metric{true, "reward", {}};
    }
    return p;
  }

  struct Used {
    bool negation = false, equality = false, exists = false, forall = false, when = false, probabilistic = false;
  };
  static void Visit(const Formula& f, Used& u) {
    if (f.kind == FormulaKind::kNot && f.children.front().kind == FormulaKind::kAtom) u.negation = true;
    if (f.kind == FormulaKind::kEqual) u.equality = true;
    if (f.kind == FormulaKind::kExists) u.exists = true;
    if (f.kind == FormulaKind::kForall) u.forall = true;
    for (const Formula& c : f.children) Visit(c, u);
  }
  static void Visit(const Effect& e, Used& u) {
    if (e.kind == EffectKind::kWhen) u.when = true;
    if (e.kind == EffectKind::kProbabilistic) u.probabilistic = true;
    for (const Formula& c : e.condition) Visit(c, u);
    for (const Effect& c : e.children) Visit(c, u);
  }

  void Requirements(Exported& out) const {
    Used u;
    for (const Action& a : out.domain.actions) {
      if (a.precondition) Visit(*a.precondition, u);
      if (a.effect) Visit(*a.effect, u);
    }
    if (out.problem && out.problem->goal) Visit(*out.problem->goal, u);
    auto add = [&](bool used, const char* name) {
      if (used) out.domain.requirements.push_back(Requirement{name, {}});
    };
    add(u.negation, ":negative-preconditions");
    add(u.equality, ":equality");
    add(u.exists, ":existential-preconditions");
    add(u.forall, ":universal-preconditions");
    add(u.when, ":conditional-effects");
    add(true, ":probabilistic-effects");
    add(options_.goal_reward.has_value(), ":rewards");
  }

  const Vocabulary& v_;
  const RuleSet& rules_;
  const ExportOptions& options_;
  std::string dead_;
  std::vector<ObjectId> constants_;
  std::set<std::string> schema_names_;
  int fresh_ = 0;
};

}  // namespace

Result<Exported> ExportPpddl(const Vocabulary& v, const RuleSet& rules, const ExportOptions& options,
                             const State* state, const std::vector<Literal>* goal) {
  for (const Rule& r : rules.rules) {
    if (Status s = ValidateRule(v, r); !s.ok()) return s.error();
  }
  return Exporter(v, rules, options).Run(state, goal);
}

}  // namespace rulelab::ppddl
