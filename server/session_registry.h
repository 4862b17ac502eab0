// The sessions a server holds: creating (and persisting) them, finding and deleting them, and
// restoring every stored one when the server starts.
//
// Thread-safe. Sessions are shared: a request or a job keeps its session alive after it is
// deleted here.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "api/server_json.h"
#include "server/session.h"

namespace rulelab::server {

class SessionRegistry {
 public:
  // `store` must outlive the registry.
  SessionRegistry(Store& store, const ServerLimits& limits, std::string data_dir);

  // Rebuilds every stored session (Session::Restore). Sessions that cannot be rebuilt are left
  // out, each with the reason in `problems`; fails only when the store cannot be read.
  Status RestoreAll(std::vector<std::string>& problems);

  // Creates and persists a session with the next id ("s<n>"). Fails (kSemantic) at the limit of
  // sessions, or as Session::Create fails.
  Result<std::shared_ptr<Session>> Create(const api::SessionRequest& request);
  std::shared_ptr<Session> Find(const std::string& id) const;
  // REQUIRES: the caller holds the session's step slot (no job is stepping it). Deletes it from
  // the store and from here; on an error nothing changed.
  Status Delete(const std::shared_ptr<Session>& s);
  std::vector<std::shared_ptr<Session>> All() const;  // in id order
  size_t size() const;

 private:
  SessionEnvironment Environment() const;

  Store& store_;
  const ServerLimits limits_;
  const std::string data_dir_;
  mutable std::mutex mu_;  // guards the two below
  std::map<std::string, std::shared_ptr<Session>> sessions_;
  uint64_t next_ = 1;
};

// What GET /api/v1/sessions/{id} shows of a session. REQUIRES: `s` outlives the summary (it
// points to the session's request).
api::SessionSummary Summary(const Session& s);

}  // namespace rulelab::server
