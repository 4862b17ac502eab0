#include "engine/learn/rule_language.h"

namespace rulelab::learn {

namespace {
// libPRADA's reader maps exactly these six letters to variables (variable__char2digit).
constexpr int kPradaVariables = 6;
}  // namespace

int MaxVariables(RuleLanguage language) {
  return language == RuleLanguage::kPrada ? kPradaVariables : kMaxVariables;
}

bool InLanguage(const Rule& rule, RuleLanguage language) {
  if (language == RuleLanguage::kExtended) return true;
  int highest = -1;  // variables are not renumbered here: the highest one must have a name
  auto visit = [&](const Literal& l) {
    for (int i = 0; i < l.arity; ++i) {
      if (l.args[static_cast<size_t>(i)].is_var()) highest = std::max(highest, l.args[static_cast<size_t>(i)].var());
    }
  };
  visit(rule.action);
  for (const Literal& l : rule.context) visit(l);
  return highest < kPradaVariables && rule.NegatedOnlyReferences().empty();
}

}  // namespace rulelab::learn
