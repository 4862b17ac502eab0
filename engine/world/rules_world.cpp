#include "engine/world/rules_world.h"

#include <algorithm>
#include <fstream>

#include "engine/core/tuples.h"
#include "engine/formats/prada_experiences.h"
#include "engine/formats/prada_rules.h"
#include "engine/formats/prada_symbols.h"
#include "engine/formats/prada_text.h"
#include "engine/logic/coverage.h"
#include "engine/logic/facts.h"
#include "engine/logic/prediction.h"

namespace rulelab {

namespace {

// Appends symbol s over every tuple of `objects`.
void AppendAtoms(SymbolId s, int arity, const std::vector<ObjectId>& objects, std::vector<GroundAtom>& out) {
  ForEachTuple(static_cast<int>(objects.size()), arity, [&](const int* idx) {
    GroundAtom g;
    g.symbol = s;
    g.arity = static_cast<uint8_t>(arity);
    for (int i = 0; i < arity; ++i) g.args[static_cast<size_t>(i)] = objects[static_cast<size_t>(idx[i])];
    out.push_back(g);
  });
}

}  // namespace

GroundAtom World::RandomAction(Rng& rng) const {
  const std::vector<GroundAtom> actions = Actions();
  if (actions.empty()) return GroundAtom();
  return actions[rng.Below(actions.size())];
}

const char* NoiseModelName(NoiseModel m) {
  switch (m) {
    case NoiseModel::kFlipLiteral: return "flip";
    case NoiseModel::kNoChange: return "none";
    case NoiseModel::kDeclared: return "world";
  }
  return "flip";
}

std::optional<NoiseModel> ParseNoiseModel(const std::string& name) {
  if (name == "flip") return NoiseModel::kFlipLiteral;
  if (name == "none") return NoiseModel::kNoChange;
  if (name == "world") return NoiseModel::kDeclared;
  return std::nullopt;
}

std::string NoiseRulesPath(const std::string& rules) {
  const size_t slash = rules.find_last_of('/');
  return (slash == std::string::npos ? std::string() : rules.substr(0, slash + 1)) + "noise.dat";
}

namespace {

// The texts with the names their error locations use.
Result<RulesWorldDescription> ParseTexts(const std::string& symbols, const std::string& symbols_name,
                                         const std::string& rules, const std::string& rules_name,
                                         const std::string& state, const std::string& state_name,
                                         const std::string& noise, const std::string& noise_name) {
  RulesWorldDescription d;
  RULELAB_ASSIGN_OR_RETURN(Vocabulary v, prada::ParseSymbols(symbols, symbols_name));
  d.vocabulary = std::make_shared<const Vocabulary>(std::move(v));
  RULELAB_ASSIGN_OR_RETURN(d.rules, prada::ParseRules(*d.vocabulary, rules, rules_name));
  if (!noise.empty()) {
    RULELAB_ASSIGN_OR_RETURN(d.noise_rules, prada::ParseRules(*d.vocabulary, noise, noise_name));
    d.noise = NoiseModel::kDeclared;
  }
  const auto lines = prada::SplitLines(state);
  for (size_t i = 0; i < lines.size(); ++i) {
    const size_t first = lines[i].find_first_not_of(" \t");
    if (first == std::string_view::npos || lines[i][first] == '#') continue;
    RULELAB_ASSIGN_OR_RETURN(prada::StateLine line,
                             prada::ParseStateLine(*d.vocabulary, lines[i], prada::Where(state_name, i)));
    d.initial = std::move(line.state);
    return d;
  }
  return Error::Parse(state_name + ": no state line");
}

}  // namespace

Result<RulesWorldDescription> ParseRulesWorld(const std::string& symbols, const std::string& rules,
                                              const std::string& state, const std::string& source,
                                              const std::string& noise_rules) {
  return ParseTexts(symbols, source + ".symbols", rules, source + ".rules", state, source + ".state", noise_rules,
                    source + ".noise");
}

Result<RulesWorldDescription> LoadRulesWorld(const std::string& symbols, const std::string& rules,
                                             const std::string& state) {
  RULELAB_ASSIGN_OR_RETURN(std::string symbols_text, prada::ReadFile(symbols));
  RULELAB_ASSIGN_OR_RETURN(std::string rules_text, prada::ReadFile(rules));
  RULELAB_ASSIGN_OR_RETURN(std::string state_text, prada::ReadFile(state));
  const std::string noise = NoiseRulesPath(rules);
  std::string noise_text;
  if (std::ifstream(noise).good()) {
    RULELAB_ASSIGN_OR_RETURN(noise_text, prada::ReadFile(noise));
  }
  return ParseTexts(symbols_text, symbols, rules_text, rules, state_text, state, noise_text, noise);
}

RulesWorld::RulesWorld(RulesWorldDescription description)
    : description_(std::move(description)), state_(description_.initial) {
  const Vocabulary& v = vocabulary();
  std::vector<bool> changed(v.size(), false);
  for (const Rule& r : description_.rules.rules) {
    for (const Outcome& o : r.outcomes) {
      for (const Literal& l : o.changes) changed[l.symbol] = true;
    }
  }
  for (SymbolId p : v.PrimitiveSymbols()) {
    if (v.at(p).is_predicate() && changed[p]) fluents_.push_back(p);
  }
  if (fluents_.empty()) {
    for (SymbolId p : v.PrimitiveSymbols()) {
      if (v.at(p).is_predicate()) fluents_.push_back(p);
    }
  }
}

std::vector<GroundAtom> RulesWorld::Actions() const {
  std::vector<GroundAtom> out;
  const Vocabulary& v = vocabulary();
  const auto& objects = state_.objects();
  for (SymbolId a : v.ActionSymbols()) AppendAtoms(a, v.at(a).arity, objects, out);
  return out;
}

GroundAtom RulesWorld::RandomAction(Rng& rng) const {
  const auto symbols = vocabulary().ActionSymbols();
  GroundAtom g;
  if (symbols.empty()) return g;
  g.symbol = symbols[rng.Below(symbols.size())];
  g.arity = static_cast<uint8_t>(vocabulary().at(g.symbol).arity);
  const auto& objects = state_.objects();
  for (int i = 0; i < g.arity; ++i) {
    g.args[static_cast<size_t>(i)] = objects.empty() ? 0 : objects[rng.Below(objects.size())];
  }
  return g;
}

std::vector<std::pair<State, double>> RulesWorld::DeclaredNoise(const State& s, const GroundAtom& action) const {
  const Vocabulary& v = vocabulary();
  std::vector<std::pair<State, double>> out;
  auto facts = Facts::Derive(v, s);
  if (!facts.ok()) return {{s, 1.0}};
  const Facts& f = facts.value();
  // Every (noise rule, binding) whose context holds; references are not required unique.
  struct Possibility {
    size_t rule;
    Binding binding;
  };
  std::vector<Possibility> possible;
  int action_local[kMaxArity];
  for (int i = 0; i < action.arity; ++i) action_local[i] = f.IndexOf(action.args[static_cast<size_t>(i)]);
  auto is_action_object = [&](int o) {
    for (int i = 0; i < action.arity; ++i) {
      if (action_local[i] == o) return true;
    }
    return false;
  };
  for (size_t r = 0; r < description_.noise_rules.rules.size(); ++r) {
    const Rule& rule = description_.noise_rules.rules[r];
    if (rule.action.symbol != action.symbol || rule.action.arity != action.arity) continue;
    Binding b;
    bool unifies = true;
    for (int i = 0; i < action.arity && unifies; ++i) {
      const Term t = rule.action.args[static_cast<size_t>(i)];
      if (!t.is_var()) {
        unifies = t.object() == action.args[static_cast<size_t>(i)];
        continue;
      }
      int16_t& slot = b.object[static_cast<size_t>(t.var())];
      if (slot >= 0 && slot != action_local[i]) unifies = false;
      slot = static_cast<int16_t>(action_local[i]);
    }
    if (!unifies) continue;
    const std::vector<int> refs = rule.DeicticReferences();
    if (!refs.empty() && f.num_objects() == 0) continue;
    // Enumerate the references' objects like an odometer; check the context on each binding.
    std::vector<int> choice(refs.size(), 0);
    const int n = f.num_objects();
    while (true) {
      bool valid = true;
      for (size_t k = 0; k < refs.size(); ++k) {
        if (is_action_object(choice[k])) valid = false;
        b.object[static_cast<size_t>(refs[k])] = static_cast<int16_t>(choice[k]);
      }
      if (valid) {
        int idx[kMaxArity];
        for (const Literal& l : rule.context) {
          const bool holds = l.is_function_literal()
                                 ? ComparisonHolds(f, l, b)
                                 : (ResolveArgs(f, l, b, idx) && f.Holds(l.symbol, idx)) == (l.relation == Relation::kTrue);
          if (!holds) {
            valid = false;
            break;
          }
        }
      }
      if (valid) possible.push_back({r, b});
      size_t k = 0;
      while (k < refs.size() && ++choice[k] == n) choice[k++] = 0;
      if (k == refs.size()) break;
    }
  }
  if (possible.empty()) return {{s, 1.0}};
  // Each possibility has weight 1 / |possibilities|, shared among its outcomes by probability.
  const double each = 1.0 / static_cast<double>(possible.size());
  for (const Possibility& p : possible) {
    const Rule& rule = description_.noise_rules.rules[p.rule];
    double total = 0;
    for (const Outcome& o : rule.outcomes) total += o.probability;
    for (const Outcome& o : rule.outcomes) {
      if (o.probability > 0 && total > 0) out.emplace_back(ApplyOutcome(s, f, o, p.binding), each * o.probability / total);
    }
  }
  if (out.empty()) out.emplace_back(s, 1.0);
  return out;
}

std::vector<GroundAtom> RulesWorld::FlipAtoms(const State& s, const GroundAtom& action) const {
  std::vector<ObjectId> involved(action.args.begin(), action.args.begin() + action.arity);
  std::vector<GroundAtom> atoms;
  const std::vector<ObjectId>& objects = s.objects();
  for (SymbolId p : fluents_) {
    const int arity = vocabulary().at(p).arity;
    std::vector<GroundAtom> all;
    AppendAtoms(p, arity, objects, all);
    for (const GroundAtom& g : all) {
      bool repeats = false, involves = involved.empty();
      for (int i = 0; i < arity; ++i) {
        for (int j = 0; j < i; ++j) repeats = repeats || g.args[static_cast<size_t>(i)] == g.args[static_cast<size_t>(j)];
        involves = involves || std::find(involved.begin(), involved.end(), g.args[static_cast<size_t>(i)]) != involved.end();
      }
      if (!repeats && involves) atoms.push_back(g);
    }
  }
  return atoms;
}

std::vector<std::pair<State, double>> RulesWorld::NoiseDistribution(const State& s, const GroundAtom& action) const {
  if (description_.noise == NoiseModel::kNoChange) return {{s, 1.0}};
  if (description_.noise == NoiseModel::kDeclared) return DeclaredNoise(s, action);
  const std::vector<GroundAtom> atoms = FlipAtoms(s, action);
  if (atoms.empty()) return {{s, 1.0}};
  std::vector<std::pair<State, double>> out;
  for (const GroundAtom& flip : atoms) {
    State next = s;
    next.SetAtom(flip, !s.Holds(flip));
    out.emplace_back(std::move(next), 1.0 / static_cast<double>(atoms.size()));
  }
  return out;
}

State RulesWorld::Noise(const State& s, const GroundAtom& action, Rng& rng) const {
  if (description_.noise == NoiseModel::kNoChange) return s;
  if (description_.noise == NoiseModel::kDeclared) {
    std::vector<std::pair<State, double>> possible = DeclaredNoise(s, action);
    double u = rng.Uniform(), acc = 0;
    for (auto& [next, q] : possible) {
      acc += q;
      if (u < acc) return std::move(next);
    }
    return std::move(possible.back().first);
  }
  const std::vector<GroundAtom> atoms = FlipAtoms(s, action);
  if (atoms.empty()) return s;
  const GroundAtom& flip = atoms[rng.Below(atoms.size())];
  State next = s;
  next.SetAtom(flip, !s.Holds(flip));
  return next;
}

Result<Prediction> RulesWorld::Distribution(const State& pre, const GroundAtom& action) const {
  const Vocabulary& v = vocabulary();
  if (action.symbol >= v.size() || !v.at(action.symbol).is_action() || action.arity != v.at(action.symbol).arity) {
    return Error::Semantic("not an action of this world");
  }
  State s = pre;
  for (int i = 0; i < action.arity; ++i) s.AddObject(action.args[static_cast<size_t>(i)]);
  RULELAB_ASSIGN_OR_RETURN(Facts facts, Facts::Derive(v, s));
  Prediction p = Predict(description_.rules, s, facts, action);
  // Spread the noise outcome's probability over the states the noise model makes.
  const double noise = p.noise;
  p.noise = 0;
  if (noise > 0) {
    for (auto& [next, q] : NoiseDistribution(s, action)) {
      bool merged = false;
      for (auto& [t, r] : p.successors) {
        if (t == next) {
          r += noise * q;
          merged = true;
          break;
        }
      }
      if (!merged) p.successors.emplace_back(std::move(next), noise * q);
    }
  }
  return p;
}

Result<Experience> RulesWorld::Step(const GroundAtom& action, Rng& rng) {
  const Vocabulary& v = vocabulary();
  if (action.symbol >= v.size() || !v.at(action.symbol).is_action() || action.arity != v.at(action.symbol).arity) {
    return Error::Semantic("not an action of this world");
  }
  for (int i = 0; i < action.arity; ++i) {
    if (!state_.HasObject(action.args[static_cast<size_t>(i)])) {
      return Error::Semantic("object " + std::to_string(action.args[static_cast<size_t>(i)]) + " does not exist",
                             "action");
    }
  }
  RULELAB_ASSIGN_OR_RETURN(Facts facts, Facts::Derive(v, state_));
  const RuleSet& rules = description_.rules;
  int covering = 0;
  size_t rule_index = 0;
  Binding binding;
  for (size_t r = 0; r < rules.rules.size(); ++r) {
    Binding b;
    if (ContextMatcher(rules.rules[r]).Covers(facts, action, &b) && covering++ == 0) {
      rule_index = r;
      binding = b;
    }
  }
  Experience e;
  e.pre = state_;
  e.action = action;
  const double u = rng.Uniform();
  if (covering != 1) {
    e.post = u < rules.default_noise_probability ? Noise(state_, action, rng) : state_;
  } else {
    const Rule& rule = rules.rules[rule_index];
    double acc = 0;
    bool drawn = false;
    for (const Outcome& o : rule.outcomes) {
      acc += o.probability;
      if (u < acc) {
        e.post = ApplyOutcome(state_, facts, o, binding);
        drawn = true;
        break;
      }
    }
    if (!drawn) e.post = Noise(state_, action, rng);
  }
  e.UnifyObjects();
  state_ = e.post;
  return e;
}

}  // namespace rulelab
