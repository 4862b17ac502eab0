// rulelab serve: the HTTP service with the dashboard (server/app.h).
#include <signal.h>

#include <cstdio>
#include <memory>
#include <thread>

#include "cli/commands.h"
#include "cli/common.h"
#include "server/app.h"

namespace rulelab::cli {

void AddServeCommand(CLI::App& app) {
  struct Options {
    server::ServerOptions server;
    bool routes = false;
    bool demo = false;
  };
  auto opt = std::make_shared<Options>();
  auto& s = opt->server;
  CLI::App* cmd = app.add_subcommand("serve", "run the HTTP API and the dashboard");
  cmd->add_option("--host", s.host, "address to listen on (loopback by default)")->capture_default_str();
  cmd->add_option("--port", s.port, "port (0: any free port)")->capture_default_str()->check(CLI::Range(0, 65535));
  cmd->add_option("--db", s.db, "SQLite database of sessions and experiments")->capture_default_str();
  cmd->add_option("--web", s.web_dir, "directory of the dashboard's static files")->capture_default_str();
  cmd->add_option("--data", s.data_dir, "directory of built-in worlds and scenarios")->capture_default_str();
  cmd->add_option("--openapi", s.openapi_path, "the API contract to serve")->capture_default_str();
  cmd->add_option("--token", s.token, "require 'Authorization: Bearer <token>' for changes");
  cmd->add_option("--max-sessions", s.limits.max_sessions, "sessions held at most")->capture_default_str();
  cmd->add_option("--max-objects", s.limits.max_objects, "objects per world at most")->capture_default_str();
  cmd->add_option("--max-steps-per-request", s.limits.max_steps_per_request, "steps one request may ask for")
      ->capture_default_str();
  cmd->add_option("--max-body", s.limits.max_body_bytes, "request body size limit in bytes")->capture_default_str();
  cmd->add_option("--threads", s.http_threads, "HTTP threads (each open event stream holds one)")->capture_default_str();
  cmd->add_option("--learn-priority", s.learn_priority,
                  "idle: learning uses only cores requests and other work of this terminal session leave; "
                  "low: nice 19; normal")
      ->capture_default_str()
      ->check(CLI::IsMember({"idle", "low", "normal"}));
  cmd->add_flag("--demo", opt->demo, "create the demo session (thesis scenario, incremental + exact) if there is none");
  cmd->add_flag("--routes", opt->routes, "print the API's routes and exit");
  cmd->callback([opt]() {
    if (opt->routes) {
      for (const auto& r : server::App::Routes()) std::printf("%s %s\n", r.method.c_str(), r.path.c_str());
      return;
    }
    // Signals are taken by one thread that stops the server cleanly.
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);
    auto app = OrExit(server::App::Create(opt->server), kExitFailure);
    for (const auto& p : app->restore_problems()) std::fprintf(stderr, "rulelab: not restored: %s\n", p.c_str());
    if (opt->demo && app->num_sessions() == 0) {
      auto demo = app->NewSession(OrExit(api::SessionRequestFromJson(api::Json::object())));
      if (!demo.ok()) std::fprintf(stderr, "rulelab: no demo session: %s\n", demo.error().message().c_str());
    }
    const int port = OrExit(app->Bind(), kExitFailure);
    std::printf("rulelab: dashboard at http://%s:%d/  (API at /api/v1, %zu sessions)\n", opt->server.host.c_str(), port,
                app->num_sessions());
    std::fflush(stdout);
    std::thread waiter([&app, signals]() {
      int sig = 0;
      sigwait(&signals, &sig);
      app->Stop();
    });
    app->Listen();
    // Wake the waiter if the server stopped on its own.
    pthread_kill(waiter.native_handle(), SIGTERM);
    waiter.join();
  });
}

}  // namespace rulelab::cli
