#include "server/app.h"

#include <sys/socket.h>

#include <chrono>
#include <thread>

#include "engine/formats/prada_text.h"
#include "server/experiments.h"
#include "server/handlers.h"
#include "server/http.h"
#include "server/jobs.h"
#include "server/pictures.h"
#include "server/routes.h"
#include "server/session_registry.h"

namespace rulelab::server {

App::App(const ServerOptions& options) : options_(options) {}

App::~App() {
  Stop();
  // Pools finish their queued work before the sessions, jobs, experiments and the store go.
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
  app->sessions_ = std::make_unique<SessionRegistry>(*app->store_, options.limits, options.data_dir);
  app->jobs_ = std::make_unique<Jobs>(*app->steps_pool_, app->events_, app->metrics_);
  app->experiments_ = std::make_unique<Experiments>(*app->store_, *app->experiments_pool_, app->events_,
                                                    options.limits, options.data_dir);
  app->pictures_ = std::make_unique<Pictures>();
  app->services_.reset(new Services{app->options_, *app->sessions_, *app->jobs_, *app->experiments_, *app->pictures_,
                                    app->events_, app->metrics_, app->openapi_, app->stopping_});
  RULELAB_RETURN_IF_ERROR(app->sessions_->RestoreAll(app->restore_problems_));
  RULELAB_RETURN_IF_ERROR(app->experiments_->Restore());
  app->http_ = std::make_unique<httplib::Server>();
  app->ConfigureHttp();
  app->RegisterRoutes();
  return app;
}

void App::ConfigureHttp() {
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
    if (req.get_header_value("Authorization") == "Bearer " + options_.token) {
      return httplib::Server::HandlerResponse::Unhandled;
    }
    SendError(res, 401, "unauthorized", "this server needs 'Authorization: Bearer <token>' for changes");
    metrics_.Request("auth", req.method, 401, 0);
    return httplib::Server::HandlerResponse::Handled;
  });
  // Errors produced by httplib itself (no route, body too large, bad request line) get JSON.
  s.set_error_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    if (res.status == 404) {
      SendError(res, 404, "not_found", "no such resource");
    } else if (res.status == 413) {
      SendError(res, 413, "too_large",
                "the request body is larger than " + std::to_string(options_.limits.max_body_bytes) + " bytes");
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
}

void App::RegisterRoutes() {
  for (const Route& route : RouteTable()) {
    auto handler = [this, &route](const httplib::Request& req, httplib::Response& res) {
      const auto t0 = std::chrono::steady_clock::now();
      route.handler(*services_, req, res);
      if (route.kind != RouteKind::kApi) return;
      if (res.status == -1) res.status = 200;  // httplib's default, made explicit for the metrics
      metrics_.Request(route.path, req.method, res.status,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    };
    const std::string regex = RouteRegex(route);
    const std::string method = route.method;
    if (method == "GET") http_->Get(regex, handler);
    if (method == "POST") http_->Post(regex, handler);
    if (method == "DELETE") http_->Delete(regex, handler);
  }
}

std::vector<RouteInfo> App::Routes() {
  std::vector<RouteInfo> routes;
  for (const Route& r : RouteTable()) {
    if (r.kind != RouteKind::kFallback) routes.push_back({r.method, r.path});
  }
  return routes;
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
  if (jobs_) jobs_->CancelAll();
  if (experiments_) experiments_->Stop();
  if (http_) http_->stop();
}

Result<std::shared_ptr<Session>> App::NewSession(const api::SessionRequest& request) {
  return sessions_->Create(request);
}

size_t App::num_sessions() const { return sessions_->size(); }

}  // namespace rulelab::server
