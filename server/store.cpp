#include "server/store.h"

#include <sqlite3.h>

namespace rulelab::server {

namespace {

// A prepared statement, finalised on destruction.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) { ok_ = sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) == SQLITE_OK; }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  bool ok() const { return ok_; }
  Statement& Bind(int i, const std::string& s) {
    sqlite3_bind_text(stmt_, i, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& Bind(int i, int64_t x) {
    sqlite3_bind_int64(stmt_, i, x);
    return *this;
  }
  Statement& Bind(int i, double x) {
    sqlite3_bind_double(stmt_, i, x);
    return *this;
  }
  int Step() { return sqlite3_step(stmt_); }
  std::string Text(int col) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
    return p ? std::string(p, static_cast<size_t>(sqlite3_column_bytes(stmt_, col))) : std::string();
  }
  int64_t Int(int col) const { return sqlite3_column_int64(stmt_, col); }
  double Real(int col) const { return sqlite3_column_double(stmt_, col); }

 private:
  sqlite3_stmt* stmt_ = nullptr;
  bool ok_ = false;
};

Error DbError(sqlite3* db, const std::string& what) {
  return Error::Io("database: " + what + ": " + sqlite3_errmsg(db));
}

constexpr const char* kSchema = R"sql(
  PRAGMA journal_mode = WAL;
  PRAGMA synchronous = NORMAL;
  PRAGMA foreign_keys = ON;
  CREATE TABLE IF NOT EXISTS sessions (
    id TEXT PRIMARY KEY, config TEXT NOT NULL, created REAL NOT NULL, deleted INTEGER NOT NULL DEFAULT 0);
  CREATE TABLE IF NOT EXISTS steps (
    session TEXT NOT NULL REFERENCES sessions(id), step INTEGER NOT NULL, action TEXT NOT NULL,
    experience TEXT NOT NULL, record TEXT NOT NULL, agent_rng TEXT NOT NULL, PRIMARY KEY (session, step));
  CREATE TABLE IF NOT EXISTS snapshots (
    session TEXT NOT NULL REFERENCES sessions(id), step INTEGER NOT NULL, learner TEXT NOT NULL,
    PRIMARY KEY (session, step));
  CREATE TABLE IF NOT EXISTS experiments (
    id TEXT PRIMARY KEY, spec TEXT NOT NULL, status TEXT NOT NULL, summary TEXT NOT NULL,
    csv TEXT NOT NULL, error TEXT NOT NULL, created REAL NOT NULL);
)sql";

}  // namespace

Result<std::unique_ptr<Store>> Store::Open(const std::string& path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX, nullptr) !=
      SQLITE_OK) {
    Error e = Error::Io("cannot open database '" + path + "': " + (db ? sqlite3_errmsg(db) : "out of memory"));
    sqlite3_close(db);
    return e;
  }
  sqlite3_busy_timeout(db, 5000);
  std::unique_ptr<Store> store(new Store(db));
  RULELAB_RETURN_IF_ERROR(store->Exec(kSchema));
  return store;
}

Store::~Store() { sqlite3_close(db_); }

Status Store::Exec(const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    Error e = Error::Io(std::string("database: ") + (message ? message : "error"));
    sqlite3_free(message);
    return e;
  }
  return Status::Ok();
}

Status Store::CreateSession(const StoredSession& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement st(db_, "INSERT INTO sessions (id, config, created) VALUES (?, ?, ?)");
  if (!st.ok() || st.Bind(1, s.id).Bind(2, s.config).Bind(3, s.created).Step() != SQLITE_DONE) {
    return DbError(db_, "create session");
  }
  return Status::Ok();
}

Status Store::DeleteSession(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  RULELAB_RETURN_IF_ERROR(Exec("BEGIN IMMEDIATE"));
  const char* statements[] = {"DELETE FROM steps WHERE session = ?", "DELETE FROM snapshots WHERE session = ?",
                              "UPDATE sessions SET deleted = 1 WHERE id = ?"};
  for (const char* sql : statements) {
    Statement st(db_, sql);
    if (!st.ok() || st.Bind(1, id).Step() != SQLITE_DONE) {
      Error e = DbError(db_, "delete session");
      (void)Exec("ROLLBACK");
      return e;
    }
  }
  return Exec("COMMIT");
}

Result<std::vector<StoredSession>> Store::Sessions() {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement st(db_, "SELECT id, config, created FROM sessions WHERE deleted = 0 ORDER BY created, id");
  if (!st.ok()) return DbError(db_, "list sessions");
  std::vector<StoredSession> out;
  int rc;
  while ((rc = st.Step()) == SQLITE_ROW) out.push_back({st.Text(0), st.Text(1), st.Real(2)});
  if (rc != SQLITE_DONE) return DbError(db_, "list sessions");
  return out;
}

