// How a session's steps run: on the step pool, never on an HTTP thread. One step is run while
// the request waits (StepNow); more steps are a job (Start), which runs on its own and which a
// client follows and may cancel. Every step is published to the session's event stream
// ("step") and counted in the metrics; a job's end is published too ("job").
//
// A job's life cycle: queued → running → done | cancelled | failed.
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
#include "server/worker_pool.h"

namespace rulelab::server {

// A step job: `total` random steps of one session.
class Job {
 public:
  Job(std::string id, std::string session, int total) : id_(std::move(id)), session_(std::move(session)), total_(total) {}
  const std::string& id() const { return id_; }
  // Asks the job to stop after the step in progress; it ends "cancelled".
  void Cancel() { cancel_ = true; }
  api::JobStatus Status() const;

 private:
  friend class Jobs;
  enum class State { kQueued, kRunning, kDone, kCancelled, kFailed };
  const std::string id_, session_;
  const int total_;
  std::atomic<int> done_{0};
  std::atomic<bool> cancel_{false};
  std::atomic<State> state_{State::kQueued};
  mutable std::mutex mu_;
  std::string error_;  // when failed; guarded by mu_
};

class Jobs {
 public:
  // The pool, the hub and the metrics must outlive this.
  Jobs(WorkerPool& pool, EventHub& events, Metrics& metrics) : pool_(pool), events_(events), metrics_(metrics) {}

  // REQUIRES: the caller holds `s`'s step slot (Session::TryBeginStep); it is given back when
  // the step is done. Runs one step (`action`, or a random one) and waits for it.
  Result<HistoryRecord> StepNow(const std::shared_ptr<Session>& s, const std::optional<GroundAtom>& action);
  // REQUIRES: the step slot, as for StepNow; given back when the job ends. Starts a job of
  // `count` random steps with the next id ("j<n>").
  std::shared_ptr<Job> Start(const std::shared_ptr<Session>& s, int count);
  std::shared_ptr<Job> Find(const std::string& id) const;
  // Runs `work` on the step pool and waits for it: work too slow for an HTTP thread that is
  // no step (a plan asked for without acting).
  void RunNow(const std::function<void()>& work);
  // Cancels every job and every job started later (the server stops).
  void CancelAll();

 private:
  void Run(const std::shared_ptr<Session>& s, const std::shared_ptr<Job>& job);
  void Published(const Session& s, const HistoryRecord& r);

  WorkerPool& pool_;
  EventHub& events_;
  Metrics& metrics_;
  std::atomic<bool> stopping_{false};
  mutable std::mutex mu_;  // guards the two below
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  uint64_t next_ = 1;
};

}  // namespace rulelab::server
