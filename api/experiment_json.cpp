#include "api/experiment_json.h"

#include "api/json_check.h"
#include "api/learner_json.h"

namespace rulelab::api {

using namespace check;

namespace {

Result<std::vector<std::string>> SettingsFromJson(const Json& v) {
  if (v.is_string() && v == "all") return learn::AllSettingNames();
  if (!v.is_array()) return Bad("settings", "\"all\" or a list of setting names");
  std::vector<std::string> settings;
  for (const auto& x : v) {
    if (!x.is_string()) return Bad("settings", "expected strings");
    settings.push_back(x.get<std::string>());
  }
  return settings;
}

Result<int> Count(const Json& v, const std::string& key, int hi) {
  if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > hi) {
    return Bad(key, "an integer in [1, " + std::to_string(hi) + "]");
  }
  return v.get<int>();
}

Result<HeldOutSpec> HeldOutFromJson(const Json& v) {
  if (!v.is_object()) return Bad("held_out", "expected an object");
  HeldOutSpec h;
  RULELAB_RETURN_IF_ERROR(CheckObject(v, "held_out", {"trajectories", "steps", "every"}, {"trajectories", "steps"}));
  RULELAB_ASSIGN_OR_RETURN(h.trajectories, Count(v["trajectories"], "held_out.trajectories", kMaxHeldOutTrajectories));
  RULELAB_ASSIGN_OR_RETURN(h.steps, Count(v["steps"], "held_out.steps", kMaxExperimentSteps));
  if (v.contains("every")) {
    RULELAB_ASSIGN_OR_RETURN(h.every, Count(v["every"], "held_out.every", kMaxExperimentSteps));
  }
  return h;
}

}  // namespace

Result<ExperimentRequest> ExperimentRequestFromJson(const Json& j) {
  if (!j.is_object()) return Error::InvalidArgument("body: expected an object");
  ExperimentRequest r;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    const Json& v = it.value();
    if (k == "world") {
      RULELAB_ASSIGN_OR_RETURN(r.world, WorldRequestFromJson(v));
    } else if (k == "settings") {
      RULELAB_ASSIGN_OR_RETURN(r.settings, SettingsFromJson(v));
    } else if (k == "runs") {
      RULELAB_ASSIGN_OR_RETURN(r.runs, Count(v, k, kMaxExperimentRuns));
    } else if (k == "steps") {
      RULELAB_ASSIGN_OR_RETURN(r.steps, Count(v, k, kMaxExperimentSteps));
    } else if (k == "seed") {
      if (!v.is_number_unsigned()) return Bad("seed", "a non-negative integer");
      r.seed = v.get<uint64_t>();
    } else if (k == "learner") {
      if (v.is_object() && v.contains("seed")) {
        return Bad("learner.seed", "each run's learners are seeded from the experiment's seed");
      }
      RULELAB_ASSIGN_OR_RETURN(r.learner, LearnerParametersFromJson(v, "learner", r.learner));
    } else if (k == "held_out") {
      RULELAB_ASSIGN_OR_RETURN(r.held_out, HeldOutFromJson(v));
    } else {
      return Bad(k, "unknown member '" + k + "'");
    }
  }
  return r;
}

Result<ExperimentRequest> ExperimentRequestFromBody(std::string_view body) {
  if (body.empty()) return ExperimentRequestFromJson(Json::object());
  RULELAB_ASSIGN_OR_RETURN(Json j, ParseText(body));
  return ExperimentRequestFromJson(j);
}

Json ToJson(const ExperimentRequest& r) {
  Json learner = ToJson(r.learner);
  for (const char* set_per_run : {"seed", "mode", "reduction"}) learner.erase(set_per_run);
  Json j = {{"world", ToJson(r.world)}, {"settings", r.settings}, {"runs", r.runs},
            {"steps", r.steps},         {"seed", r.seed},         {"learner", learner}};
  // Only when asked for, so that requests stored before held-out metrics read back the same.
  if (r.held_out.trajectories > 0) {
    j["held_out"] = {{"trajectories", r.held_out.trajectories}, {"steps", r.held_out.steps}, {"every", r.held_out.every}};
  }
  return j;
}

