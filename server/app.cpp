// Eigen (via the learner) must come before httplib.h: httplib includes <resolv.h>, whose
// `_res` macro breaks Eigen 3.4 (../shared/STACK.md).
#include "server/app.h"
#include "render/module.h"

#include <httplib.h>
#include <sys/socket.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>
#include <thread>

#include "api/experiment_json.h"
#include "api/learner_json.h"
#include "api/session_json.h"
#include "api/world_spec.h"
#include "engine/formats/prada_experiences.h"
#include "engine/formats/prada_rules.h"
#include "engine/formats/prada_text.h"
#include "engine/world/rules_world.h"
#include "server/static_files.h"

namespace rulelab::server {

using api::Json;

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

int HttpStatus(ErrorCode c) {
  switch (c) {
    case ErrorCode::kInvalidArgument:
    case ErrorCode::kParseError: return 400;
    case ErrorCode::kSemantic:
    case ErrorCode::kUnsupported: return 422;
    case ErrorCode::kNotFound: return 404;
    case ErrorCode::kIo:
    case ErrorCode::kInternal: return 500;
  }
  return 500;
}

void SendJson(httplib::Response& res, int status, const Json& body) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

// Errors never show paths or stack traces: internal errors get a generic message.
void SendError(httplib::Response& res, int status, const std::string& code, const std::string& message,
               const std::string& field = "") {
  Json err = {{"code", code}, {"message", message}, {"field", field.empty() ? Json(nullptr) : Json(field)}};
  SendJson(res, status, {{"error", err}});
}

void SendError(httplib::Response& res, const Error& e) {
  const int status = HttpStatus(e.code());
  if (status == 500) {
    SendError(res, 500, "internal_error", "the server could not complete the request");
    return;
  }
  SendError(res, status, ErrorCodeName(e.code()), e.message(), e.field());
}

// Parses a JSON request body; an empty body is {}.
Result<Json> Body(const httplib::Request& req) {
  if (req.body.empty()) return Json::object();
  Json j = Json::parse(req.body, nullptr, false);
  if (j.is_discarded()) return Error::InvalidArgument("body: not valid JSON", "");
  return j;
}

// A query parameter as a bounded integer, or the default.
Result<long long> IntParam(const httplib::Request& req, const std::string& name, long long def, long long lo,
                           long long hi) {
  if (!req.has_param(name.c_str())) return def;
  const std::string v = req.get_param_value(name.c_str());
  long long x = 0;
  size_t used = 0;
  try {
    x = std::stoll(v, &used);
  } catch (...) {
    used = 0;
  }
  if (used == 0 || used != v.size()) return Error::InvalidArgument(name + ": expected an integer", name);
  if (x < lo || x > hi) {
    return Error::InvalidArgument(name + ": must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", name);
  }
  return x;
}

std::string Param(const httplib::Request& req, const std::string& name, const std::string& def) {
  return req.has_param(name.c_str()) ? req.get_param_value(name.c_str()) : def;
}

Result<std::string> FormatParam(const httplib::Request& req, std::initializer_list<const char*> allowed) {
  const std::string f = Param(req, "format", *allowed.begin());
  for (const char* a : allowed) {
    if (f == a) return f;
  }
  std::string list;
  for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
  return Error::InvalidArgument("format: must be one of " + list, "format");
}

Json SessionSummary(const Session& s) {
  Json j = {{"id", s.id()},
            {"created", s.created()},
            {"config", api::ToJson(s.request())},
            {"steps", s.steps()},
            {"busy", s.busy()},
            {"has_world", s.has_world()}};
  if (!s.request().name.empty()) j["name"] = s.request().name;
  if (auto left = s.StepsLeft()) j["steps_left"] = *left;
  if (s.failed()) j["failed"] = true;
  if (auto last = s.LastStep()) j["last_step"] = ToJson(*last);
  return j;
}

// Loads a world factory for an experiment from the same world requests sessions take.
Result<WorldFactory> ExperimentWorld(const api::WorldRequest& w, const std::string& data_dir) {
  if (w.kind == "desk") return api::ParseWorldSpec("desk:" + w.scenario);
  if (w.kind == "rules" && !w.name.empty()) {
    auto f = api::ParseWorldSpec("rules:" + data_dir + "/worlds/" + w.name);
    if (!f.ok()) return Error::Semantic("unknown world '" + w.name + "'", "world.name");
    return f;
  }
  if (w.kind == "rules") {
    auto d = ParseRulesWorld(w.symbols, w.rules, w.state, "world");
    if (!d.ok()) return Error::InvalidArgument(d.error().message(), "world");
    d.value().noise = *ParseNoiseModel(w.noise);
    auto shared = std::make_shared<const RulesWorldDescription>(std::move(d).value());
    return WorldFactory([shared]() -> Result<std::unique_ptr<World>> {
      return std::unique_ptr<World>(std::make_unique<RulesWorld>(*shared));
    });
  }
  return Error::InvalidArgument("an experiment needs a world to act in (desk or rules), not data", "world.kind");
}

}  // namespace

// A step job: N random steps of one session, run on the step pool.
struct App::Job {
  std::string id;
  std::string session;
  int total = 0;
  std::atomic<int> done{0};
  std::atomic<bool> cancel{false};
  std::atomic<int> state{0};  // 0 queued, 1 running, 2 done, 3 cancelled, 4 failed
  std::mutex mu;
  std::string error;  // when failed
  Json ToJson() {
    static const char* kStates[] = {"queued", "running", "done", "cancelled", "failed"};
    Json j = {{"id", id}, {"session", session}, {"steps", total}, {"done", done.load()}, {"state", kStates[state.load()]}};
    std::lock_guard<std::mutex> lock(mu);
    if (!error.empty()) j["error"] = error;
    return j;
  }
};

