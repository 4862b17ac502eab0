// The server as a module (engine/core/module.h): `rulelab serve` opens librulelab_server.so,
// which holds the HTTP service with cpp-httplib (and through it OpenSSL and brotli) and SQLite,
// so that every other command starts without them. The rulelab program parses the command
// line into a ServeCommand and calls the module's one entry point with it.
#pragma once

#include "engine/core/module.h"
#include "engine/core/result.h"
#include "server/app.h"

namespace rulelab::server {

inline constexpr ModuleSpec kServerModule{"server", "librulelab_server.so", "RULELAB_SERVER_MODULE",
                                          "rulelab_server_module"};

// What `rulelab serve` was asked for.
struct ServeCommand {
  ServerOptions server;
  bool demo = false;    // create the demo session when the server has none
  bool routes = false;  // print the API's routes and return, serving nothing
};

}  // namespace rulelab::server

// The module's entry point (server/module_entry.cpp), besides rulelab_module_build: runs the
// command until the server stops (SIGINT or SIGTERM stop it cleanly; they are blocked in the
// calling thread, and its threads inherit that) and writes to *status Ok, or why the server
// could not start. Prints the dashboard's address on stdout, restore problems on stderr.
// REQUIRES: command != nullptr, status != nullptr, no other thread of the process started yet
// (the signal mask must be in place before the server's threads exist).
extern "C" void rulelab_server_module_serve(const rulelab::server::ServeCommand* command, rulelab::Status* status);
