// The limits of the server's connections (server/connections.h has what each one means).
#pragma once

#include <cstddef>

namespace rulelab::server {

struct ConnectionLimits {
  int header_timeout_ms = 10000;  // a request's whole head, from its first byte
  int body_timeout_ms = 30000;    // its body, from the end of the head
  int idle_timeout_ms = 5000;     // a keep-alive connection between requests
  int write_timeout_ms = 10000;   // each write of a response (a client that does not read)
  size_t max_header_count = 100;
  size_t max_header_bytes = 64 * 1024;  // request line and headers
  size_t max_body_bytes = 8u << 20;
  size_t max_connections = 900;   // open sockets (kept below FD_SETSIZE, see connections.cpp)
  size_t request_workers = 16;    // threads for requests
  size_t stream_workers = 256;    // threads for event streams (at most this many streams)
};

}  // namespace rulelab::server
