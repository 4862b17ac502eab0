#include "api/learner_json.h"

#include <cmath>

#include "api/json_check.h"

namespace rulelab::api {

namespace {

using namespace check;

Result<double> Positive(const Json& j, const std::string& path, bool allow_zero) {
  if (!j.is_number()) return Bad(path, "expected a number");
  const double x = j.get<double>();
  if (!std::isfinite(x) || x < 0 || (!allow_zero && x == 0)) {
    return Bad(path, allow_zero ? "must be a non-negative number" : "must be a positive number");
  }
  return x;
}

}  // namespace

Json ToJson(const learn::LearnerParameters& p) {
  return {{"mode", p.mode == learn::LearningMode::kBatch ? "batch" : "incremental"},
          {"reduction", learn::ReductionName(p.reduction)},
          {"weighted", p.weighted},
          {"alpha", p.score.alpha},
          {"p_min", p.score.p_min},
          {"p_min_default", p.score.p_min_default},
          {"max_steps", p.search.max_steps},
          {"seed", p.seed}};
}

Result<learn::LearnerParameters> LearnerParametersFromJson(const Json& j, const std::string& path,
                                                           const learn::LearnerParameters& defaults) {
  if (!j.is_object()) return Bad(path, "expected an object");
  learn::LearnerParameters p = defaults;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    const std::string mp = Member(path, k);
    const Json& x = it.value();
    if (k == "mode") {
      if (!x.is_string() || (x != "batch" && x != "incremental")) return Bad(mp, "must be \"batch\" or \"incremental\"");
      p.mode = x == "batch" ? learn::LearningMode::kBatch : learn::LearningMode::kIncremental;
    } else if (k == "reduction") {
      const auto r = x.is_string() ? learn::ParseReduction(x.get<std::string>()) : std::nullopt;
      if (!r) return Bad(mp, "must be \"none\", \"exact\" or \"abstract\"");
      p.reduction = *r;
    } else if (k == "weighted") {
      RULELAB_ASSIGN_OR_RETURN(p.weighted, GetBool(x, mp));
    } else if (k == "alpha") {
      RULELAB_ASSIGN_OR_RETURN(p.score.alpha, Positive(x, mp, true));
    } else if (k == "p_min") {
      RULELAB_ASSIGN_OR_RETURN(p.score.p_min, Positive(x, mp, false));
      if (p.score.p_min >= 1) return Bad(mp, "must be below 1");
    } else if (k == "p_min_default") {
      RULELAB_ASSIGN_OR_RETURN(p.score.p_min_default, Positive(x, mp, false));
      if (p.score.p_min_default >= 0.01) return Bad(mp, "must be below 0.01 (the no-change likelihood is 100 times it)");
    } else if (k == "max_steps") {
      RULELAB_ASSIGN_OR_RETURN(uint64_t steps, GetUnsigned(x, mp, 1000000));
      if (steps == 0) return Bad(mp, "must be at least 1");
      p.search.max_steps = static_cast<int>(steps);
    } else if (k == "seed") {
      RULELAB_ASSIGN_OR_RETURN(p.seed, GetUnsigned(x, mp, UINT64_MAX));
    } else {
      return Bad(mp, "unknown member '" + k + "'");
    }
  }
  return p;
}

Json SaveLearner(const Vocabulary& v, const learn::LearnerState& s) {
  Json rules = Json::array();
  for (const Rule& r : s.rules) rules.push_back(ToJson(v, r));
  return {{"format", "rulelab-learner"},
          {"version", kLearnerFormatVersion},
          {"symbols", ToJson(v)["symbols"]},
          {"parameters", ToJson(s.parameters)},
          {"experiences", ToJson(v, s.experiences)},
          {"experiences_seen", s.experiences_seen},
          {"updates", s.updates},
          {"searches", s.searches},
          {"last_restart_size", s.last_restart_size},
          {"rules", rules},
          {"rng", {s.rng[0], s.rng[1], s.rng[2], s.rng[3]}}};
}

Result<SavedLearner> LoadSavedLearner(const Json& j) {
  static constexpr std::initializer_list<const char*> kMembers = {
      "format",   "version", "symbols", "parameters", "experiences", "experiences_seen", "updates",
      "searches", "last_restart_size", "rules", "rng"};
  RULELAB_RETURN_IF_ERROR(CheckObject(j, "", kMembers, kMembers));
  if (j["format"] != "rulelab-learner") return Bad("format", "not a saved rulelab learner");
  if (j["version"] != kLearnerFormatVersion) {
    return Bad("version", "version " + j["version"].dump() + " is not supported (this rulelab reads version " +
                              std::to_string(kLearnerFormatVersion) + ")");
  }
  SavedLearner out;
  RULELAB_ASSIGN_OR_RETURN(Vocabulary v, VocabularyFromJson(j["symbols"], "symbols"));
  out.vocabulary = std::make_unique<Vocabulary>(std::move(v));
  learn::LearnerState& s = out.state;
  RULELAB_ASSIGN_OR_RETURN(s.parameters, LearnerParametersFromJson(j["parameters"], "parameters"));
  RULELAB_ASSIGN_OR_RETURN(s.experiences, ExperiencesFromJson(*out.vocabulary, j["experiences"], "experiences"));
  RULELAB_ASSIGN_OR_RETURN(s.experiences_seen, GetUnsigned(j["experiences_seen"], "experiences_seen", UINT64_MAX));
  RULELAB_ASSIGN_OR_RETURN(s.updates, GetUnsigned(j["updates"], "updates", UINT64_MAX));
  RULELAB_ASSIGN_OR_RETURN(s.searches, GetUnsigned(j["searches"], "searches", UINT64_MAX));
  RULELAB_ASSIGN_OR_RETURN(s.last_restart_size, GetUnsigned(j["last_restart_size"], "last_restart_size", UINT64_MAX));
  const Json& rules = j["rules"];
  if (!rules.is_array()) return Bad("rules", "expected an array");
  for (size_t i = 0; i < rules.size(); ++i) {
    RULELAB_ASSIGN_OR_RETURN(Rule r, RuleFromJson(*out.vocabulary, rules[i], "rules[" + std::to_string(i) + "]"));
    s.rules.push_back(std::move(r));
  }
  const Json& rng = j["rng"];
  if (!rng.is_array() || rng.size() != 4) return Bad("rng", "expected four unsigned 64-bit integers");
  for (size_t i = 0; i < 4; ++i) {
    RULELAB_ASSIGN_OR_RETURN(s.rng[i], GetUnsigned(rng[i], "rng[" + std::to_string(i) + "]", UINT64_MAX));
  }
  return out;
}

std::string SavedLearnerText(const Vocabulary& v, const learn::LearnerState& state) {
  return SaveLearner(v, state).dump();
}

Result<SavedLearner> LoadSavedLearnerText(std::string_view text) {
  return LoadSavedLearner(check::ParseStored(text));
}

}  // namespace rulelab::api