struct App::Experiment {
  std::string id;
  Json request;  // the normalised request
  ExperimentSpec spec;
  WorldFactory world;
  double created = 0;
  ExperimentProgress progress;
  // Set when the server stops under a running experiment: it is then left "running" in the
  // store, and the next start runs it again from its request (the results are the same).
  std::atomic<bool> interrupted{false};
  std::mutex mu;  // guards the fields below
  std::string status = "running";
  Json summary;      // when done
  std::string csv;   // when done
  std::string error;
  Json ToJson(bool with_summary) {
    std::lock_guard<std::mutex> lock(mu);
    Json j = {{"id", id},
              {"created", created},
              {"status", status},
              {"runs_done", progress.runs_done.load()},
              {"runs", spec.runs},
              {"request", request}};
    if (!error.empty()) j["error"] = error;
    if (with_summary && !summary.is_null()) j["summary"] = summary;
    return j;
  }
};

App::App(const ServerOptions& options) : options_(options) {}

App::~App() {
  Stop();
  // Pools finish their queued work before the sessions and the store go.
  steps_pool_.reset();
  experiments_pool_.reset();
}

Result<std::unique_ptr<App>> App::Create(const ServerOptions& options) {
  std::unique_ptr<App> app(new App(options));
  RULELAB_ASSIGN_OR_RETURN(app->store_, Store::Open(options.db));
  if (auto text = prada::ReadFile(options.openapi_path); text.ok()) app->openapi_ = std::move(text).value();
  const size_t cores = std::max(1u, std::thread::hardware_concurrency());
  // Learning runs below the HTTP threads' priority: reads stay fast while sessions step.
  const int learn_nice = options.learn_priority == "normal" ? 0 : options.learn_priority == "low" ? 19 : kIdlePriority;
  app->steps_pool_ = std::make_unique<WorkerPool>(options.step_threads ? options.step_threads : cores, learn_nice);
  app->experiments_pool_ = std::make_unique<WorkerPool>(1, learn_nice);
  RULELAB_RETURN_IF_ERROR(app->RestoreAll());
  app->http_ = std::make_unique<httplib::Server>();
  app->RegisterRoutes();
  return app;
}

Status App::RestoreAll() {
  SessionEnvironment env{store_.get(), options_.limits, options_.data_dir};
  RULELAB_ASSIGN_OR_RETURN(auto stored, store_->Sessions());
  for (const StoredSession& ss : stored) {
    const uint64_t n = std::strtoull(ss.id.c_str() + 1, nullptr, 10);
    next_session_ = std::max(next_session_, n + 1);
    auto request = api::SessionRequestFromJson(Json::parse(ss.config, nullptr, false));
    if (!request.ok()) {
      restore_problems_.push_back(ss.id + ": " + request.error().message());
      continue;
    }
    auto session = Session::Create(ss.id, request.value(), ss.created, env);
    if (!session.ok()) {
      restore_problems_.push_back(ss.id + ": " + session.error().message());
      continue;
    }
    RULELAB_ASSIGN_OR_RETURN(auto snapshot, store_->LatestSnapshot(ss.id));
    RULELAB_ASSIGN_OR_RETURN(auto steps, store_->Steps(ss.id));
    if (Status s = session.value()->Restore(steps, snapshot); !s.ok()) {
      restore_problems_.push_back(ss.id + ": " + s.error().message());
      continue;
    }
    sessions_[ss.id] = std::move(session).value();
  }
  RULELAB_ASSIGN_OR_RETURN(auto experiments, store_->Experiments());
  std::vector<std::shared_ptr<Experiment>> to_resume;
  for (const StoredExperiment& se : experiments) {
    const uint64_t n = std::strtoull(se.id.c_str() + 1, nullptr, 10);
    next_experiment_ = std::max(next_experiment_, n + 1);
    Json request = Json::parse(se.spec, nullptr, false);
    if (!request.is_object()) request = Json::object();
    std::shared_ptr<Experiment> e;
    if (se.status == "running") {
      // The server stopped (or was killed) while it ran: run it again from its request. Its
      // runs are seeded from the request alone, so the results are those it would have had.
      auto resumed = ExperimentFromRequest(request);
      if (resumed.ok()) {
        e = std::move(resumed).value();
        to_resume.push_back(e);
      } else {
        e = std::make_shared<Experiment>();
        e->request = std::move(request);
        e->status = "failed";
        e->error = "cannot be resumed after a restart: " + resumed.error().message();
      }
    } else {
      e = std::make_shared<Experiment>();
      e->request = std::move(request);
      e->spec.runs = e->request.value("runs", 0);
      e->status = se.status;
      e->summary = se.summary.empty() ? Json() : Json::parse(se.summary, nullptr, false);
      e->csv = se.csv;
      e->error = se.error;
      if (!e->summary.is_null()) e->progress.runs_done = e->summary.value("runs", 0);
    }
    e->id = se.id;
    e->created = se.created;
    experiments_[se.id] = e;
  }
  for (const auto& e : to_resume) experiments_pool_->Submit([this, e] { RunExperiment(e); });
  return Status::Ok();
}

size_t App::num_sessions() const {
  std::lock_guard<std::mutex> lock(mu_);
  return sessions_.size();
}

std::vector<RouteInfo> App::Routes() {
  return {
      {"GET", "/api/v1/health"},
      {"GET", "/api/v1/openapi.yaml"},
      {"GET", "/metrics"},
      {"GET", "/api/v1/sessions"},
      {"POST", "/api/v1/sessions"},
      {"GET", "/api/v1/sessions/{id}"},
      {"DELETE", "/api/v1/sessions/{id}"},
      {"POST", "/api/v1/sessions/{id}/steps"},
      {"GET", "/api/v1/sessions/{id}/state"},
      {"GET", "/api/v1/sessions/{id}/rules"},
      {"GET", "/api/v1/sessions/{id}/history"},
      {"GET", "/api/v1/sessions/{id}/experiences"},
      {"GET", "/api/v1/sessions/{id}/actions"},
      {"GET", "/api/v1/sessions/{id}/snapshot.png"},
      {"GET", "/api/v1/sessions/{id}/replay"},
      {"GET", "/api/v1/sessions/{id}/events"},
      {"GET", "/api/v1/jobs/{id}"},
      {"DELETE", "/api/v1/jobs/{id}"},
      {"GET", "/api/v1/experiments"},
      {"POST", "/api/v1/experiments"},
      {"GET", "/api/v1/experiments/{id}"},
      {"DELETE", "/api/v1/experiments/{id}"},
      {"GET", "/api/v1/experiments/{id}/events"},
  };
}

