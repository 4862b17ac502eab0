// Serving the dashboard's static files without ever leaving the web directory.
#pragma once

#include <string>

#include "engine/core/result.h"

namespace rulelab::server {

struct StaticFile {
  std::string path;          // an existing regular file inside the web directory
  std::string content_type;
};

// Maps a request path ("/", "/app.js", "/vendor/uPlot.iife.min.js") to a file under `web_dir`.
// Refuses (kNotFound) anything that is not a plain relative path inside it: ".." segments,
// backslashes, NUL bytes, and paths whose canonical form (symbolic links resolved) lies
// outside the directory. httplib has already percent-decoded the path, so "%2e%2e" arrives
// as ".." and is refused too.
Result<StaticFile> ResolveStatic(const std::string& web_dir, const std::string& request_path);

}  // namespace rulelab::server
