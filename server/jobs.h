// How a session's steps run: on the step pool, never on an HTTP thread. One step is run while
// the request waits (StepNow); more steps are a job (Start), which runs on its own and which a
// client follows and may cancel. Every step is published to the session's event stream
// ("step") and counted in the metrics; a job's end is published too ("job").
//
// A job's life cycle: queued → running → done | cancelled | failed. Jobs are stored (with the
// session's step count when they started) and their ids come from the store's counter, so an
// id is never reused; a job the server stopped under, or was killed during, is listed after
// the restart as "interrupted" with the steps it reached (the session's stored steps since its
// start: every step is committed before it counts).
// Thread-safe.
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "api/server_json.h"
#include "server/events.h"
#include "server/metrics.h"
#include "server/session.h"
#include "server/store.h"
#include "server/worker_pool.h"

namespace rulelab::server {

// A step job: `total` random steps of one session.
class Job {
 public:
  Job(std::string id, std::string session, int total, int64_t start_step)
      : id_(std::move(id)), session_(std::move(session)), total_(total), start_step_(start_step) {}
  const std::string& id() const { return id_; }
  // Asks the job to stop after the step in progress; it ends "cancelled".
  void Cancel() { cancel_ = true; }
  api::JobStatus Status() const;

 private:
  friend class Jobs;
  enum class State { kQueued, kRunning, kDone, kCancelled, kFailed, kInterrupted };
  StoredJob Stored() const;
  const std::string id_, session_;
  const int total_;
  const int64_t start_step_;
  std::atomic<int> done_{0};
  std::atomic<bool> cancel_{false};
  std::atomic<State> state_{State::kQueued};
  mutable std::mutex mu_;
  std::string error_;  // when failed; guarded by mu_
};

class Jobs {
 public:
  // The store, the pool, the hub and the metrics must outlive this.
  Jobs(Store& store, WorkerPool& pool, EventHub& events, Metrics& metrics)
      : store_(store), pool_(pool), events_(events), metrics_(metrics) {}

  // Lists the stored jobs; those left queued or running become "interrupted" at the step
  // `steps_of(session)` shows (-1: the session is gone; the stored count is kept).
  Status Restore(const std::function<int64_t(const std::string&)>& steps_of);

  // REQUIRES: the caller holds `s`'s step slot (Session::TryBeginStep); it is given back when
  // the step is done. Runs one step (`action`, or a random one) and waits for it.
  Result<HistoryRecord> StepNow(const std::shared_ptr<Session>& s, const std::optional<GroundAtom>& action);
  // REQUIRES: the step slot, as for StepNow; given back when the job ends, or at once when it
  // cannot be stored (then nothing started and no id is used up). Starts a job of `count`
  // random steps with the next id ("j<n>").
  Result<std::shared_ptr<Job>> Start(const std::shared_ptr<Session>& s, int count);
  std::shared_ptr<Job> Find(const std::string& id) const;
  // Runs `work` on the step pool and waits for it: work too slow for an HTTP thread that is
  // no step (a plan asked for without acting).
  void RunNow(const std::function<void()>& work);
  // Cancels every job and every job started later (the server stops).
  void CancelAll();

 private:
  void Run(const std::shared_ptr<Session>& s, const std::shared_ptr<Job>& job);
  void Published(const Session& s, const HistoryRecord& r);

  Store& store_;
  WorkerPool& pool_;
  EventHub& events_;
  Metrics& metrics_;
  std::atomic<bool> stopping_{false};
  mutable std::mutex mu_;  // guards the one below; held while a job's id is taken and stored
  std::map<std::string, std::shared_ptr<Job>> jobs_;
};

}  // namespace rulelab::server
