// The server's persistence: one SQLite database in WAL mode.
//
// Every completed step is one transaction, so after a crash (even kill -9) the database holds
// every step that was answered, and nothing half-written. What is stored per session:
//   sessions   the creation request (config JSON) and a deleted flag
//   steps      per step: the experience, the history record, the agent's generator state
//   snapshots  every few steps, the learner's whole state (api/learner_json.h), so that a
//              restart replays only the steps since the last snapshot
// and per experiment its spec, status and results.
//
// Thread-safe: one connection guarded by a mutex (SQLite serialises writers anyway).
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/result.h"

struct sqlite3;

namespace rulelab::server {

struct StoredStep {
  int64_t step = 0;            // 1-based
  std::string action;          // e.g. "grab(61)"
  std::string experience;      // JSON
  std::string record;          // JSON: the history record
  std::string agent_rng;       // JSON array: the random agent's generator state after the step
};

struct StoredSession {
  std::string id;
  std::string config;          // JSON: the creation request, with defaults filled in
  double created = 0;          // seconds since the epoch
};

struct StoredExperiment {
  std::string id;
  std::string spec;            // JSON
  std::string status;          // "running", "done", "cancelled", "failed"
  std::string summary;         // JSON, when done
  std::string csv;             // steps.csv, when done
  std::string error;           // when failed
  double created = 0;
};

class Store {
 public:
  // Opens (creating if needed) the database at `path` (":memory:" for none).
  static Result<std::unique_ptr<Store>> Open(const std::string& path);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  Status CreateSession(const StoredSession& s);
  Status DeleteSession(const std::string& id);
  Result<std::vector<StoredSession>> Sessions();

  // Appends a step and, when `learner_snapshot` is set, the learner's state after it: in one
  // transaction.
  Status AppendStep(const std::string& session, const StoredStep& step,
                    const std::optional<std::string>& learner_snapshot);
  Result<std::vector<StoredStep>> Steps(const std::string& session, int64_t after = 0);
  // The latest snapshot: its step and the learner JSON; nullopt when there is none.
  Result<std::optional<std::pair<int64_t, std::string>>> LatestSnapshot(const std::string& session);

  Status SaveExperiment(const StoredExperiment& e);  // insert or replace
  Result<std::vector<StoredExperiment>> Experiments();
  Status DeleteExperiment(const std::string& id);

 private:
  explicit Store(sqlite3* db) : db_(db) {}
  Status Exec(const std::string& sql);
  std::mutex mutex_;
  sqlite3* db_;
};

}  // namespace rulelab::server
