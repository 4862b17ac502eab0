#include "api/experiment_json.h"

namespace rulelab::api {

Json SummaryJson(const ExperimentResult& r) {
  const auto summary = r.Summary();
  Json by_setting = Json::object();
  for (size_t s = 0; s < r.spec.settings.size(); ++s) {
    Json points = Json::array();
    for (size_t t = 0; t < summary[s].size(); ++t) {
      const SummaryPoint& p = summary[s][t];
      points.push_back({{"step", t + 1},
                        {"mean_seconds", p.mean_seconds},
                        {"sd_seconds", p.sd_seconds},
                        {"mean_score", Number(p.mean_score)},
                        {"sd_score", Number(p.sd_score)},
                        {"mean_experiences_stored", p.mean_stored},
                        {"mean_rules", p.mean_rules}});
    }
    by_setting[r.spec.settings[s]] = std::move(points);
  }
  return {{"settings", r.spec.settings}, {"runs", r.spec.runs},   {"steps", r.spec.steps},
          {"seed", r.spec.seed},         {"seconds", r.seconds}, {"cancelled", r.cancelled},
          {"summary", by_setting}};
}

}  // namespace rulelab::api
