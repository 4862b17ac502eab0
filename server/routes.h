// The route table: every URL the server answers and the handler that answers it. Registration
// (App), `rulelab serve --routes` (App::Routes), the metrics' route labels and the contract
// test against api/openapi.yaml (tests/server) all read this one list; nothing else registers
// a route.
#pragma once

#include <string>
#include <vector>

#include "server/handlers.h"

namespace rulelab::server {

enum class RouteKind {
  kApi,       // in the contract; counted in the metrics under its path
  kUncounted, // in the contract, not counted (GET /metrics: a scrape would count itself)
  kFallback,  // not in the contract: `path` is a regular expression tried after every route
};

struct Route {
  const char* method;  // "GET", "POST", "DELETE", "PATCH"
  const char* path;    // the contract's template, e.g. "/api/v1/sessions/{id}"
  Handler handler;
  RouteKind kind = RouteKind::kApi;
};

// In the order they are registered (and matched).
const std::vector<Route>& RouteTable();

// The regular expression httplib matches a route by: a template's "{id}" becomes an id
// ([A-Za-z0-9_-]{1,64}, the handler's req.matches[1]) and '.' is literal; a fallback's path is
// already one.
std::string RouteRegex(const Route& r);

}  // namespace rulelab::server
