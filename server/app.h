// The rulelab HTTP service (DESIGN.md §6; the contract is api/openapi.yaml).
//
// Serves the REST API under /api/v1, Server-Sent Events for sessions and experiments,
// Prometheus metrics at /metrics and the static dashboard from the web directory at /.
// Work (steps, experiments) runs on worker pools, never on the HTTP threads; a session's steps
// are serialised, different sessions step in parallel. Every session and experiment is
// persisted in SQLite and restored when the server starts.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/experiment/experiment.h"
#include "server/events.h"
#include "server/metrics.h"
#include "server/session.h"
#include "server/store.h"
#include "server/worker_pool.h"

namespace rulelab::render {
class RendererPool;
}

namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace rulelab::server {

struct ServerOptions {
  std::string host = "127.0.0.1";  // loopback unless asked otherwise
  int port = 8080;                 // 0: any free port
  std::string db = "rulelab.db";
  std::string web_dir = "web";
  std::string data_dir = "data";   // worlds/ and scenarios/
  std::string openapi_path = "api/openapi.yaml";
  std::string token;               // when set, mutating requests need "Authorization: Bearer <token>"
  size_t http_threads = 64;        // each open event stream holds one
  size_t step_threads = 0;         // 0: one per core
  // The scheduling class of the threads that step, learn and run experiments: "idle"
  // (SCHED_IDLE: only cores nothing else in the process's autogroup wants; requests preempt
  // them at once), "low" (nice 19) or "normal" (the HTTP threads' own priority).
  std::string learn_priority = "idle";
  ServerLimits limits;
};

// One route of the API, as the contract names it.
struct RouteInfo {
  std::string method;    // "GET", "POST", "DELETE"
  std::string path;      // OpenAPI template, e.g. "/api/v1/sessions/{id}"
};

class App {
 public:
  // Opens the database and restores every stored session and experiment.
  static Result<std::unique_ptr<App>> Create(const ServerOptions& options);
  ~App();

  // Binds (port 0: any free port) and returns the port; then Listen() serves until Stop().
  Result<int> Bind();
  bool Listen();
  void Stop();

  // Creates and persists a session (what POST /api/v1/sessions does).
  Result<std::shared_ptr<Session>> NewSession(const api::SessionRequest& request);

  // Every API route (for `rulelab serve --routes` and the contract test).
  static std::vector<RouteInfo> Routes();

  // Sessions restored at start-up, and those that could not be (with the reason).
  const std::vector<std::string>& restore_problems() const { return restore_problems_; }
  size_t num_sessions() const;

 private:
  struct Job;
  struct Experiment;
  explicit App(const ServerOptions& options);
  void RegisterRoutes();
  Status RestoreAll();

  std::shared_ptr<Session> FindSession(const std::string& id) const;
  // The session named by the route's first match, or nullptr after answering 404.
  std::shared_ptr<Session> SessionOr404(const httplib::Request& req, httplib::Response& res) const;
  std::shared_ptr<Job> FindJob(const std::string& id) const;
  std::shared_ptr<Experiment> FindExperiment(const std::string& id) const;
  // An experiment (not yet numbered or started) from a creation request, or what is wrong with it.
  Result<std::shared_ptr<Experiment>> ExperimentFromRequest(const nlohmann::json& body) const;

  // Handlers; each fills the response (JSON or an error).
  void CreateSession(const httplib::Request& req, httplib::Response& res);
  void ListSessions(const httplib::Request& req, httplib::Response& res);
  void GetSession(const httplib::Request& req, httplib::Response& res);
  void DeleteSession(const httplib::Request& req, httplib::Response& res);
  void PostSteps(const httplib::Request& req, httplib::Response& res);
  void GetState(const httplib::Request& req, httplib::Response& res);
  void GetRules(const httplib::Request& req, httplib::Response& res);
  void GetHistory(const httplib::Request& req, httplib::Response& res);
  void GetExperiences(const httplib::Request& req, httplib::Response& res);
  void GetActions(const httplib::Request& req, httplib::Response& res);
  void GetSnapshot(const httplib::Request& req, httplib::Response& res);
  void GetReplay(const httplib::Request& req, httplib::Response& res);
  void SessionEvents(const httplib::Request& req, httplib::Response& res);
  void GetJob(const httplib::Request& req, httplib::Response& res);
  void DeleteJob(const httplib::Request& req, httplib::Response& res);
  void CreateExperiment(const httplib::Request& req, httplib::Response& res);
  void ListExperiments(const httplib::Request& req, httplib::Response& res);
  void GetExperiment(const httplib::Request& req, httplib::Response& res);
  void DeleteExperiment(const httplib::Request& req, httplib::Response& res);
  void ExperimentEvents(const httplib::Request& req, httplib::Response& res);
  void ServeStatic(const httplib::Request& req, httplib::Response& res);

  void Stream(httplib::Response& res, const std::string& topic, std::string initial);
  void RunStepJob(const std::shared_ptr<Session>& s, const std::shared_ptr<Job>& job);
  void RunExperiment(const std::shared_ptr<Experiment>& e);
  void PersistExperiment(Experiment& e);

  ServerOptions options_;
  std::unique_ptr<Store> store_;
  std::unique_ptr<httplib::Server> http_;
  int listen_socket_ = -1;  // the bound socket, kept to widen its backlog
  std::unique_ptr<WorkerPool> steps_pool_;
  std::unique_ptr<WorkerPool> experiments_pool_;
  // Pictures: OSMesa renderers, each on a thread of its own, made on the first request for one.
  Result<render::RendererPool*> Renderers();
  std::mutex render_mu_;
  std::unique_ptr<render::RendererPool> renderers_;
  // The last picture of each session: the same step, size and camera give the same bytes
  // (rendering is deterministic), so readers polling a session share one render per step.
  struct CachedPicture {
    std::string key;  // "<step> <width> <height> <camera>"
    std::string png;
    std::string labels;
  };
  std::map<std::string, CachedPicture> pictures_;  // guarded by render_mu_
  EventHub events_;
  Metrics metrics_;
  std::string openapi_;

  mutable std::mutex mu_;  // guards the maps and counters below
  std::map<std::string, std::shared_ptr<Session>> sessions_;
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  std::map<std::string, std::shared_ptr<Experiment>> experiments_;
  uint64_t next_session_ = 1, next_job_ = 1, next_experiment_ = 1;
  std::vector<std::string> restore_problems_;
  std::atomic<bool> stopping_{false};
};

}  // namespace rulelab::server