void App::RegisterRoutes() {
  httplib::Server& s = *http_;
  s.set_tcp_nodelay(true);  // else every response stalls ~40 ms (Nagle + delayed ACK)
  const size_t threads = options_.http_threads;
  s.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  s.set_payload_max_length(options_.limits.max_body_bytes);
  s.set_read_timeout(10, 0);
  s.set_write_timeout(10, 0);
  // The default closes a connection after 5 requests: a polling dashboard would reconnect
  // every half second. Idle connections still close after the keep-alive timeout (5 s).
  s.set_keep_alive_max_count(1000);
  // Debian's cpp-httplib is compiled with a listen backlog of 5 and binds with SO_REUSEPORT.
  // A burst of connections (50 clients, a dashboard opening its streams) overflows such a
  // backlog; the kernel drops the SYNs and clients retry a whole second later. So keep the
  // listening socket and widen its backlog after binding (Bind). And no SO_REUSEPORT: a second
  // server on the same port must fail to start, not silently take half the connections.
  s.set_socket_options([this](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);  // restart over TIME_WAIT
    listen_socket_ = sock;
  });

  // Authorisation of mutating requests, before routing.
  s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (options_.token.empty() || req.method == "GET" || req.method == "HEAD" || req.method == "OPTIONS") {
      return httplib::Server::HandlerResponse::Unhandled;
    }
    const std::string auth = req.get_header_value("Authorization");
    if (auth != "Bearer " + options_.token) {
      SendError(res, 401, "unauthorized", "this server needs 'Authorization: Bearer <token>' for changes");
      metrics_.Request("auth", req.method, 401, 0);
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  // Errors produced by httplib itself (no route, body too large, bad request line) get JSON.
  s.set_error_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    if (res.status == 404) {
      SendError(res, 404, "not_found", "no such resource");
    } else if (res.status == 413) {
      SendError(res, 413, "too_large", "the request body is larger than " +
                                           std::to_string(options_.limits.max_body_bytes) + " bytes");
    } else if (res.status == 405) {
      SendError(res, 405, "method_not_allowed", "this resource does not take " + req.method);
    } else {
      SendError(res, res.status, "bad_request", "the request could not be understood");
    }
    metrics_.Request("unmatched", req.method, res.status, 0);
  });
  s.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    SendError(res, 500, "internal_error", "the server could not complete the request");
  });

  // Registers a route with metrics by its template.
  auto route = [this](const std::string& method, const std::string& tmpl, const std::string& regex,
                      void (App::*handler)(const httplib::Request&, httplib::Response&)) {
    auto wrapped = [this, method, tmpl, handler](const httplib::Request& req, httplib::Response& res) {
      const auto t0 = std::chrono::steady_clock::now();
      (this->*handler)(req, res);
      if (res.status == -1) res.status = 200;  // httplib's default, made explicit for the metrics
      metrics_.Request(tmpl, method, res.status,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    };
    if (method == "GET") http_->Get(regex, wrapped);
    if (method == "POST") http_->Post(regex, wrapped);
    if (method == "DELETE") http_->Delete(regex, wrapped);
  };
  const std::string id = "([A-Za-z0-9_-]{1,64})";
  http_->Get("/api/v1/health", [this](const httplib::Request& req, httplib::Response& res) {
    SendJson(res, 200, {{"status", "ok"}, {"sessions", num_sessions()}, {"version", "0.1.0"}});
    metrics_.Request("/api/v1/health", req.method, 200, 0);
  });
  http_->Get("/api/v1/openapi.yaml", [this](const httplib::Request& req, httplib::Response& res) {
    if (openapi_.empty()) {
      SendError(res, 404, "not_found", "the contract file was not found at start-up");
    } else {
      res.set_content(openapi_, "application/yaml");
    }
    metrics_.Request("/api/v1/openapi.yaml", req.method, res.status, 0);
  });
  http_->Get("/metrics", [this](const httplib::Request&, httplib::Response& res) {
    size_t running = 0;
    {
      std::lock_guard<std::mutex> lock(mu_);
      for (const auto& [k, e] : experiments_) {
        std::lock_guard<std::mutex> l(e->mu);
        running += e->status == "running";
      }
    }
    res.set_content(metrics_.Exposition(num_sessions(), running, events_.subscribers()),
                    "text/plain; version=0.0.4");
  });
  route("GET", "/api/v1/sessions", "/api/v1/sessions", &App::ListSessions);
  route("POST", "/api/v1/sessions", "/api/v1/sessions", &App::CreateSession);
  route("GET", "/api/v1/sessions/{id}", "/api/v1/sessions/" + id, &App::GetSession);
  route("DELETE", "/api/v1/sessions/{id}", "/api/v1/sessions/" + id, &App::DeleteSession);
  route("POST", "/api/v1/sessions/{id}/steps", "/api/v1/sessions/" + id + "/steps", &App::PostSteps);
  route("GET", "/api/v1/sessions/{id}/state", "/api/v1/sessions/" + id + "/state", &App::GetState);
  route("GET", "/api/v1/sessions/{id}/rules", "/api/v1/sessions/" + id + "/rules", &App::GetRules);
  route("GET", "/api/v1/sessions/{id}/history", "/api/v1/sessions/" + id + "/history", &App::GetHistory);
  route("GET", "/api/v1/sessions/{id}/experiences", "/api/v1/sessions/" + id + "/experiences", &App::GetExperiences);
  route("GET", "/api/v1/sessions/{id}/actions", "/api/v1/sessions/" + id + "/actions", &App::GetActions);
  route("GET", "/api/v1/sessions/{id}/snapshot.png", "/api/v1/sessions/" + id + "/snapshot\\.png", &App::GetSnapshot);
  route("GET", "/api/v1/sessions/{id}/replay", "/api/v1/sessions/" + id + "/replay", &App::GetReplay);
  route("GET", "/api/v1/sessions/{id}/events", "/api/v1/sessions/" + id + "/events", &App::SessionEvents);
  route("GET", "/api/v1/jobs/{id}", "/api/v1/jobs/" + id, &App::GetJob);
  route("DELETE", "/api/v1/jobs/{id}", "/api/v1/jobs/" + id, &App::DeleteJob);
  route("GET", "/api/v1/experiments", "/api/v1/experiments", &App::ListExperiments);
  route("POST", "/api/v1/experiments", "/api/v1/experiments", &App::CreateExperiment);
  route("GET", "/api/v1/experiments/{id}", "/api/v1/experiments/" + id, &App::GetExperiment);
  route("DELETE", "/api/v1/experiments/{id}", "/api/v1/experiments/" + id, &App::DeleteExperiment);
  route("GET", "/api/v1/experiments/{id}/events", "/api/v1/experiments/" + id + "/events", &App::ExperimentEvents);
  // Unknown API paths are 404 JSON; anything else is the dashboard's static files.
  http_->Get("/api/.*", [](const httplib::Request&, httplib::Response& res) {
    SendError(res, 404, "not_found", "no such resource");
  });
  http_->Get("/.*", [this](const httplib::Request& req, httplib::Response& res) { ServeStatic(req, res); });
}

