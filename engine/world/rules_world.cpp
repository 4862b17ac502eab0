#include "engine/world/rules_world.h"

#include <algorithm>

#include "engine/core/tuples.h"
#include "engine/formats/prada_experiences.h"
#include "engine/formats/prada_rules.h"
#include "engine/formats/prada_symbols.h"
#include "engine/formats/prada_text.h"
#include "engine/logic/coverage.h"
#include "engine/logic/facts.h"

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

const char* NoiseModelName(NoiseModel m) { return m == NoiseModel::kFlipLiteral ? "flip" : "none"; }

std::optional<NoiseModel> ParseNoiseModel(const std::string& name) {
  if (name == "flip") return NoiseModel::kFlipLiteral;
  if (name == "none") return NoiseModel::kNoChange;
  return std::nullopt;
}

namespace {

// The three texts with the names their error locations use.
Result<RulesWorldDescription> ParseTexts(const std::string& symbols, const std::string& symbols_name,
                                         const std::string& rules, const std::string& rules_name,
                                         const std::string& state, const std::string& state_name) {
  RulesWorldDescription d;
  RULELAB_ASSIGN_OR_RETURN(Vocabulary v, prada::ParseSymbols(symbols, symbols_name));
  d.vocabulary = std::make_shared<const Vocabulary>(std::move(v));
  RULELAB_ASSIGN_OR_RETURN(d.rules, prada::ParseRules(*d.vocabulary, rules, rules_name));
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
                                              const std::string& state, const std::string& source) {
  return ParseTexts(symbols, source + ".symbols", rules, source + ".rules", state, source + ".state");
}

Result<RulesWorldDescription> LoadRulesWorld(const std::string& symbols, const std::string& rules,
                                             const std::string& state) {
  RULELAB_ASSIGN_OR_RETURN(std::string symbols_text, prada::ReadFile(symbols));
  RULELAB_ASSIGN_OR_RETURN(std::string rules_text, prada::ReadFile(rules));
  RULELAB_ASSIGN_OR_RETURN(std::string state_text, prada::ReadFile(state));
  return ParseTexts(symbols_text, symbols, rules_text, rules, state_text, state);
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

State RulesWorld::Noise(const State& s, const GroundAtom& action, Rng& rng) const {
  if (description_.noise == NoiseModel::kNoChange) return s;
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
  if (atoms.empty()) return s;
  const GroundAtom& flip = atoms[rng.Below(atoms.size())];
  State next = s;
  next.SetAtom(flip, !s.Holds(flip));
  return next;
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
