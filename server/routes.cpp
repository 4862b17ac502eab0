#include "server/routes.h"

namespace rulelab::server {

const std::vector<Route>& RouteTable() {
  static const std::vector<Route> table = {
      {"GET", "/api/v1/health", GetHealth},
      {"GET", "/api/v1/openapi.yaml", GetOpenApi},
      {"GET", "/metrics", GetMetrics, RouteKind::kUncounted},
      {"GET", "/api/v1/sessions", ListSessions},
      {"POST", "/api/v1/sessions", CreateSession},
      {"GET", "/api/v1/sessions/{id}", GetSession},
      {"DELETE", "/api/v1/sessions/{id}", DeleteSession},
      {"PATCH", "/api/v1/sessions/{id}", PatchSession},
      {"POST", "/api/v1/sessions/{id}/steps", PostSteps},
      {"GET", "/api/v1/sessions/{id}/state", GetState},
      {"GET", "/api/v1/sessions/{id}/rules", GetRules},
      {"GET", "/api/v1/sessions/{id}/rules/history", GetRuleHistory},
      {"GET", "/api/v1/sessions/{id}/rules/{rule}/experiences", GetRuleExperiences},
      {"GET", "/api/v1/sessions/{id}/history", GetHistory},
      {"GET", "/api/v1/sessions/{id}/experiences", GetExperiences},
      {"GET", "/api/v1/sessions/{id}/actions", GetActions},
      {"GET", "/api/v1/sessions/{id}/snapshot.png", GetSnapshot},
      {"GET", "/api/v1/sessions/{id}/replay", GetReplay},
      {"GET", "/api/v1/sessions/{id}/events", SessionEvents},
      {"POST", "/api/v1/sessions/{id}/plan", PostPlan},
      {"GET", "/api/v1/sessions/{id}/episodes", GetEpisodes},
      {"GET", "/api/v1/sessions/{id}/episodes/{episode}/replay", GetEpisodeReplay},
      {"GET", "/api/v1/jobs/{id}", GetJob},
      {"DELETE", "/api/v1/jobs/{id}", DeleteJob},
      {"GET", "/api/v1/experiments", ListExperiments},
      {"POST", "/api/v1/experiments", CreateExperiment},
      {"GET", "/api/v1/experiments/{id}", GetExperiment},
      {"DELETE", "/api/v1/experiments/{id}", DeleteExperiment},
      {"GET", "/api/v1/experiments/{id}/events", ExperimentEvents},
      {"GET", "/api/v1/experiments/{id}/runs/{run}", GetExperimentRun},
      // Unknown API paths are 404 JSON; anything else is the dashboard's static files.
      {"GET", "/api/.*", UnknownApiPath, RouteKind::kFallback},
      {"GET", "/.*", ServeStatic, RouteKind::kFallback},
  };
  return table;
}

std::string RouteRegex(const Route& r) {
  if (r.kind == RouteKind::kFallback) return r.path;
  std::string regex;
  for (const char* c = r.path; *c != '\0'; ++c) {
    if (*c == '{') {
      while (*c != '\0' && *c != '}') ++c;
      if (*c == '\0') break;
      regex += "([A-Za-z0-9_-]{1,64})";
    } else if (*c == '.') {
      regex += "\\.";
    } else {
      regex += *c;
    }
  }
  return regex;
}

}  // namespace rulelab::server
