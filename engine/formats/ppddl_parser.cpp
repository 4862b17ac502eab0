#include "engine/formats/ppddl_parser.h"

#include <cmath>

#include "engine/formats/ppddl_lexer.h"
#include "engine/formats/prada_text.h"
#include "engine/logic/state.h"

namespace rulelab::ppddl {

namespace {

bool Is(const Token& t, TokenKind kind, const char* lowered = nullptr) {
  return t.kind == kind && (!lowered || Lower(t.text) == lowered);
}

// Words of the formula and effect grammar: mdpsim does not take them as predicate names, and a
// tree with such a predicate would not read back as itself.
bool Reserved(const std::string& name) {
  static const char* const kWords[] = {"and", "or", "not", "imply", "exists", "forall", "when", "probabilistic",
                                       "assign", "scale-up", "scale-down", "increase", "decrease"};
  const std::string l = Lower(name);
  for (const char* w : kWords) {
    if (l == w) return true;
  }
  return false;
}

std::string Describe(const Token& t) {
  switch (t.kind) {
    case TokenKind::kEnd: return "the end of the file";
    case TokenKind::kOpen: return "'('";
    case TokenKind::kClose: return "')'";
    default: return "'" + t.text + "'";
  }
}

class Parser {
 public:
  Parser(std::vector<Token> tokens, std::string source) : tokens_(std::move(tokens)), source_(std::move(source)) {}

  Result<Document> Run() {
    Document doc;
    while (!Is(Peek(), TokenKind::kEnd)) {
      if (Is(Peek(), TokenKind::kClose)) return Fail(Peek(), "unexpected ')' (unbalanced parentheses)");
      RULELAB_RETURN_IF_ERROR(Open("a definition"));
      const Pos define_pos = Peek().pos;
      if (!Is(Peek(), TokenKind::kName, "define")) return Expected("'define'");
      Next();
      RULELAB_RETURN_IF_ERROR(Open("'(domain ...)' or '(problem ...)'"));
      const Token head = Next();
      if (Is(head, TokenKind::kName, "domain")) {
        Domain d;
        d.source = source_;
        d.pos = define_pos;
        RULELAB_ASSIGN_OR_RETURN(d.name, NameToken("a domain name"));
        RULELAB_RETURN_IF_ERROR(Close());
        RULELAB_RETURN_IF_ERROR(DomainBody(d));
        doc.domains.push_back(std::move(d));
      } else if (Is(head, TokenKind::kName, "problem")) {
        Problem p;
        p.source = source_;
        p.pos = define_pos;
        RULELAB_ASSIGN_OR_RETURN(p.name, NameToken("a problem name"));
        RULELAB_RETURN_IF_ERROR(Close());
        RULELAB_RETURN_IF_ERROR(ProblemBody(p));
        doc.problems.push_back(std::move(p));
      } else {
        return Fail(head, "expected 'domain' or 'problem', found " + Describe(head));
      }
    }
    return doc;
  }

 private:
  const Token& Peek(size_t k = 0) const { return tokens_[std::min(i_ + k, tokens_.size() - 1)]; }
  const Token& Next() {
    const Token& t = Peek();
    if (i_ + 1 < tokens_.size()) ++i_;
    return t;
  }

  Error Fail(const Pos& pos, const std::string& what) const { return Error::Parse(Where(source_, pos) + ": " + what); }
  Error Fail(const Token& t, const std::string& what) const { return Fail(t.pos, what); }
  // At the end of the text the innermost '(' that is still open is the one to point at.
  Error Expected(const std::string& what) const {
    if (Is(Peek(), TokenKind::kEnd) && !open_.empty()) {
      return Fail(open_.back(), "unbalanced parentheses: this '(' is never closed");
    }
    return Fail(Peek(), "expected " + what + ", found " + Describe(Peek()));
  }
  Error Unsupported(const Token& t, const std::string& what) const {
    return Error::Unsupported(Where(source_, t.pos) + ": " + what);
  }