Result<int> App::Bind() {
  const int port = options_.port == 0 ? http_->bind_to_any_port(options_.host) : options_.port;
  if (options_.port != 0 && !http_->bind_to_port(options_.host, options_.port)) {
    return Error::Io("cannot listen on " + options_.host + ":" + std::to_string(options_.port));
  }
  if (port < 0) return Error::Io("cannot listen on " + options_.host);
  // Linux takes a second listen() on a listening socket as a new backlog.
  if (listen_socket_ >= 0) ::listen(listen_socket_, SOMAXCONN);
  return port;
}

bool App::Listen() { return http_->listen_after_bind(); }

void App::Stop() {
  if (stopping_.exchange(true)) return;
  events_.Close();
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (auto& [id, j] : jobs_) j->cancel = true;
    for (auto& [id, e] : experiments_) {
      if (!e->progress.cancel.exchange(true)) e->interrupted = true;  // not cancelled by a client
    }
  }
  if (http_) http_->stop();
}

std::shared_ptr<Session> App::FindSession(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = sessions_.find(id);
  return it == sessions_.end() ? nullptr : it->second;
}

std::shared_ptr<Session> App::SessionOr404(const httplib::Request& req, httplib::Response& res) const {
  auto s = FindSession(req.matches[1]);
  if (!s) SendError(res, 404, "not_found", "no session '" + std::string(req.matches[1]) + "'");
  return s;
}

std::shared_ptr<App::Job> App::FindJob(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = jobs_.find(id);
  return it == jobs_.end() ? nullptr : it->second;
}

std::shared_ptr<App::Experiment> App::FindExperiment(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = experiments_.find(id);
  return it == experiments_.end() ? nullptr : it->second;
}

// ---- sessions -------------------------------------------------------------------------------

Result<std::shared_ptr<Session>> App::NewSession(const api::SessionRequest& request) {
  std::string id;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (sessions_.size() >= options_.limits.max_sessions) {
      return Error(ErrorCode::kSemantic, "the server holds " + std::to_string(options_.limits.max_sessions) +
                                             " sessions, its limit; delete one first");
    }
    id = "s" + std::to_string(next_session_++);
  }
  SessionEnvironment env{store_.get(), options_.limits, options_.data_dir};
  const double created = Now();
  RULELAB_ASSIGN_OR_RETURN(std::unique_ptr<Session> session, Session::Create(id, request, created, env));
  RULELAB_RETURN_IF_ERROR(store_->CreateSession({id, api::ToJson(request).dump(), created}));
  std::shared_ptr<Session> s = std::move(session);
  std::lock_guard<std::mutex> lock(mu_);
  sessions_[id] = s;
  return s;
}

void App::CreateSession(const httplib::Request& req, httplib::Response& res) {
  auto body = Body(req);
  if (!body.ok()) return SendError(res, body.error());
  auto request = api::SessionRequestFromJson(body.value());
  if (!request.ok()) return SendError(res, request.error());
  auto s = NewSession(request.value());
  if (!s.ok()) return SendError(res, s.error());
  res.set_header("Location", "/api/v1/sessions/" + s.value()->id());
  SendJson(res, 201, SessionSummary(*s.value()));
}

void App::ListSessions(const httplib::Request&, httplib::Response& res) {
  std::vector<std::shared_ptr<Session>> all;
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (const auto& [id, s] : sessions_) all.push_back(s);
  }
  Json list = Json::array();
  for (const auto& s : all) list.push_back(SessionSummary(*s));
  SendJson(res, 200, {{"sessions", list}});
}

void App::GetSession(const httplib::Request& req, httplib::Response& res) {
  auto s = SessionOr404(req, res);
  if (!s) return;
  SendJson(res, 200, SessionSummary(*s));
}

void App::DeleteSession(const httplib::Request& req, httplib::Response& res) {
  auto s = SessionOr404(req, res);
  if (!s) return;
  if (!s->TryBeginStep()) return SendError(res, 409, "busy", "the session is stepping; cancel its job first");
  if (Status st = store_->DeleteSession(s->id()); !st.ok()) {
    s->EndStep();
    return SendError(res, st.error());
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    sessions_.erase(s->id());
  }
  events_.Publish("session:" + s->id(), "deleted", Json({{"id", s->id()}}).dump());
  res.status = 204;
}

