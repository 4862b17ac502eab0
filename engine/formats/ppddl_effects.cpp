// The import's second half (ppddl_model.h): an action schema's precondition and effect
// multiplied out into NID rules. See docs/ppddl.md, "Multiplying out an effect".
#include "engine/formats/ppddl_effects.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <set>

namespace rulelab::ppddl {

namespace {

// ---- Effects as a tree of literals, conjunctions, conditions and probabilistic choices ------

struct ENode {
  enum Kind { kLit, kAnd, kWhen, kProb } kind = kAnd;
  Lit lit;               // kLit (positive: an add)
  int leaf = -1;         // kLit: its index among the leaves
  int cond = -1;         // kWhen: the condition's index
  bool polarity = true;  // kWhen: applies when the condition has this value
  std::vector<ENode> children;
  std::vector<double> probs;  // kProb
};

// An outcome as the set of leaves it applies (sorted), with its probability.
using LeafDist = std::map<std::vector<int>, double>;

// A condition combination's result: the outcomes, canonical (sorted, merged).
using Dist = std::vector<Outcome>;

bool Unifiable(const Lit& a, const Lit& b) {
  for (size_t i = 0; i < a.args.size(); ++i) {
    if (!a.args[i].variable && !b.args[i].variable && a.args[i].object != b.args[i].object) return false;
  }
  return true;
}

}  // namespace

Literal ToLiteral(const Lit& l) {
  Literal out;
  out.symbol = l.symbol;
  out.arity = static_cast<uint8_t>(l.args.size());
  for (size_t i = 0; i < l.args.size(); ++i) {
    out.args[i] = l.args[i].variable ? rulelab::Term::Var(l.args[i].var) : rulelab::Term::Object(l.args[i].object);
  }
  out.relation = l.positive ? Relation::kTrue : Relation::kFalse;
  return out;
}

namespace {

class ActionRules {
 public:
  ActionRules(const Action& action, SymbolId symbol, FormulaTranslator& tr, const Signature& sig,
              const std::map<std::string, ObjectId>& ids, const ImportLimits& limits, std::string source)
      : action_(action), symbol_(symbol), tr_(tr), sig_(sig), ids_(ids), limits_(limits), source_(std::move(source)) {}

  Result<std::vector<Rule>> Run() {
    Env env;
    for (size_t i = 0; i < action_.parameters.size(); ++i) {
      Arg a;
      a.variable = true;
      a.var = static_cast<int>(i);
      env.emplace_back(Lower(action_.parameters[i].name), a);
    }
    // Parameters are variables 0..k-1; the translator numbers quantified variables after them.
    tr_.ReserveVariables(static_cast<int>(action_.parameters.size()));
    Conj pre;
    for (size_t i = 0; i < action_.parameters.size(); ++i) {
      RULELAB_ASSIGN_OR_RETURN(Conj t, tr_.TypeOf(env[i].second, action_.parameters[i].type, action_.parameters[i].pos));
      for (const Lit& l : t.lits) pre.lits.push_back(l);
    }
    if (action_.precondition) {
      RULELAB_ASSIGN_OR_RETURN(Conj p, tr_.Translate(*action_.precondition, env));
      if (p.falsum) return std::vector<Rule>{};
      for (const Lit& l : p.lits) {
        if (std::find(pre.lits.begin(), pre.lits.end(), l.Negated()) != pre.lits.end()) return std::vector<Rule>{};
        if (std::find(pre.lits.begin(), pre.lits.end(), l) == pre.lits.end()) pre.lits.push_back(l);
      }
    }
    pre_ = pre.lits;
    if (!action_.effect) return std::vector<Rule>{};
    RULELAB_ASSIGN_OR_RETURN(root_, Build(*action_.effect, env));
    int leaves = 0;
    Number(root_, leaves);
    RULELAB_RETURN_IF_ERROR(Collisions());
    assignment_.assign(conditions_.size(), -1);
    for (size_t i = 0; i < conditions_.size(); ++i) {
      for (const Lit& l : pre_) {
        if (l.symbol == conditions_[i].symbol && l.args == conditions_[i].args) assignment_[i] = l.positive ? 1 : 0;
      }
    }
    RULELAB_ASSIGN_OR_RETURN(int tree, Expand(0));
    std::vector<Rule> rules;
    std::vector<Lit> path;
    RULELAB_RETURN_IF_ERROR(Emit(tree, path, rules));
    return rules;
  }

 private:
  struct TreeNode {
    int cond = -1;  // -1: a leaf with `dist`
    int t = -1, f = -1;
    Dist dist;
  };

  Error TooLarge(const std::string& what) const {
    return Error::Unsupported(Where(source_, action_.pos) + ": action '" + action_.name + "': " + what);
  }