  Status Open(const std::string& what) {
    if (!Is(Peek(), TokenKind::kOpen)) return Expected("'(' starting " + what);
    if (static_cast<int>(open_.size()) >= kMaxDepth) {
      return Fail(Peek(), "parentheses nested deeper than " + std::to_string(kMaxDepth));
    }
    open_.push_back(Next().pos);
    return Status::Ok();
  }
  Status Close() {
    if (!Is(Peek(), TokenKind::kClose)) return Expected("')'");
    Next();
    open_.pop_back();
    return Status::Ok();
  }
  Result<std::string> NameToken(const std::string& what) {
    if (!Is(Peek(), TokenKind::kName)) return Expected(what);
    return Next().text;
  }
  // A predicate's name: a name that is not a word of the grammar.
  Result<std::string> PredicateName(const std::string& what) {
    if (Is(Peek(), TokenKind::kName) && Reserved(Peek().text)) {
      return Fail(Peek(), "'" + Peek().text + "' is a keyword and cannot name a predicate");
    }
    return NameToken(what);
  }

  // ---- Types and typed lists -------------------------------------------------------------
  Result<Type> ParseType() {
    Type t;
    if (Is(Peek(), TokenKind::kName)) {
      const std::string name = Next().text;
      if (Lower(name) != "object") t.names.push_back(name);
      return t;
    }
    RULELAB_RETURN_IF_ERROR(Open("a type"));
    if (!Is(Peek(), TokenKind::kName, "either")) return Expected("'either'");
    Next();
    t.either = true;
    while (Is(Peek(), TokenKind::kName)) t.names.push_back(Next().text);
    if (t.names.empty()) return Expected("a type name");
    RULELAB_RETURN_IF_ERROR(Close());
    return t;
  }

  // name* [- type name* [- type ...]] up to (not including) ')'; `variables` chooses ?x or x.
  Result<std::vector<TypedName>> TypedList(bool variables) {
    std::vector<TypedName> out;
    size_t untyped = 0;  // first entry without a type yet
    const TokenKind kind = variables ? TokenKind::kVariable : TokenKind::kName;
    while (!Is(Peek(), TokenKind::kClose)) {
      if (Is(Peek(), TokenKind::kOperator) && Peek().text == "-") {
        if (untyped == out.size()) return Fail(Peek(), "'-' with no name before it");
        Next();
        RULELAB_ASSIGN_OR_RETURN(Type t, ParseType());
        for (size_t j = untyped; j < out.size(); ++j) out[j].type = t;
        untyped = out.size();
        continue;
      }
      if (!Is(Peek(), kind)) return Expected(variables ? "a variable (?name), '-' or ')'" : "a name, '-' or ')'");
      const Token& t = Next();
      out.push_back(TypedName{t.text, Type{}, t.pos});
    }
    return out;
  }

  Result<std::vector<TypedName>> ParenthesisedVariables(const std::string& what) {
    RULELAB_RETURN_IF_ERROR(Open(what));
    RULELAB_ASSIGN_OR_RETURN(std::vector<TypedName> vars, TypedList(true));
    RULELAB_RETURN_IF_ERROR(Close());
    return vars;
  }

  // ---- Terms and atoms -------------------------------------------------------------------
  // Terms up to ')': names or variables.
  Result<std::vector<Term>> Terms(bool allow_variables) {
    std::vector<Term> out;
    while (!Is(Peek(), TokenKind::kClose)) {
      const Token& t = Peek();
      if (Is(t, TokenKind::kName) || (allow_variables && Is(t, TokenKind::kVariable))) {
        out.push_back(Term{t.text, t.kind == TokenKind::kVariable, t.pos});
        Next();
      } else if (Is(t, TokenKind::kVariable)) {
        return Fail(t, "variable '" + t.text + "' in a ground atom");
      } else if (Is(t, TokenKind::kOpen)) {
        return Unsupported(t, "a function term '(...)' as an argument is not supported (numeric fluents)");
      } else if (Is(t, TokenKind::kNumber)) {
        return Unsupported(t, "a number as an argument is not supported (numeric fluents)");
      } else {
        return Expected("a term or ')'");
      }
    }
    return out;
  }