void App::PostSteps(const httplib::Request& req, httplib::Response& res) {
  auto s = SessionOr404(req, res);
  if (!s) return;
  auto body = Body(req);
  if (!body.ok()) return SendError(res, body.error());
  const Json& b = body.value();
  if (!b.is_object()) return SendError(res, 400, "invalid_argument", "body: expected an object");
  for (auto it = b.begin(); it != b.end(); ++it) {
    if (it.key() != "action" && it.key() != "count") {
      return SendError(res, 400, "invalid_argument", it.key() + ": unknown member '" + it.key() + "'", it.key());
    }
  }
  if (b.contains("action") && b.contains("count")) {
    return SendError(res, 400, "invalid_argument", "give either an action or a count", "action");
  }
  std::optional<GroundAtom> action;
  int count = 1;
  if (b.contains("action")) {
    if (!b["action"].is_string()) return SendError(res, 400, "invalid_argument", "action: expected a string", "action");
    auto a = s->ParseAction(b["action"].get<std::string>());
    if (!a.ok()) return SendError(res, a.error());
    action = a.value();
  } else if (b.contains("count")) {
    if (!b["count"].is_number_integer()) return SendError(res, 400, "invalid_argument", "count: expected an integer", "count");
    const long long c = b["count"].get<long long>();
    if (c < 1 || c > options_.limits.max_steps_per_request) {
      return SendError(res, 400, "invalid_argument",
                       "count: must be in [1, " + std::to_string(options_.limits.max_steps_per_request) + "]", "count");
    }
    count = static_cast<int>(c);
  }
  if (auto left = s->StepsLeft(); left && static_cast<size_t>(count) > *left) {
    return SendError(res, 422, "semantic_error",
                     "count: only " + std::to_string(*left) + " uploaded experiences are left to learn", "count");
  }
  if (s->failed()) return SendError(res, 409, "failed", "the session could not be saved earlier and is read-only");
  if (!s->TryBeginStep()) return SendError(res, 409, "busy", "the session is already stepping");
  if (count == 1) {
    // One step: done on the pool while this thread waits, so the answer holds its result.
    auto promise = std::make_shared<std::promise<Result<HistoryRecord>>>();
    auto future = promise->get_future();
    steps_pool_->Submit([this, s, action, promise] {
      auto r = s->Step(action);
      if (r.ok()) {
        metrics_.Step(r.value().learn_seconds);
        events_.Publish("session:" + s->id(), "step", ToJson(r.value()).dump());
      }
      s->EndStep();
      promise->set_value(std::move(r));
    });
    auto r = future.get();
    if (!r.ok()) return SendError(res, r.error());
    return SendJson(res, 200, {{"step", ToJson(r.value())}});
  }
  auto job = std::make_shared<Job>();
  job->total = count;
  job->session = s->id();
  {
    std::lock_guard<std::mutex> lock(mu_);
    job->id = "j" + std::to_string(next_job_++);
    jobs_[job->id] = job;
  }
  steps_pool_->Submit([this, s, job] { RunStepJob(s, job); });
  res.set_header("Location", "/api/v1/jobs/" + job->id);
  SendJson(res, 202, {{"job", job->ToJson()}});
}

void App::RunStepJob(const std::shared_ptr<Session>& s, const std::shared_ptr<Job>& job) {
  job->state = 1;
  const std::string topic = "session:" + s->id();
  for (int i = 0; i < job->total; ++i) {
    if (job->cancel || stopping_) {
      job->state = 3;
      break;
    }
    auto r = s->Step(std::nullopt);
    if (!r.ok()) {
      std::lock_guard<std::mutex> lock(job->mu);
      job->error = r.error().message();
      job->state = 4;
      break;
    }
    metrics_.Step(r.value().learn_seconds);
    job->done = i + 1;
    events_.Publish(topic, "step", ToJson(r.value()).dump());
  }
  if (job->state == 1) job->state = 2;
  s->EndStep();
  events_.Publish(topic, "job", job->ToJson().dump());
}

void App::GetState(const httplib::Request& req, httplib::Response& res) {
  auto s = SessionOr404(req, res);
  if (!s) return;
  auto format = FormatParam(req, {"json", "prada"});
  if (!format.ok()) return SendError(res, format.error());
  const State state = s->CurrentState();
  if (format.value() == "prada") return res.set_content(ToString(s->vocabulary(), state) + "\n", "text/plain");
  auto facts = Facts::Derive(s->vocabulary(), state);
  Json derived = Json::array();
  if (facts.ok()) {
    for (SymbolId d : s->vocabulary().derivation_order()) {
      if (s->vocabulary().at(d).is_predicate()) {
        for (const auto& a : facts.value().TrueAtoms(d)) derived.push_back(api::ToJson(s->vocabulary(), a));
      } else {
        for (const auto& v : facts.value().Values(d)) {
          Json j = api::ToJson(s->vocabulary(), v.atom);
          j["value"] = v.value;
          derived.push_back(j);
        }
      }
    }
  }
  SendJson(res, 200, {{"step", s->steps()}, {"state", api::ToJson(s->vocabulary(), state)}, {"derived", derived},
                      {"text", ToString(s->vocabulary(), state)}});
}

void App::GetRules(const httplib::Request& req, httplib::Response& res) {
  auto s = SessionOr404(req, res);
  if (!s) return;
  auto format = FormatParam(req, {"json", "prada", "text"});
  if (!format.ok()) return SendError(res, format.error());
  const Session::PublishedRules published = s->RulesWithStep();
  const RuleSet& rules = published.rules;
  if (format.value() == "prada") return res.set_content(prada::WriteRules(s->vocabulary(), rules), "text/plain");
  if (format.value() == "text") return res.set_content(FormatRuleSet(s->vocabulary(), rules), "text/plain");
  Json j = api::ToJson(s->vocabulary(), rules);
  Json texts = Json::array();
  for (const Rule& r : rules.rules) texts.push_back(FormatRule(s->vocabulary(), r));
  SendJson(res, 200, {{"step", published.step}, {"rules", j["rules"]}, {"default_rule", j["default_rule"]},
                      {"changed", published.changed}, {"text", texts}});
}

