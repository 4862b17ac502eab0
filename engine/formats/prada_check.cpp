#include "engine/formats/prada_check.h"

#include <algorithm>
#include <set>

#include "engine/logic/facts.h"

namespace rulelab::prada {

Result<CheckReport> Check(const Vocabulary& v, const ExperienceFile& file) {
  CheckReport r;
  r.states = file.states.size();
  r.transitions = file.experiences.size();
  std::set<ObjectId> objects;
  std::set<GroundAtom> actions;
  std::set<SymbolId> action_symbols;
  for (const auto& e : file.experiences) {
    actions.insert(e.action);
    action_symbols.insert(e.action.symbol);
    if (!e.changed()) ++r.unchanged;
  }
  r.actions = actions.size();
  r.action_symbols = action_symbols.size();
  std::vector<bool> listed(v.size(), false);
  for (const auto& s : file.states) {
    objects.insert(s.state.objects().begin(), s.state.objects().end());
    for (const auto& a : s.listed_derived_atoms) listed[a.symbol] = true;
    for (const auto& fv : s.listed_derived_values) listed[fv.atom.symbol] = true;
  }
  r.objects = objects.size();
  for (SymbolId s : v.derivation_order()) {
    if (listed[s]) r.checked_symbols.push_back(v.at(s).name);
  }
  for (const auto& line : file.states) {
    RULELAB_ASSIGN_OR_RETURN(Facts facts, Facts::Derive(v, line.state));
    for (SymbolId s : v.derivation_order()) {
      if (!listed[s]) continue;
      auto mismatch = [&](std::string literal, std::string problem) {
        r.mismatches.push_back({line.line, std::move(literal), std::move(problem)});
      };
      if (v.at(s).is_predicate()) {
        const std::vector<GroundAtom> derived = facts.TrueAtoms(s);
        std::vector<GroundAtom> given;
        for (const auto& a : line.listed_derived_atoms) {
          if (a.symbol == s) given.push_back(a);
        }
        given.erase(std::unique(given.begin(), given.end()), given.end());
        std::vector<GroundAtom> only_given, only_derived;
        std::set_difference(given.begin(), given.end(), derived.begin(), derived.end(), std::back_inserter(only_given));
        std::set_difference(derived.begin(), derived.end(), given.begin(), given.end(), std::back_inserter(only_derived));
        for (const auto& a : only_given) mismatch(ToString(v, a), "listed but not derived");
        for (const auto& a : only_derived) mismatch(ToString(v, a), "derived but not listed");
      } else {
        const std::vector<FunctionValue> derived = facts.Values(s);
        std::vector<FunctionValue> given;
        for (const auto& fv : line.listed_derived_values) {
          if (fv.atom.symbol == s) given.push_back(fv);
        }
        for (const auto& g : given) {
          auto it = std::find_if(derived.begin(), derived.end(), [&](const FunctionValue& d) { return d.atom == g.atom; });
          if (it == derived.end()) {
            mismatch(ToString(v, g), "listed but not derived (undefined)");
          } else if (it->value != g.value) {
            mismatch(ToString(v, g.atom), "listed " + FormatNumber(g.value) + ", derived " + FormatNumber(it->value));
          }
        }
        for (const auto& d : derived) {
          if (std::none_of(given.begin(), given.end(), [&](const FunctionValue& g) { return g.atom == d.atom; })) {
            mismatch(ToString(v, d), "derived but not listed");
          }
        }
      }
    }
  }
  return r;
}

}  // namespace rulelab::prada