  int Condition(const Lit& l, bool& polarity) {
    polarity = l.positive;
    Lit key = l;
    key.positive = true;
    for (size_t i = 0; i < conditions_.size(); ++i) {
      if (conditions_[i] == key) return static_cast<int>(i);
    }
    conditions_.push_back(key);
    return static_cast<int>(conditions_.size()) - 1;
  }

  Result<ENode> Build(const Effect& e, Env& env) {
    if (++size_ > limits_.max_effect_size) {
      return TooLarge("the effect has more than " + std::to_string(limits_.max_effect_size) +
                      " parts once its forall effects are ground over the objects");
    }
    ENode n;
    switch (e.kind) {
      case EffectKind::kAdd:
      case EffectKind::kDelete: {
        std::vector<Arg> args;
        for (const Term& t : e.terms) {
          RULELAB_ASSIGN_OR_RETURN(Arg a, tr_.Resolve(t, env));
          args.push_back(a);
        }
        RULELAB_ASSIGN_OR_RETURN(Conj c, tr_.AtomConj(e.predicate, args, e.pos));
        n.kind = ENode::kLit;
        n.lit = c.lits.front();
        n.lit.positive = e.kind == EffectKind::kAdd;
        return n;
      }
      case EffectKind::kAnd:
        for (const Effect& c : e.children) {
          RULELAB_ASSIGN_OR_RETURN(ENode child, Build(c, env));
          n.children.push_back(std::move(child));
        }
        return n;
      case EffectKind::kWhen: {
        RULELAB_ASSIGN_OR_RETURN(Conj c, tr_.Translate(e.condition.front(), env));
        if (c.falsum) return n;  // never applies: the empty effect
        RULELAB_ASSIGN_OR_RETURN(ENode body, Build(e.children.front(), env));
        if (c.lits.empty()) return body;
        RULELAB_ASSIGN_OR_RETURN(Lit cond, tr_.AsLiteral(c, e.condition.front().pos));
        return When(cond, std::move(body));
      }
      case EffectKind::kForall: return Forall(e, env, 0);
      case EffectKind::kProbabilistic:
        n.kind = ENode::kProb;
        for (size_t i = 0; i < e.children.size(); ++i) {
          RULELAB_ASSIGN_OR_RETURN(ENode child, Build(e.children[i], env));
          n.children.push_back(std::move(child));
          n.probs.push_back(e.probabilities[i].value);
        }
        return n;
    }
    return n;
  }

  // (when L E): literals of E that undo L — (when (p x) (not (p x))) — are applied
  // unconditionally instead (when L is false they change nothing), so that they need no rule
  // of their own; the rest stays conditional.
  ENode When(const Lit& cond, ENode body) {
    std::vector<ENode> parts;
    if (body.kind == ENode::kAnd) {
      parts = std::move(body.children);
    } else {
      parts.push_back(std::move(body));
    }
    ENode out;  // kAnd
    ENode guarded;
    guarded.kind = ENode::kWhen;
    ENode rest;  // kAnd
    for (ENode& p : parts) {
      const bool undoes = p.kind == ENode::kLit && p.lit.symbol == cond.symbol && p.lit.args == cond.args &&
                          p.lit.positive != cond.positive;
      (undoes ? out.children : rest.children).push_back(std::move(p));
    }
    if (!rest.children.empty()) {
      guarded.cond = Condition(cond, guarded.polarity);
      guarded.children.push_back(std::move(rest));
      out.children.push_back(std::move(guarded));
    }
    return out;
  }

  // (forall (?v ...) E): E once for every object of each variable's type.
  Result<ENode> Forall(const Effect& e, Env& env, size_t k) {
    if (k == e.variables.size()) return Build(e.children.front(), env);
    ENode n;
    const TypedName& v = e.variables[k];
    const std::vector<std::string> types = Signature::Simple(v.type);
    for (const std::string& o : sig_.object_order) {
      const bool fits = types.empty() || std::any_of(types.begin(), types.end(), [&](const std::string& t) {
                          return sig_.HasType(o, t);
                        });
      if (!fits) continue;
      Arg a;
      a.object = ids_.at(o);
      env.emplace_back(Lower(v.name), a);
      auto child = Forall(e, env, k + 1);
      env.pop_back();
      if (!child.ok()) return child.error();
      n.children.push_back(std::move(child).value());
    }
    return n;
  }

  void Number(ENode& n, int& next) {
    if (n.kind == ENode::kLit) {
      n.leaf = next++;
      leaves_.push_back(&n);
      return;
    }
    for (ENode& c : n.children) Number(c, next);
  }