void App::GetHistory(const httplib::Request& req, httplib::Response& res) {
  auto s = SessionOr404(req, res);
  if (!s) return;
  auto format = FormatParam(req, {"json", "csv"});
  if (!format.ok()) return SendError(res, format.error());
  auto since = IntParam(req, "since", 0, 0, 1LL << 40);
  if (!since.ok()) return SendError(res, since.error());
  if (format.value() == "csv") {
    const auto history = s->History(since.value());
    std::string csv = "step,action,learn_ms,step_ms,score,experiences_seen,experiences_stored,rules\n";
    char buf[256];
    for (const auto& r : history) {
      std::snprintf(buf, sizeof buf, "%lld,%s,%.6f,%.6f,%.17g,%llu,%zu,%zu\n", static_cast<long long>(r.step),
                    r.action.c_str(), 1e3 * r.learn_seconds, 1e3 * r.step_seconds, r.score,
                    static_cast<unsigned long long>(r.experiences_seen), r.experiences_stored, r.rules);
      csv += buf;
    }
    return res.set_content(csv, "text/csv");
  }
  // Long histories are hundreds of kB: moved into the response, not copied again (set_content copies).
  std::string body = "{\"history\":" + s->HistoryJson(since.value()) + "}";
  res.status = 200;
  res.body = std::move(body);
  res.set_header("Content-Type", "application/json");
}

void App::GetExperiences(const httplib::Request& req, httplib::Response& res) {
  auto s = SessionOr404(req, res);
  if (!s) return;
  auto format = FormatParam(req, {"json", "prada"});
  if (!format.ok()) return SendError(res, format.error());
  auto offset = IntParam(req, "offset", 0, 0, 1LL << 40);
  if (!offset.ok()) return SendError(res, offset.error());
  auto limit = IntParam(req, "limit", 100, 1, 10000);
  if (!limit.ok()) return SendError(res, limit.error());
  const auto page = s->Experiences(static_cast<size_t>(offset.value()), static_cast<size_t>(limit.value()));
  if (format.value() == "prada") return res.set_content(prada::WriteExperiences(s->vocabulary(), page), "text/plain");
  SendJson(res, 200, {{"total", s->NumExperiences()}, {"offset", offset.value()}, {"limit", limit.value()},
                      {"experiences", api::ToJson(s->vocabulary(), page)}});
}

void App::GetActions(const httplib::Request& req, httplib::Response& res) {
  auto s = SessionOr404(req, res);
  if (!s) return;
  Json list = Json::array();
  for (const auto& a : s->Actions()) list.push_back(ToString(s->vocabulary(), a));
  SendJson(res, 200, {{"actions", list}});
}

// ---- pictures -------------------------------------------------------------------------------