  // ---- Formulas --------------------------------------------------------------------------
  Result<Formula> ParseFormula() {
    Formula f;
    f.pos = Peek().pos;
    if (Is(Peek(), TokenKind::kName)) {  // a bare nullary atom, as mdpsim allows
      f.kind = FormulaKind::kAtom;
      RULELAB_ASSIGN_OR_RETURN(f.predicate, PredicateName("a formula"));
      return f;
    }
    RULELAB_RETURN_IF_ERROR(Open("a formula"));
    const Token head = Peek();
    const std::string h = Lower(head.text);
    if (Is(head, TokenKind::kName) && (h == "and" || h == "or" || h == "not" || h == "imply")) {
      Next();
      f.kind = h == "and" ? FormulaKind::kAnd : h == "or" ? FormulaKind::kOr : h == "not" ? FormulaKind::kNot : FormulaKind::kImply;
      while (!Is(Peek(), TokenKind::kClose)) {
        if (Is(Peek(), TokenKind::kEnd)) return Expected("')'");
        RULELAB_ASSIGN_OR_RETURN(Formula c, ParseFormula());
        f.children.push_back(std::move(c));
      }
      const size_t want = f.kind == FormulaKind::kNot ? 1 : f.kind == FormulaKind::kImply ? 2 : f.children.size();
      if (f.children.size() != want) {
        return Fail(head, "'" + h + "' takes " + std::to_string(want) + " formula" + (want == 1 ? "" : "s") + ", not " +
                              std::to_string(f.children.size()));
      }
    } else if (Is(head, TokenKind::kName) && (h == "exists" || h == "forall")) {
      Next();
      f.kind = h == "exists" ? FormulaKind::kExists : FormulaKind::kForall;
      RULELAB_ASSIGN_OR_RETURN(f.variables, ParenthesisedVariables("the quantified variables"));
      RULELAB_ASSIGN_OR_RETURN(Formula body, ParseFormula());
      f.children.push_back(std::move(body));
    } else if (Is(head, TokenKind::kOperator) && head.text == "=") {
      Next();
      f.kind = FormulaKind::kEqual;
      RULELAB_ASSIGN_OR_RETURN(f.terms, Terms(true));
      if (f.terms.size() != 2) return Fail(head, "'=' takes two terms, not " + std::to_string(f.terms.size()));
    } else if (Is(head, TokenKind::kOperator) && head.text != "-") {
      return Unsupported(head, "numeric comparison '" + head.text + "' is not supported (numeric fluents)");
    } else if (Is(head, TokenKind::kName)) {
      if (h == "when" || h == "probabilistic") return Fail(head, "'" + h + "' is an effect, not a formula");
      f.kind = FormulaKind::kAtom;
      RULELAB_ASSIGN_OR_RETURN(f.predicate, PredicateName("a predicate"));
      RULELAB_ASSIGN_OR_RETURN(f.terms, Terms(true));
    } else {
      return Expected("a formula");
    }
    RULELAB_RETURN_IF_ERROR(Close());
    return f;
  }

  // ---- Effects ---------------------------------------------------------------------------
  Result<Effect> ParseEffect() {
    Effect e;
    e.pos = Peek().pos;
    if (Is(Peek(), TokenKind::kName)) {
      e.kind = EffectKind::kAdd;
      RULELAB_ASSIGN_OR_RETURN(e.predicate, PredicateName("an effect"));
      return e;
    }
    RULELAB_RETURN_IF_ERROR(Open("an effect"));
    const Token head = Peek();
    const std::string h = Lower(head.text);
    if (!Is(head, TokenKind::kName)) return Expected("an effect");
    Next();
    if (h == "and") {
      e.kind = EffectKind::kAnd;
      while (!Is(Peek(), TokenKind::kClose)) {
        if (Is(Peek(), TokenKind::kEnd)) return Expected("')'");
        RULELAB_ASSIGN_OR_RETURN(Effect c, ParseEffect());
        e.children.push_back(std::move(c));
      }
    } else if (h == "not") {
      e.kind = EffectKind::kDelete;
      if (Is(Peek(), TokenKind::kName)) {
        RULELAB_ASSIGN_OR_RETURN(e.predicate, PredicateName("a predicate"));
      } else {
        RULELAB_RETURN_IF_ERROR(Open("the atom to delete"));
        if (!Is(Peek(), TokenKind::kName)) return Expected("a predicate (a delete effect negates one atom)");
        RULELAB_ASSIGN_OR_RETURN(e.predicate, PredicateName("a predicate"));
        RULELAB_ASSIGN_OR_RETURN(e.terms, Terms(true));
        RULELAB_RETURN_IF_ERROR(Close());
      }
    } else if (h == "when") {
      e.kind = EffectKind::kWhen;
      RULELAB_ASSIGN_OR_RETURN(Formula c, ParseFormula());
      e.condition.push_back(std::move(c));
      RULELAB_ASSIGN_OR_RETURN(Effect body, ParseEffect());
      e.children.push_back(std::move(body));
    } else if (h == "forall") {
      e.kind = EffectKind::kForall;
      RULELAB_ASSIGN_OR_RETURN(e.variables, ParenthesisedVariables("the quantified variables"));
      RULELAB_ASSIGN_OR_RETURN(Effect body, ParseEffect());
      e.children.push_back(std::move(body));
    } else if (h == "probabilistic") {
      e.kind = EffectKind::kProbabilistic;
      RULELAB_RETURN_IF_ERROR(Outcomes(head, e));
    } else if (h == "assign" || h == "scale-up" || h == "scale-down" || h == "increase" || h == "decrease") {
      return Unsupported(head, "effect '" + h + "' is not supported (numeric fluents and rewards in effects)");
    } else if (h == "exists" || h == "or" || h == "imply") {
      return Fail(head, "'" + h + "' is a formula, not an effect");
    } else {
      e.kind = EffectKind::kAdd;
      e.predicate = head.text;
      RULELAB_ASSIGN_OR_RETURN(e.terms, Terms(true));
    }
    RULELAB_RETURN_IF_ERROR(Close());
    return e;
  }