  // An added and a deleted literal of one predicate that may be applied together and may name
  // the same ground atom: PPDDL keeps the atom (deletes go first), so where they coincide the
  // delete is dropped. `paths` finds whether they are alternatives of one probabilistic effect.
  Status Collisions() {
    std::vector<std::vector<std::pair<const ENode*, size_t>>> paths(leaves_.size());
    std::vector<std::pair<const ENode*, size_t>> path;
    auto walk = [&](auto&& self, const ENode& n) -> void {
      if (n.kind == ENode::kLit) {
        paths[static_cast<size_t>(n.leaf)] = path;
        return;
      }
      for (size_t i = 0; i < n.children.size(); ++i) {
        path.emplace_back(&n, i);
        self(self, n.children[i]);
        path.pop_back();
      }
    };
    walk(walk, root_);
    for (const ENode* add : leaves_) {
      if (!add->lit.positive) continue;
      for (const ENode* del : leaves_) {
        if (del->lit.positive || del->lit.symbol != add->lit.symbol || !Unifiable(add->lit, del->lit)) continue;
        const auto& pa = paths[static_cast<size_t>(add->leaf)];
        const auto& pd = paths[static_cast<size_t>(del->leaf)];
        size_t i = 0;
        while (i < pa.size() && i < pd.size() && pa[i] == pd[i]) ++i;
        if (i < pa.size() && i < pd.size() && pa[i].first->kind == ENode::kProb) continue;  // never together
        Conj same;
        for (size_t a = 0; a < add->lit.args.size(); ++a) {
          RULELAB_ASSIGN_OR_RETURN(Conj eq, EqualityOf(add->lit.args[a], del->lit.args[a]));
          for (const Lit& l : eq.lits) same.lits.push_back(l);
        }
        Collision c{add->leaf, del->leaf, -1, true};
        if (!same.lits.empty()) {
          RULELAB_ASSIGN_OR_RETURN(Lit l, tr_.AsLiteral(same, action_.pos));
          c.cond = Condition(l, c.polarity);
        }
        collisions_.push_back(c);
      }
    }
    return Status::Ok();
  }

  Result<Conj> EqualityOf(const Arg& a, const Arg& b) {
    if (!(a == b) && !tr_.equality()) return Error::Internal("equality needed but not made");
    return tr_.Equality(a, b);
  }

  // The decision tree over the conditions, merging a condition's two branches when they agree.
  Result<int> Expand(size_t i) {
    if (i == conditions_.size()) {
      if (++combinations_ > limits_.max_combinations) {
        return TooLarge("more than " + std::to_string(limits_.max_combinations) +
                        " combinations of conditional effects to multiply out");
      }
      RULELAB_ASSIGN_OR_RETURN(Dist d, Leaf());
      return Intern(TreeNode{-1, -1, -1, std::move(d)});
    }
    if (assignment_[i] >= 0) return Expand(i + 1);
    assignment_[i] = 1;
    auto t = Expand(i + 1);
    if (!t.ok()) return t.error();  // before the other branch: past the limit, stop at once
    assignment_[i] = 0;
    auto f = Expand(i + 1);
    assignment_[i] = -1;
    if (!f.ok()) return f.error();
    if (t.value() == f.value()) return t.value();
    return Intern(TreeNode{static_cast<int>(i), t.value(), f.value(), {}});
  }

  // Equal subtrees get one id, so that comparing two branches is comparing two ids.
  int Intern(TreeNode n) {
    std::string key = std::to_string(n.cond) + "/" + std::to_string(n.t) + "/" + std::to_string(n.f);
    for (const Outcome& o : n.dist) {
      uint64_t bits;
      std::memcpy(&bits, &o.probability, sizeof bits);
      key += ";" + std::to_string(bits);
      for (const Literal& l : o.changes) {
        key += " " + std::to_string(l.symbol) + (l.relation == Relation::kTrue ? "+" : "-");
        for (int i = 0; i < l.arity; ++i) key += "," + std::to_string(l.args[static_cast<size_t>(i)].raw());
      }
    }
    auto [it, added] = interned_.emplace(key, static_cast<int>(tree_.size()));
    if (added) tree_.push_back(std::move(n));
    return it->second;
  }

  Result<LeafDist> Distribution(const ENode& n) {
    LeafDist out;
    switch (n.kind) {
      case ENode::kLit: out[{n.leaf}] = 1; break;
      case ENode::kWhen:
        if (assignment_[static_cast<size_t>(n.cond)] == (n.polarity ? 1 : 0)) return Distribution(n.children.front());
        out[{}] = 1;
        break;
      case ENode::kAnd:
        out[{}] = 1;
        for (const ENode& c : n.children) {
          RULELAB_ASSIGN_OR_RETURN(LeafDist d, Distribution(c));
          LeafDist product;
          for (const auto& [a, p] : out) {
            for (const auto& [b, q] : d) {
              std::vector<int> u;
              std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(u));
              product[u] += p * q;
            }
          }
          if (product.size() > limits_.max_outcomes) return TooLarge("an outcome distribution with too many outcomes");
          out = std::move(product);
        }
        break;
      case ENode::kProb: {
        double rest = 1;
        for (size_t i = 0; i < n.children.size(); ++i) {
          RULELAB_ASSIGN_OR_RETURN(LeafDist d, Distribution(n.children[i]));
          for (const auto& [a, q] : d) out[a] += n.probs[i] * q;
          rest -= n.probs[i];
        }
        // mdpsim sums rationals exactly; decimals such as 0.7 + 0.3 leave a rounding residue.
        if (rest > 1e-9) out[{}] += rest;
        if (out.size() > limits_.max_outcomes) return TooLarge("an outcome distribution with too many outcomes");
        break;
      }
    }
    return out;
  }