Status Store::AppendStep(const std::string& session, const StoredStep& s,
                         const std::optional<std::string>& learner_snapshot) {
  std::lock_guard<std::mutex> lock(mutex_);
  RULELAB_RETURN_IF_ERROR(Exec("BEGIN IMMEDIATE"));
  auto fail = [&](const char* what) {
    Error e = DbError(db_, what);
    (void)Exec("ROLLBACK");
    return e;
  };
  {
    Statement st(db_,
                 "INSERT INTO steps (session, step, action, experience, record, agent_rng) VALUES (?, ?, ?, ?, ?, ?)");
    if (!st.ok() || st.Bind(1, session).Bind(2, s.step).Bind(3, s.action).Bind(4, s.experience).Bind(5, s.record)
                            .Bind(6, s.agent_rng)
                            .Step() != SQLITE_DONE) {
      return Status(fail("append step"));
    }
  }
  if (learner_snapshot) {
    Statement st(db_, "INSERT OR REPLACE INTO snapshots (session, step, learner) VALUES (?, ?, ?)");
    if (!st.ok() || st.Bind(1, session).Bind(2, s.step).Bind(3, *learner_snapshot).Step() != SQLITE_DONE) {
      return Status(fail("save snapshot"));
    }
    // Older snapshots are not needed any more.
    Statement prune(db_, "DELETE FROM snapshots WHERE session = ? AND step < ?");
    if (!prune.ok() || prune.Bind(1, session).Bind(2, s.step).Step() != SQLITE_DONE) return Status(fail("prune"));
  }
  return Exec("COMMIT");
}

Result<std::vector<StoredStep>> Store::Steps(const std::string& session, int64_t after) {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement st(db_,
               "SELECT step, action, experience, record, agent_rng FROM steps WHERE session = ? AND step > ? "
               "ORDER BY step");
  if (!st.ok()) return DbError(db_, "read steps");
  st.Bind(1, session).Bind(2, after);
  std::vector<StoredStep> out;
  int rc;
  while ((rc = st.Step()) == SQLITE_ROW) out.push_back({st.Int(0), st.Text(1), st.Text(2), st.Text(3), st.Text(4)});
  if (rc != SQLITE_DONE) return DbError(db_, "read steps");
  return out;
}

Result<std::optional<std::pair<int64_t, std::string>>> Store::LatestSnapshot(const std::string& session) {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement st(db_, "SELECT step, learner FROM snapshots WHERE session = ? ORDER BY step DESC LIMIT 1");
  if (!st.ok()) return DbError(db_, "read snapshot");
  st.Bind(1, session);
  const int rc = st.Step();
  if (rc == SQLITE_DONE) return std::optional<std::pair<int64_t, std::string>>();
  if (rc != SQLITE_ROW) return DbError(db_, "read snapshot");
  return std::optional<std::pair<int64_t, std::string>>(std::pair{st.Int(0), st.Text(1)});
}

Status Store::SaveExperiment(const StoredExperiment& e) {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement st(db_,
               "INSERT OR REPLACE INTO experiments (id, spec, status, summary, csv, error, created) "
               "VALUES (?, ?, ?, ?, ?, ?, ?)");
  if (!st.ok() || st.Bind(1, e.id).Bind(2, e.spec).Bind(3, e.status).Bind(4, e.summary).Bind(5, e.csv)
                          .Bind(6, e.error)
                          .Bind(7, e.created)
                          .Step() != SQLITE_DONE) {
    return DbError(db_, "save experiment");
  }
  return Status::Ok();
}

Result<std::vector<StoredExperiment>> Store::Experiments() {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement st(db_, "SELECT id, spec, status, summary, csv, error, created FROM experiments ORDER BY created, id");
  if (!st.ok()) return DbError(db_, "list experiments");
  std::vector<StoredExperiment> out;
  int rc;
  while ((rc = st.Step()) == SQLITE_ROW) {
    out.push_back({st.Text(0), st.Text(1), st.Text(2), st.Text(3), st.Text(4), st.Text(5), st.Real(6)});
  }
  if (rc != SQLITE_DONE) return DbError(db_, "list experiments");
  return out;
}

Status Store::DeleteExperiment(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement st(db_, "DELETE FROM experiments WHERE id = ?");
  if (!st.ok() || st.Bind(1, id).Step() != SQLITE_DONE) return DbError(db_, "delete experiment");
  return Status::Ok();
}

}  // namespace rulelab::server