  // (probabilistic p1 e1 p2 e2 ...): each p in [0, 1], their sum at most 1 (mdpsim's checks;
  // the sum is compared with a tolerance because decimals like 0.1 are not exact doubles).
  Status Outcomes(const Token& head, Effect& e) {
    double sum = 0;
    while (!Is(Peek(), TokenKind::kClose)) {
      if (!Is(Peek(), TokenKind::kNumber)) return Expected("an outcome probability");
      const Token& number = Next();
      RULELAB_ASSIGN_OR_RETURN(double p, NumberValue(number, source_));
      if (p > 1) return Fail(number, "outcome probability " + number.text + " is greater than 1");
      sum += p;
      e.probabilities.push_back(Number{number.text, p});
      RULELAB_ASSIGN_OR_RETURN(Effect c, ParseEffect());
      e.children.push_back(std::move(c));
    }
    if (e.children.empty()) return Fail(head, "'probabilistic' needs at least one outcome");
    if (sum > 1 + 1e-9) {
      return Fail(head, "outcome probabilities add up to " + FormatNumber(sum) + ", more than 1");
    }
    return Status::Ok();
  }

  // ---- Domains ---------------------------------------------------------------------------
  Status Requirements(std::vector<Requirement>& out) {
    while (!Is(Peek(), TokenKind::kClose)) {
      if (!Is(Peek(), TokenKind::kKeyword)) return Expected("a requirement (:name) or ')'");
      out.push_back(Requirement{Peek().text, Peek().pos});
      Next();
    }
    return Status::Ok();
  }

  Status Once(bool& seen, const Token& keyword) {
    if (seen) return Fail(keyword, "section '" + keyword.text + "' appears twice");
    seen = true;
    return Status::Ok();
  }