std::string ExperimentRequestText(const ExperimentRequest& r) { return ToJson(r).dump(); }

ExperimentSpec ToExperimentSpec(const ExperimentRequest& r) {
  ExperimentSpec spec;
  spec.settings = r.settings;
  spec.runs = r.runs;
  spec.steps = r.steps;
  spec.seed = r.seed;
  spec.learner = r.learner;
  spec.held_out = r.held_out;
  return spec;
}

Json SummaryJson(const ExperimentResult& r) {
  const auto summary = r.Summary();
  Json by_setting = Json::object();
  for (size_t s = 0; s < r.spec.settings.size(); ++s) {
    Json points = Json::array();
    for (size_t t = 0; t < summary[s].size(); ++t) {
      const SummaryPoint& p = summary[s][t];
      Json point = {{"step", t + 1},
                    {"mean_seconds", p.mean_seconds},
                    {"sd_seconds", p.sd_seconds},
                    {"mean_score", Number(p.mean_score)},
                    {"sd_score", Number(p.sd_score)},
                    {"mean_experiences_stored", p.mean_stored},
                    {"mean_rules", p.mean_rules}};
      // Only on the steps they were measured.
      if (p.mean_held_out_log_likelihood) point["mean_held_out_log_likelihood"] = Number(*p.mean_held_out_log_likelihood);
      if (p.mean_variational_distance) point["mean_variational_distance"] = Number(*p.mean_variational_distance);
      points.push_back(std::move(point));
    }
    by_setting[r.spec.settings[s]] = std::move(points);
  }
  return {{"settings", r.spec.settings}, {"runs", r.spec.runs},   {"steps", r.spec.steps},
          {"seed", r.spec.seed},         {"seconds", r.seconds}, {"cancelled", r.cancelled},
          {"summary", by_setting}};
}

std::string SummaryText(const ExperimentResult& r) { return SummaryJson(r).dump(); }

std::string ExperimentText(const ExperimentStatus& e, bool with_summary) {
  Json request = check::ParseStored(e.request);
  if (!request.is_object()) request = Json::object();
  Json j = {{"id", e.id},
            {"created", e.created},
            {"status", e.status},
            {"runs_done", e.runs_done},
            {"runs", e.runs},
            {"request", std::move(request)}};
  if (!e.error.empty()) j["error"] = e.error;
  std::string text = j.dump();
  if (with_summary && !e.summary.empty()) {
    // The stored text goes in as it is, not parsed and written again (a summary of 1000 steps
    // of six settings is ~1 MB). "summary" sorts after every other member, and nlohmann writes
    // members in key order, so the result is what writing the parsed summary would give.
    text.insert(text.size() - 1, ",\"summary\":" + e.summary);
  }
  return text;
}

std::string ExperimentBody(const ExperimentStatus& e, bool with_summary) {
  return "{\"experiment\":" + ExperimentText(e, with_summary) + "}";
}

std::string ExperimentListBody(const std::vector<ExperimentStatus>& all) {
  std::string body = "{\"experiments\":[";
  for (size_t i = 0; i < all.size(); ++i) body += (i ? "," : "") + ExperimentText(all[i], false);
  return body + "]}";
}

std::string ExperimentProgressEvent(int runs_done, int runs) {
  return Json({{"runs_done", runs_done}, {"runs", runs}}).dump();
}

int StoredRuns(std::string_view request) {
  const Json j = check::ParseStored(request);
  return j.is_object() ? j.value("runs", 0) : 0;
}

int StoredRunsDone(std::string_view summary) {
  const Json j = check::ParseStored(summary);
  return j.is_object() ? j.value("runs", 0) : 0;
}

}  // namespace rulelab::api
