#include "server/static_files.h"

#include <filesystem>

namespace rulelab::server {

namespace fs = std::filesystem;

namespace {

std::string ContentType(const fs::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".txt" || ext == ".md") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

}  // namespace

Result<StaticFile> ResolveStatic(const std::string& web_dir, const std::string& request_path) {
  const Error refused = Error::NotFound("no such file");
  if (request_path.empty() || request_path[0] != '/') return refused;
  std::string rel = request_path.substr(1);
  if (rel.empty() || rel.back() == '/') rel += "index.html";
  if (rel.find('\0') != std::string::npos || rel.find('\\') != std::string::npos || rel[0] == '/') return refused;
  for (const auto& part : fs::path(rel)) {
    if (part == ".." || part == ".") return refused;
  }
  std::error_code ec;
  const fs::path root = fs::canonical(web_dir, ec);
  if (ec) return refused;
  const fs::path file = fs::weakly_canonical(root / rel, ec);
  if (ec) return refused;
  // Inside the root: the canonical path starts with the root and a separator.
  const std::string r = root.string(), f = file.string();
  if (f.size() <= r.size() || f.compare(0, r.size(), r) != 0 || f[r.size()] != '/') return refused;
  if (!fs::is_regular_file(file, ec)) return refused;
  return StaticFile{f, ContentType(file)};
}

}  // namespace rulelab::server
