// The sessions a server holds: creating (and persisting) them, finding and deleting them, and
// restoring every stored one when the server starts.
//
// Thread-safe. Sessions are shared: a request or a job keeps its session alive after it is
// deleted here.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "api/server_json.h"
#include "server/session.h"

namespace rulelab::server {

// Ids ("s10", "j2", "e7": a letter and a number without leading zeros) in the order of their
// numbers: s1, s2, s10.
struct IdOrder {
  bool operator()(const std::string& a, const std::string& b) const {
    return a.size() != b.size() ? a.size() < b.size() : a < b;
  }
};

// True for Create's error at the limit of sessions (the contract's 409).
bool IsSessionLimit(const Error& e);

class SessionRegistry {
 public:
  // `store` must outlive the registry.
  SessionRegistry(Store& store, const ServerLimits& limits, std::string data_dir);

  // Rebuilds every stored session (Session::Restore). Sessions that cannot be rebuilt are kept
  // as damaged (listed, counted, deletable; Damaged()), each with the reason also in
  // `problems`; fails only when the store cannot be read.
  Status RestoreAll(std::vector<std::string>& problems);

  // Creates and persists a session with the next id ("s<n>", from the store's counter, so never
  // one used before). Fails at the limit of sessions (LimitReached), as Session::Create fails,
  // or when the store cannot save it; a failed create uses no id up. Creates are serialised.
  Result<std::shared_ptr<Session>> Create(const api::SessionRequest& request);
  // A session whose last step could not be saved (Session::failed) has moved on in memory past
  // its store: this rebuilds it from the store, as a restart would, and puts the fresh one in
  // its place. REQUIRES: the caller holds `s`'s step slot (it is never given back: `s` is
  // retired). Fails when the store cannot be read.
  Result<std::shared_ptr<Session>> Reload(const std::shared_ptr<Session>& s);
  std::shared_ptr<Session> Find(const std::string& id) const;
  // REQUIRES: the caller holds the session's step slot (no job is stepping it). Deletes it from
  // the store and from here; on an error nothing changed.
  Status Delete(const std::shared_ptr<Session>& s);
  std::vector<std::shared_ptr<Session>> All() const;  // in number order (s1, s2, s10)
  // Sessions, damaged ones included, in number order. The summaries point into the sessions
  // put in `*alive`, which must outlive them.
  std::vector<api::SessionSummary> Summaries(std::vector<std::shared_ptr<Session>>* alive) const;
  // Why the stored session `id` could not be restored, or nullopt when it is not damaged.
  std::optional<std::string> Damaged(const std::string& id) const;
  // Deletes a damaged session from the store and from here.
  Status DeleteDamaged(const std::string& id);
  size_t size() const;  // damaged sessions included
  // A session's tags and notes (empty for none), and their replacement (stored first; on an
  // error nothing changed). Loaded from the store by RestoreAll.
  api::SessionNotes Notes(const std::string& id) const;
  Status SetNotes(const std::string& id, const api::SessionNotes& notes);

 private:
  SessionEnvironment Environment() const;
  Result<std::unique_ptr<Session>> Rebuild(const StoredSession& ss);

  Store& store_;
  const ServerLimits limits_;
  const std::string data_dir_;
  std::mutex create_mu_;   // one create at a time: the id is taken when its row is stored
  mutable std::mutex mu_;  // guards the one below
  std::map<std::string, std::shared_ptr<Session>, IdOrder> sessions_;
  std::map<std::string, std::pair<double, std::string>, IdOrder> damaged_;  // created, why
  std::map<std::string, api::SessionNotes, IdOrder> notes_;
};

// What GET /api/v1/sessions/{id} shows of a session. REQUIRES: `s` outlives the summary (it
// points to the session's request).
api::SessionSummary Summary(const Session& s);

}  // namespace rulelab::server