  // The outcomes under the current (complete) assignment of the conditions.
  Result<Dist> Leaf() {
    RULELAB_ASSIGN_OR_RETURN(LeafDist d, Distribution(root_));
    std::map<std::vector<Literal>, double> merged;
    for (const auto& [set, p] : d) {
      if (p <= 0) continue;
      std::vector<int> kept = set;
      for (const Collision& c : collisions_) {
        const bool both = std::binary_search(set.begin(), set.end(), c.add) && std::binary_search(set.begin(), set.end(), c.del);
        const bool same = c.cond < 0 || assignment_[static_cast<size_t>(c.cond)] == (c.polarity ? 1 : 0);
        if (both && same) kept.erase(std::remove(kept.begin(), kept.end(), c.del), kept.end());
      }
      std::vector<Literal> changes;
      for (int leaf : kept) changes.push_back(ToLiteral(leaves_[static_cast<size_t>(leaf)]->lit));
      CanonicalizeLiterals(changes);
      merged[changes] += p;
    }
    Dist out;
    for (auto& [changes, p] : merged) out.push_back(Outcome{changes, p});
    return out;
  }

  Status Emit(int node, std::vector<Lit>& path, std::vector<Rule>& rules) {
    const TreeNode& n = tree_[static_cast<size_t>(node)];
    if (n.cond >= 0) {
      for (int value : {1, 0}) {
        Lit l = conditions_[static_cast<size_t>(n.cond)];
        l.positive = value == 1;
        path.push_back(l);
        RULELAB_RETURN_IF_ERROR(Emit(value == 1 ? n.t : n.f, path, rules));
        path.pop_back();
      }
      return Status::Ok();
    }
    // Nothing happens: the default rule says the same.
    if (n.dist.empty() || (n.dist.size() == 1 && n.dist.front().changes.empty())) return Status::Ok();
    Rule r;
    r.action.symbol = symbol_;
    r.action.arity = static_cast<uint8_t>(action_.parameters.size());
    for (size_t i = 0; i < action_.parameters.size(); ++i) r.action.args[i] = rulelab::Term::Var(static_cast<int>(i));
    for (const Lit& l : pre_) r.context.push_back(ToLiteral(l));
    for (const Lit& l : path) r.context.push_back(ToLiteral(l));
    // A change the context already makes true (p(X) under context p(X)) does nothing: drop it,
    // and add up the outcomes that become equal.
    std::map<std::vector<Literal>, double> merged;
    for (const Outcome& o : n.dist) {
      std::vector<Literal> changes;
      for (const Literal& c : o.changes) {
        if (std::find(r.context.begin(), r.context.end(), c) == r.context.end()) changes.push_back(c);
      }
      merged[changes] += o.probability;
    }
    if (merged.size() == 1 && merged.begin()->first.empty()) return Status::Ok();
    for (auto& [changes, p] : merged) r.outcomes.push_back(Outcome{changes, p});
    r.noise_probability = 0;
    Canonicalize(r);
    rules.push_back(std::move(r));
    return Status::Ok();
  }

  struct Collision {
    int add = -1, del = -1;
    int cond = -1;  // -1: the two always name the same atom
    bool polarity = true;
  };

  const Action& action_;
  SymbolId symbol_;
  FormulaTranslator& tr_;
  const Signature& sig_;
  const std::map<std::string, ObjectId>& ids_;
  const ImportLimits& limits_;
  std::string source_;
  std::vector<Lit> pre_;
  ENode root_;
  std::vector<const ENode*> leaves_;
  std::vector<Lit> conditions_;  // positive
  std::vector<Collision> collisions_;
  std::vector<int8_t> assignment_;
  std::vector<TreeNode> tree_;
  std::map<std::string, int> interned_;
  size_t size_ = 0, combinations_ = 0;
};

}  // namespace

Result<std::vector<Rule>> ActionToRules(const Action& action, SymbolId symbol, FormulaTranslator& translator,
                                        const Signature& signature, const std::map<std::string, ObjectId>& object_ids,
                                        const ImportLimits& limits, const std::string& source) {
  ActionRules expand(action, symbol, translator, signature, object_ids, limits, source);
  return expand.Run();
}

}  // namespace rulelab::ppddl