  Status DomainBody(Domain& d) {
    bool req = false, types = false, constants = false, predicates = false;
    while (!Is(Peek(), TokenKind::kClose)) {
      RULELAB_RETURN_IF_ERROR(Open("a domain section"));
      const Token key = Peek();
      if (!Is(key, TokenKind::kKeyword)) return Expected("a section keyword such as ':predicates'");
      Next();
      const std::string k = Lower(key.text);
      if (k == ":requirements") {
        RULELAB_RETURN_IF_ERROR(Once(req, key));
        RULELAB_RETURN_IF_ERROR(Requirements(d.requirements));
      } else if (k == ":types") {
        RULELAB_RETURN_IF_ERROR(Once(types, key));
        RULELAB_ASSIGN_OR_RETURN(std::vector<TypedName> names, TypedList(false));
        for (auto& n : names) d.types.push_back(TypeDeclaration{n.name, n.type, n.pos});
      } else if (k == ":constants") {
        RULELAB_RETURN_IF_ERROR(Once(constants, key));
        RULELAB_ASSIGN_OR_RETURN(d.constants, TypedList(false));
      } else if (k == ":predicates") {
        RULELAB_RETURN_IF_ERROR(Once(predicates, key));
        while (!Is(Peek(), TokenKind::kClose)) {
          RULELAB_RETURN_IF_ERROR(Open("a predicate declaration"));
          PredicateDeclaration p;
          p.pos = Peek().pos;
          RULELAB_ASSIGN_OR_RETURN(p.name, PredicateName("a predicate name"));
          RULELAB_ASSIGN_OR_RETURN(p.parameters, TypedList(true));
          RULELAB_RETURN_IF_ERROR(Close());
          d.predicates.push_back(std::move(p));
        }
      } else if (k == ":action") {
        RULELAB_RETURN_IF_ERROR(ParseAction(d));
        continue;  // ParseAction consumed the closing ')'
      } else if (k == ":functions") {
        return Unsupported(key, "section ':functions' is not supported (numeric fluents)");
      } else if (k == ":derived") {
        return Unsupported(key, "section ':derived' is not supported (derived predicates are not part of PPDDL 1.0)");
      } else if (k == ":durative-action") {
        return Unsupported(key, "section ':durative-action' is not supported");
      } else {
        return Unsupported(key, "domain section '" + key.text + "' is not supported");
      }
      RULELAB_RETURN_IF_ERROR(Close());
    }
    return Close();
  }

  Status ParseAction(Domain& d) {
    Action a;
    a.pos = Peek().pos;
    RULELAB_ASSIGN_OR_RETURN(a.name, NameToken("an action name"));
    bool params = false, pre = false, eff = false;
    while (!Is(Peek(), TokenKind::kClose)) {
      const Token key = Peek();
      if (!Is(key, TokenKind::kKeyword)) return Expected("':parameters', ':precondition', ':effect' or ')'");
      Next();
      const std::string k = Lower(key.text);
      if (k == ":parameters") {
        RULELAB_RETURN_IF_ERROR(Once(params, key));
        RULELAB_ASSIGN_OR_RETURN(a.parameters, ParenthesisedVariables("the parameters"));
      } else if (k == ":precondition") {
        RULELAB_RETURN_IF_ERROR(Once(pre, key));
        RULELAB_ASSIGN_OR_RETURN(Formula f, ParseFormula());
        a.precondition = std::move(f);
      } else if (k == ":effect") {
        RULELAB_RETURN_IF_ERROR(Once(eff, key));
        RULELAB_ASSIGN_OR_RETURN(Effect e, ParseEffect());
        a.effect = std::move(e);
      } else {
        return Unsupported(key, "action part '" + key.text + "' is not supported");
      }
    }
    d.actions.push_back(std::move(a));
    return Close();
  }

  // ---- Problems --------------------------------------------------------------------------
  Status ProblemBody(Problem& p) {
    bool dom = false, req = false, objects = false, init = false, goal = false, reward = false, metric = false;
    while (!Is(Peek(), TokenKind::kClose)) {
      RULELAB_RETURN_IF_ERROR(Open("a problem section"));
      const Token key = Peek();
      if (!Is(key, TokenKind::kKeyword)) return Expected("a section keyword such as ':init'");
      Next();
      const std::string k = Lower(key.text);
      if (k == ":domain") {
        RULELAB_RETURN_IF_ERROR(Once(dom, key));
        p.domain_pos = Peek().pos;
        RULELAB_ASSIGN_OR_RETURN(p.domain, NameToken("the domain's name"));
      } else if (k == ":requirements") {
        RULELAB_RETURN_IF_ERROR(Once(req, key));
        RULELAB_RETURN_IF_ERROR(Requirements(p.requirements));
      } else if (k == ":objects") {
        RULELAB_RETURN_IF_ERROR(Once(objects, key));
        RULELAB_ASSIGN_OR_RETURN(p.objects, TypedList(false));
      } else if (k == ":init") {
        RULELAB_RETURN_IF_ERROR(Once(init, key));
        RULELAB_RETURN_IF_ERROR(Init(p));
      } else if (k == ":goal") {
        RULELAB_RETURN_IF_ERROR(Once(goal, key));
        RULELAB_ASSIGN_OR_RETURN(Formula f, ParseFormula());
        p.goal = std::move(f);
      } else if (k == ":goal-reward") {
        RULELAB_RETURN_IF_ERROR(Once(reward, key));
        p.goal_reward_pos = Peek().pos;
        if (!Is(Peek(), TokenKind::kNumber)) {
          if (Is(Peek(), TokenKind::kClose) || Is(Peek(), TokenKind::kEnd)) return Expected("a number");
          return Unsupported(Peek(), "a goal reward other than a number is not supported");
        }
        const Token& number = Next();
        RULELAB_ASSIGN_OR_RETURN(double v, NumberValue(number, source_));
        p.goal_reward = Number{number.text, v};
      } else if (k == ":metric") {
        RULELAB_RETURN_IF_ERROR(Once(metric, key));
        RULELAB_RETURN_IF_ERROR(ParseMetric(p));
      } else {
        return Unsupported(key, "problem section '" + key.text + "' is not supported");
      }
      RULELAB_RETURN_IF_ERROR(Close());
    }
    if (!dom) return Fail(p.pos, "problem '" + p.name + "' names no domain: '(:domain name)' is missing");
    return Close();
  }

