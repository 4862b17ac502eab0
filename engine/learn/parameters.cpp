#include "engine/learn/parameters.h"

namespace rulelab::learn {

const char* ReductionName(Reduction r) {
  switch (r) {
    case Reduction::kNone: return "none";
    case Reduction::kExact: return "exact";
    case Reduction::kAbstract: return "abstract";
  }
  return "none";
}

std::optional<Reduction> ParseReduction(const std::string& name) {
  if (name == "none") return Reduction::kNone;
  if (name == "exact") return Reduction::kExact;
  if (name == "abstract") return Reduction::kAbstract;
  return std::nullopt;
}

std::string SettingName(LearningMode mode, Reduction reduction) {
  std::string s = mode == LearningMode::kBatch ? "batch" : "incremental";
  if (reduction != Reduction::kNone) s += std::string("+") + ReductionName(reduction);
  return s;
}

std::optional<std::pair<LearningMode, Reduction>> ParseSetting(const std::string& name) {
  for (LearningMode m : {LearningMode::kBatch, LearningMode::kIncremental}) {
    for (Reduction r : {Reduction::kNone, Reduction::kExact, Reduction::kAbstract}) {
      if (SettingName(m, r) == name) return std::pair{m, r};
    }
  }
  return std::nullopt;
}

std::vector<std::string> AllSettingNames() {
  return {"batch", "incremental", "batch+exact", "batch+abstract", "incremental+exact", "incremental+abstract"};
}

const char* RuleLanguageName(RuleLanguage language) {
  return language == RuleLanguage::kPrada ? "prada" : "extended";
}

std::optional<RuleLanguage> ParseRuleLanguage(const std::string& name) {
  if (name == "extended") return RuleLanguage::kExtended;
  if (name == "prada") return RuleLanguage::kPrada;
  return std::nullopt;
}

}  // namespace rulelab::learn
