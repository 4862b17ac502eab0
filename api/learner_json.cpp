#include "api/learner_json.h"

#include <cmath>
#include <set>

namespace rulelab::api {

namespace {

Error Bad(const std::string& path, const std::string& what) {
  return Error::InvalidArgument((path.empty() ? std::string("body") : path) + ": " + what, path);
}
std::string Member(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

Result<double> Positive(const Json& j, const std::string& path, bool allow_zero) {
  if (!j.is_number()) return Bad(path, "expected a number");
  const double x = j.get<double>();
  if (!std::isfinite(x) || x < 0 || (!allow_zero && x == 0)) {
    return Bad(path, allow_zero ? "must be a non-negative number" : "must be a positive number");
  }
  return x;
}

Result<uint64_t> Unsigned(const Json& j, const std::string& path, uint64_t max) {
  if (!j.is_number_integer() || (j.is_number_integer() && !j.is_number_unsigned() && j.get<long long>() < 0)) {
    return Bad(path, "expected a non-negative integer");
  }
  const uint64_t x = j.get<uint64_t>();
  if (x > max) return Bad(path, "must be at most " + std::to_string(max));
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
      if (!x.is_boolean()) return Bad(mp, "expected true or false");
      p.weighted = x.get<bool>();
    } else if (k == "alpha") {
      RULELAB_ASSIGN_OR_RETURN(p.score.alpha, Positive(x, mp, true));
    } else if (k == "p_min") {
      RULELAB_ASSIGN_OR_RETURN(p.score.p_min, Positive(x, mp, false));
      if (p.score.p_min >= 1) return Bad(mp, "must be below 1");
    } else if (k == "p_min_default") {
      RULELAB_ASSIGN_OR_RETURN(p.score.p_min_default, Positive(x, mp, false));
      if (p.score.p_min_default >= 0.01) return Bad(mp, "must be below 0.01 (the no-change likelihood is 100 times it)");
    } else if (k == "max_steps") {
      RULELAB_ASSIGN_OR_RETURN(uint64_t steps, Unsigned(x, mp, 1000000));
      if (steps == 0) return Bad(mp, "must be at least 1");
      p.search.max_steps = static_cast<int>(steps);
    } else if (k == "seed") {
      RULELAB_ASSIGN_OR_RETURN(p.seed, Unsigned(x, mp, UINT64_MAX));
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
  if (!j.is_object()) return Bad("", "expected an object");
  for (const char* k : {"format", "version", "symbols", "parameters", "experiences", "experiences_seen", "updates",
                        "searches", "last_restart_size", "rules", "rng"}) {
    if (!j.contains(k)) return Bad(k, "missing");
  }
  for (auto it = j.begin(); it != j.end(); ++it) {
    static const std::set<std::string> kKnown = {"format",     "version", "symbols",           "parameters",
                                                 "experiences", "experiences_seen", "updates", "searches",
                                                 "last_restart_size", "rules", "rng"};
    if (!kKnown.count(it.key())) return Bad(it.key(), "unknown member '" + it.key() + "'");
  }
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
  RULELAB_ASSIGN_OR_RETURN(s.experiences_seen, Unsigned(j["experiences_seen"], "experiences_seen", UINT64_MAX));
  RULELAB_ASSIGN_OR_RETURN(s.updates, Unsigned(j["updates"], "updates", UINT64_MAX));
  RULELAB_ASSIGN_OR_RETURN(s.searches, Unsigned(j["searches"], "searches", UINT64_MAX));
  RULELAB_ASSIGN_OR_RETURN(s.last_restart_size, Unsigned(j["last_restart_size"], "last_restart_size", UINT64_MAX));
  const Json& rules = j["rules"];
  if (!rules.is_array()) return Bad("rules", "expected an array");
  for (size_t i = 0; i < rules.size(); ++i) {
    RULELAB_ASSIGN_OR_RETURN(Rule r, RuleFromJson(*out.vocabulary, rules[i], "rules[" + std::to_string(i) + "]"));
    s.rules.push_back(std::move(r));
  }
  const Json& rng = j["rng"];
  if (!rng.is_array() || rng.size() != 4) return Bad("rng", "expected four unsigned 64-bit integers");
  for (size_t i = 0; i < 4; ++i) {
    RULELAB_ASSIGN_OR_RETURN(s.rng[i], Unsigned(rng[i], "rng[" + std::to_string(i) + "]", UINT64_MAX));
  }
  return out;
}

}  // namespace rulelab::api
