// JSON of experiments: the summary (mean and standard deviation per setting and step) that
// `rulelab experiment` writes as summary.json and the server serves.
#pragma once

#include "api/json_mapping.h"
#include "engine/experiment/experiment.h"

namespace rulelab::api {

// {"settings":[...],"runs","steps","seed","seconds","cancelled",
//  "summary":{"<setting>":[{"step","mean_seconds","sd_seconds","mean_score","sd_score",
//                           "mean_experiences_stored","mean_rules"}...]}}
Json SummaryJson(const ExperimentResult& r);

}  // namespace rulelab::api