namespace {

std::string Base64(const std::string& in) {
  static constexpr char kTable[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const uint32_t n = (uint32_t(uint8_t(in[i])) << 16) | (uint32_t(uint8_t(in[i + 1])) << 8) | uint8_t(in[i + 2]);
    for (int k = 18; k >= 0; k -= 6) out += kTable[(n >> k) & 63];
  }
  if (i < in.size()) {
    uint32_t n = uint32_t(uint8_t(in[i])) << 16;
    if (i + 1 < in.size()) n |= uint32_t(uint8_t(in[i + 1])) << 8;
    out += kTable[(n >> 18) & 63];
    out += kTable[(n >> 12) & 63];
    out += i + 1 < in.size() ? kTable[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

Json LabelsJson(const std::vector<render::LabelAnchor>& anchors) {
  Json list = Json::array();
  for (const auto& a : anchors) {
    list.push_back({{"id", a.id}, {"x", std::round(a.x * 10) / 10}, {"y", std::round(a.y * 10) / 10}, {"visible", a.visible}});
  }
  return list;
}

}  // namespace

Result<render::RendererPool*> App::Renderers() {
  std::lock_guard<std::mutex> lock(render_mu_);
  if (!renderers_) {
    // One renderer: on 2 cores two are no faster in all, and with two drawing at once llvmpipe
    // (Mesa 22.3.6) crashed under the load benchmark (docs/renderer.md). Rendering is work,
    // below the HTTP threads' priority: nice 5, which llvmpipe's own threads inherit.
    auto pool = render::LoadRendererPool(1, 5);  // the renderer module, opened at the first picture
    if (!pool.ok()) return Error::Internal("the renderer could not start: " + pool.error().message());
    renderers_ = std::move(pool).value();
  }
  return renderers_.get();
}

// The size and camera of a picture from ?width&height&camera (a preset: front, top, side).
static Result<render::RenderOptions> PictureOptions(const httplib::Request& req, const Scene& scene,
                                                    const ServerLimits& limits) {
  render::RenderOptions o;
  RULELAB_ASSIGN_OR_RETURN(long long w, IntParam(req, "width", 640, render::kMinImageWidth,
                                                 std::min(limits.max_image_width, render::kMaxImageWidth)));
  RULELAB_ASSIGN_OR_RETURN(long long h, IntParam(req, "height", 480, render::kMinImageHeight,
                                                 std::min(limits.max_image_height, render::kMaxImageHeight)));
  o.width = static_cast<int>(w);
  o.height = static_cast<int>(h);
  auto camera = render::CameraPreset(Param(req, "camera", "front"), scene);
  if (!camera.ok()) return Error::InvalidArgument("camera: one of front, top, side", "camera");
  o.camera = camera.value();
  return o;
}

void App::GetSnapshot(const httplib::Request& req, httplib::Response& res) {
  auto s = SessionOr404(req, res);
  if (!s) return;
  const std::optional<Scene> scene = s->CurrentScene();
  if (!scene) return SendError(res, 422, "semantic_error", "this session's world has no picture (only desk worlds do)");
  auto options = PictureOptions(req, *scene, options_.limits);
  if (!options.ok()) return SendError(res, options.error());
  // The step and the scene are read together enough: a step published in between only makes
  // the cache key name the older step for the newer picture once, which the next step replaces.
  const std::string key = std::to_string(s->steps()) + " " + std::to_string(options.value().width) + " " +
                          std::to_string(options.value().height) + " " + Param(req, "camera", "front");
  res.set_header("Cache-Control", "no-store");
  {
    std::lock_guard<std::mutex> lock(render_mu_);
    auto it = pictures_.find(s->id());
    if (it != pictures_.end() && it->second.key == key) {
      res.set_header("X-Rulelab-Labels", it->second.labels);
      return res.set_content(it->second.png, "image/png");
    }
  }
  auto pool = Renderers();
  if (!pool.ok()) return SendError(res, pool.error());
  auto png = pool.value()->RenderPng(*scene, options.value());
  if (!png.ok()) return SendError(res, png.error());
  const std::string labels = LabelsJson(png.value().anchors).dump();
  {
    std::lock_guard<std::mutex> lock(render_mu_);
    pictures_[s->id()] = {key, png.value().png, labels};
  }
  res.set_header("X-Rulelab-Labels", labels);
  res.set_content(std::move(png.value().png), "image/png");
}

void App::GetReplay(const httplib::Request& req, httplib::Response& res) {
  auto s = SessionOr404(req, res);
  if (!s) return;
  const std::optional<Scene> scene = s->CurrentScene();
  if (!scene) return SendError(res, 422, "semantic_error", "this session's world has no picture (only desk worlds do)");
  auto options = PictureOptions(req, *scene, options_.limits);
  if (!options.ok()) return SendError(res, options.error());
  std::vector<Scene> frames = s->LastActionFrames();
  if (frames.size() > render::kMaxReplayFrames) frames.resize(render::kMaxReplayFrames);
  Json list = Json::array();
  if (!frames.empty()) {
    auto pool = Renderers();
    if (!pool.ok()) return SendError(res, pool.error());
    auto pngs = pool.value()->RenderFrames(frames, options.value());
    if (!pngs.ok()) return SendError(res, pngs.error());
    for (const auto& p : pngs.value()) list.push_back({{"png", Base64(p.png)}, {"labels", LabelsJson(p.anchors)}});
  }
  SendJson(res, 200, {{"step", s->steps()}, {"fps", 10}, {"width", options.value().width},
                      {"height", options.value().height}, {"frames", list}});
}

void App::Stream(httplib::Response& res, const std::string& topic, std::string initial) {
  auto sub = events_.Subscribe(topic);
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Accel-Buffering", "no");
  res.set_chunked_content_provider(
      "text/event-stream",
      [this, sub, initial = std::move(initial)](size_t, httplib::DataSink& sink) mutable {
        if (!initial.empty()) {
          if (!sink.write(initial.data(), initial.size())) return false;
          initial.clear();
        }
        std::string text;
        const bool open = sub->Wait(15000, &text);
        if (text.empty()) text = ": keep-alive\n\n";  // also detects closed connections
        if (!sink.write(text.data(), text.size())) return false;
        if (!open || stopping_) {
          sink.done();
          return false;
        }
        return true;
      },
      [this, sub, topic](bool) { events_.Unsubscribe(topic, sub); });
}

void App::SessionEvents(const httplib::Request& req, httplib::Response& res) {
  auto s = SessionOr404(req, res);
  if (!s) return;
  // The stream opens with where the session is, so a client that reconnects can catch up.
  Json hello = {{"id", s->id()}, {"steps", s->steps()}};
  Stream(res, "session:" + s->id(), "retry: 2000\nevent: hello\ndata: " + hello.dump() + "\n\n");
}

void App::GetJob(const httplib::Request& req, httplib::Response& res) {
  auto j = FindJob(req.matches[1]);
  if (!j) return SendError(res, 404, "not_found", "no job '" + std::string(req.matches[1]) + "'");
  SendJson(res, 200, {{"job", j->ToJson()}});
}

void App::DeleteJob(const httplib::Request& req, httplib::Response& res) {
  auto j = FindJob(req.matches[1]);
  if (!j) return SendError(res, 404, "not_found", "no job '" + std::string(req.matches[1]) + "'");
  j->cancel = true;
  SendJson(res, 202, {{"job", j->ToJson()}});
}

// ---- experiments ----------------------------------------------------------------------------

Result<std::shared_ptr<App::Experiment>> App::ExperimentFromRequest(const Json& b) const {
  if (!b.is_object()) return Error::InvalidArgument("body: expected an object");
  auto e = std::make_shared<Experiment>();
  e->spec.learner = learn::LearnerParameters();
  api::WorldRequest world;
  for (auto it = b.begin(); it != b.end(); ++it) {
    const std::string& k = it.key();
    const Json& v = it.value();
    if (k == "world") {
      RULELAB_ASSIGN_OR_RETURN(api::SessionRequest r, api::SessionRequestFromJson(Json{{"world", v}}));
      world = r.world;
    } else if (k == "settings") {
      e->spec.settings.clear();
      if (v.is_string() && v == "all") {
        e->spec.settings = learn::AllSettingNames();
      } else if (v.is_array()) {
        for (const auto& x : v) {
          if (!x.is_string()) return Error::InvalidArgument("settings: expected strings", "settings");
          e->spec.settings.push_back(x.get<std::string>());
        }
      } else {
        return Error::InvalidArgument("settings: \"all\" or a list of setting names", "settings");
      }
    } else if (k == "runs" || k == "steps") {
      const long long hi = k == "runs" ? 200 : 1000;
      if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > hi) {
        return Error::InvalidArgument(k + ": an integer in [1, " + std::to_string(hi) + "]", k);
      }
      (k == "runs" ? e->spec.runs : e->spec.steps) = v.get<int>();
    } else if (k == "seed") {
      if (!v.is_number_unsigned()) return Error::InvalidArgument("seed: a non-negative integer", "seed");
      e->spec.seed = v.get<uint64_t>();
    } else if (k == "learner") {
      if (v.is_object() && v.contains("seed")) {
        return Error::InvalidArgument("learner.seed: each run's learners are seeded from the experiment's seed",
                                      "learner.seed");
      }
      RULELAB_ASSIGN_OR_RETURN(e->spec.learner, api::LearnerParametersFromJson(v, "learner", e->spec.learner));
    } else {
      return Error::InvalidArgument(k + ": unknown member '" + k + "'", k);
    }
  }
  RULELAB_RETURN_IF_ERROR(ValidateSpec(e->spec));
  RULELAB_ASSIGN_OR_RETURN(e->world, ExperimentWorld(world, options_.data_dir));
  e->spec.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // Normalised: everything the runs depend on, so that the stored request alone can run the
  // experiment again (after a restart) and give the same results.
  Json learner = api::ToJson(e->spec.learner);
  for (const char* set_per_run : {"seed", "mode", "reduction"}) learner.erase(set_per_run);
  e->request = {{"world", api::ToJson(world)},
                {"settings", e->spec.settings},
                {"runs", e->spec.runs},
                {"steps", e->spec.steps},
                {"seed", e->spec.seed},
                {"learner", learner}};
  return e;
}

void App::CreateExperiment(const httplib::Request& req, httplib::Response& res) {
  auto body = Body(req);
  if (!body.ok()) return SendError(res, body.error());
  auto parsed = ExperimentFromRequest(body.value());
  if (!parsed.ok()) return SendError(res, parsed.error());
  std::shared_ptr<Experiment> e = std::move(parsed).value();
  e->created = Now();
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (experiments_.size() >= options_.limits.max_experiments) {
      return SendError(res, 409, "too_many_experiments", "the server holds its limit of experiments; delete one first");
    }
    e->id = "e" + std::to_string(next_experiment_++);
    experiments_[e->id] = e;
  }
  PersistExperiment(*e);
  experiments_pool_->Submit([this, e] { RunExperiment(e); });
  res.set_header("Location", "/api/v1/experiments/" + e->id);
  SendJson(res, 202, {{"experiment", e->ToJson(false)}});
}

void App::RunExperiment(const std::shared_ptr<Experiment>& e) {
  const std::string topic = "experiment:" + e->id;
  e->progress.on_run = [this, e, topic](int done) {
    events_.Publish(topic, "progress", Json({{"runs_done", done}, {"runs", e->spec.runs}}).dump());
  };
  auto result = rulelab::RunExperiment(e->spec, e->world, &e->progress);
  if (result.ok() && result.value().cancelled && e->interrupted) return;  // resumed at the next start
  {
    std::lock_guard<std::mutex> lock(e->mu);
    if (!result.ok()) {
      e->status = "failed";
      e->error = result.error().message();
    } else {
      e->status = result.value().cancelled ? "cancelled" : "done";
      if (!result.value().cancelled) {
        e->summary = api::SummaryJson(result.value());
        e->csv = StepsCsv(result.value());
      }
    }
  }
  PersistExperiment(*e);
  events_.Publish(topic, "done", e->ToJson(false).dump());
}

void App::PersistExperiment(Experiment& e) {
  StoredExperiment s;
  {
    std::lock_guard<std::mutex> lock(e.mu);
    s = {e.id, e.request.dump(), e.status, e.summary.is_null() ? "" : e.summary.dump(), e.csv, e.error, e.created};
  }
  (void)store_->SaveExperiment(s);
}

void App::ListExperiments(const httplib::Request&, httplib::Response& res) {
  std::vector<std::shared_ptr<Experiment>> all;
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (const auto& [id, e] : experiments_) all.push_back(e);
  }
  Json list = Json::array();
  for (const auto& e : all) list.push_back(e->ToJson(false));
  SendJson(res, 200, {{"experiments", list}});
}

