// The handlers of the API's routes (server/routes.cpp lists which answers what). Each one is a
// few lines: read the request (path, query, a body through api/'s typed requests), call a
// session, the jobs, the experiments or the pictures, and answer with a body api/ writes or
// with an error (server/http.h).
#pragma once

#include <httplib.h>

#include <atomic>
#include <string>

#include "server/events.h"
#include "server/experiments.h"
#include "server/jobs.h"
#include "server/metrics.h"
#include "server/options.h"
#include "server/pictures.h"
#include "server/session_registry.h"

namespace rulelab::server {

// What the handlers work with; the App owns all of it.
struct Services {
  const ServerOptions& options;
  SessionRegistry& sessions;
  Jobs& jobs;
  Experiments& experiments;
  Pictures& pictures;
  EventHub& events;
  Metrics& metrics;
  const std::string& openapi;      // the contract's text; empty when it was not found
  const std::atomic<bool>& stopping;
};

using Handler = void (*)(Services&, const httplib::Request&, httplib::Response&);

// Service: health, the contract, metrics, the dashboard's files, unknown API paths.
void GetHealth(Services&, const httplib::Request&, httplib::Response&);
void GetOpenApi(Services&, const httplib::Request&, httplib::Response&);
void GetMetrics(Services&, const httplib::Request&, httplib::Response&);
void ServeStatic(Services&, const httplib::Request&, httplib::Response&);
void UnknownApiPath(Services&, const httplib::Request&, httplib::Response&);

// Sessions (session_handlers.cpp).
void CreateSession(Services&, const httplib::Request&, httplib::Response&);
void ListSessions(Services&, const httplib::Request&, httplib::Response&);
void GetSession(Services&, const httplib::Request&, httplib::Response&);
void DeleteSession(Services&, const httplib::Request&, httplib::Response&);
void PostSteps(Services&, const httplib::Request&, httplib::Response&);
void GetState(Services&, const httplib::Request&, httplib::Response&);
void GetRules(Services&, const httplib::Request&, httplib::Response&);
void GetHistory(Services&, const httplib::Request&, httplib::Response&);
void PatchSession(Services&, const httplib::Request&, httplib::Response&);
void GetExperiences(Services&, const httplib::Request&, httplib::Response&);
void GetActions(Services&, const httplib::Request&, httplib::Response&);
void SessionEvents(Services&, const httplib::Request&, httplib::Response&);
// A session's research views (research_handlers.cpp).
void GetRuleHistory(Services&, const httplib::Request&, httplib::Response&);
void GetRuleExperiences(Services&, const httplib::Request&, httplib::Response&);
// Pictures (picture_handlers.cpp).
void GetSnapshot(Services&, const httplib::Request&, httplib::Response&);
void GetReplay(Services&, const httplib::Request&, httplib::Response&);
void GetEpisodeReplay(Services&, const httplib::Request&, httplib::Response&);
// Planning (plan_handlers.cpp).
void PostPlan(Services&, const httplib::Request&, httplib::Response&);
void GetEpisodes(Services&, const httplib::Request&, httplib::Response&);

// Jobs and experiments (experiment_handlers.cpp).
void GetJob(Services&, const httplib::Request&, httplib::Response&);
void DeleteJob(Services&, const httplib::Request&, httplib::Response&);
void CreateExperiment(Services&, const httplib::Request&, httplib::Response&);
void ListExperiments(Services&, const httplib::Request&, httplib::Response&);
void GetExperiment(Services&, const httplib::Request&, httplib::Response&);
void DeleteExperiment(Services&, const httplib::Request&, httplib::Response&);
void ExperimentEvents(Services&, const httplib::Request&, httplib::Response&);
void GetExperimentRun(Services&, const httplib::Request&, httplib::Response&);

// The session named by the route's first match, or nullptr after answering 404.
std::shared_ptr<Session> SessionOr404(Services& s, const httplib::Request& req, httplib::Response& res);

}  // namespace rulelab::server