  Status Init(Problem& p) {
    while (!Is(Peek(), TokenKind::kClose)) {
      InitAtom atom;
      atom.pos = Peek().pos;
      if (Is(Peek(), TokenKind::kName)) {
        RULELAB_ASSIGN_OR_RETURN(atom.predicate, PredicateName("an initial atom"));
        p.init.push_back(std::move(atom));
        continue;
      }
      RULELAB_RETURN_IF_ERROR(Open("an initial atom"));
      const Token head = Peek();
      if (Is(head, TokenKind::kName, "probabilistic")) {
        return Unsupported(head, "a probabilistic initial state is not supported");
      }
      if (Is(head, TokenKind::kOperator) && head.text == "=") {
        return Unsupported(head, "function values '(= ...)' in :init are not supported (numeric fluents)");
      }
      if (Is(head, TokenKind::kName, "not") || Is(head, TokenKind::kName, "and")) {
        return Fail(head, "':init' lists ground atoms; '" + Lower(head.text) + "' is not allowed here");
      }
      if (!Is(head, TokenKind::kName)) return Expected("a predicate");
      RULELAB_ASSIGN_OR_RETURN(atom.predicate, PredicateName("a predicate"));
      RULELAB_ASSIGN_OR_RETURN(atom.terms, Terms(false));
      RULELAB_RETURN_IF_ERROR(Close());
      p.init.push_back(std::move(atom));
    }
    return Status::Ok();
  }

  // (:metric maximize (reward)): a direction and one fluent, with or without parentheses.
  Status ParseMetric(Problem& p) {
    Metric m;
    m.pos = Peek().pos;
    if (Is(Peek(), TokenKind::kName, "maximize")) {
      m.maximize = true;
    } else if (Is(Peek(), TokenKind::kName, "minimize")) {
      m.maximize = false;
    } else {
      return Expected("'maximize' or 'minimize'");
    }
    Next();
    if (Is(Peek(), TokenKind::kName)) {
      m.fluent = Next().text;
    } else {
      RULELAB_RETURN_IF_ERROR(Open("the metric's fluent"));
      if (!Is(Peek(), TokenKind::kName)) {
        if (Is(Peek(), TokenKind::kOperator)) return Unsupported(Peek(), "a metric expression is not supported");
        return Expected("a fluent name");
      }
      m.fluent = Next().text;
      if (!Is(Peek(), TokenKind::kClose)) return Unsupported(Peek(), "a metric fluent with arguments is not supported");
      RULELAB_RETURN_IF_ERROR(Close());
    }
    p.metric = m;
    return Status::Ok();
  }

  std::vector<Token> tokens_;
  std::string source_;
  size_t i_ = 0;
  std::vector<Pos> open_;  // positions of the '(' still open
};

}  // namespace

Result<Document> ParseDocument(std::string_view text, const std::string& source) {
  RULELAB_ASSIGN_OR_RETURN(std::vector<Token> tokens, Tokenize(text, source));
  return Parser(std::move(tokens), source).Run();
}

Result<Document> ReadDocument(const std::string& path) {
  RULELAB_ASSIGN_OR_RETURN(std::string text, prada::ReadFile(path));
  return ParseDocument(text, path);
}

}  // namespace rulelab::ppddl