void App::GetExperiment(const httplib::Request& req, httplib::Response& res) {
  auto e = FindExperiment(req.matches[1]);
  if (!e) return SendError(res, 404, "not_found", "no experiment '" + std::string(req.matches[1]) + "'");
  auto format = FormatParam(req, {"json", "csv"});
  if (!format.ok()) return SendError(res, format.error());
  if (format.value() == "csv") {
    std::lock_guard<std::mutex> lock(e->mu);
    if (e->status != "done") return SendError(res, 409, "not_done", "the experiment has no results (" + e->status + ")");
    return res.set_content(e->csv, "text/csv");
  }
  SendJson(res, 200, {{"experiment", e->ToJson(true)}});
}

void App::DeleteExperiment(const httplib::Request& req, httplib::Response& res) {
  auto e = FindExperiment(req.matches[1]);
  if (!e) return SendError(res, 404, "not_found", "no experiment '" + std::string(req.matches[1]) + "'");
  bool running;
  {
    std::lock_guard<std::mutex> lock(e->mu);
    running = e->status == "running";
  }
  if (running) {
    // Cancel: it stops after the run in progress and stays listed as cancelled.
    e->progress.cancel = true;
    return SendJson(res, 202, {{"experiment", e->ToJson(false)}});
  }
  if (Status st = store_->DeleteExperiment(e->id); !st.ok()) return SendError(res, st.error());
  {
    std::lock_guard<std::mutex> lock(mu_);
    experiments_.erase(e->id);
  }
  res.status = 204;
}

void App::ExperimentEvents(const httplib::Request& req, httplib::Response& res) {
  auto e = FindExperiment(req.matches[1]);
  if (!e) return SendError(res, 404, "not_found", "no experiment '" + std::string(req.matches[1]) + "'");
  Stream(res, "experiment:" + e->id, "retry: 2000\nevent: hello\ndata: " + e->ToJson(false).dump() + "\n\n");
}

// ---- static files ---------------------------------------------------------------------------

void App::ServeStatic(const httplib::Request& req, httplib::Response& res) {
  auto file = ResolveStatic(options_.web_dir, req.path);
  if (!file.ok()) return SendError(res, 404, "not_found", "no such file");
  auto body = prada::ReadFile(file.value().path);
  if (!body.ok()) return SendError(res, 404, "not_found", "no such file");
  res.set_content(std::move(body).value(), file.value().content_type);
}

}  // namespace rulelab::server
