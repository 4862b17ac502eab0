#include "server/jobs.h"

#include <algorithm>
#include <future>

namespace rulelab::server {

namespace {
const char* kStates[] = {"queued", "running", "done", "cancelled", "failed", "interrupted"};
}  // namespace

StoredJob Job::Stored() const {
  StoredJob j{id_, session_, total_, start_step_, kStates[static_cast<int>(state_.load())], done_.load(), ""};
  std::lock_guard<std::mutex> lock(mu_);
  j.error = error_;
  return j;
}

Status Jobs::Restore(const std::function<int64_t(const std::string&)>& steps_of) {
  RULELAB_ASSIGN_OR_RETURN(auto stored, store_.Jobs());
  std::lock_guard<std::mutex> lock(mu_);
  for (const StoredJob& sj : stored) {
    auto job = std::make_shared<Job>(sj.id, sj.session, sj.steps, sj.start_step);
    int state = 0;
    while (state < 6 && sj.state != kStates[state]) ++state;
    job->done_ = sj.done;
    if (state >= 6 || state <= static_cast<int>(Job::State::kRunning)) {
      job->state_ = Job::State::kInterrupted;
      if (const int64_t steps = steps_of(sj.session); steps >= 0) {
        job->done_ = static_cast<int>(std::clamp<int64_t>(steps - sj.start_step, 0, sj.steps));
      }
    } else {
      job->state_ = static_cast<Job::State>(state);
      job->error_ = sj.error;
    }
    jobs_[sj.id] = job;
  }
  return Status::Ok();
}

api::JobStatus Job::Status() const {
  api::JobStatus s{id_, session_, total_, done_.load(), kStates[static_cast<int>(state_.load())], ""};
  std::lock_guard<std::mutex> lock(mu_);
  s.error = error_;
  return s;
}

void Jobs::Published(const Session& s, const HistoryRecord& r) {
  metrics_.Step(r.learn_seconds);
  events_.Publish("session:" + s.id(), "step", api::HistoryRecordText(r));
}

Result<HistoryRecord> Jobs::StepNow(const std::shared_ptr<Session>& s, const std::optional<GroundAtom>& action) {
  auto promise = std::make_shared<std::promise<Result<HistoryRecord>>>();
  auto future = promise->get_future();
  pool_.Submit([this, s, action, promise] {
    auto r = s->Step(action);
    if (r.ok()) Published(*s, r.value());
    s->EndStep();
    promise->set_value(std::move(r));
  });
  return future.get();
}

void Jobs::RunNow(const std::function<void()>& work) {
  auto done = std::make_shared<std::promise<void>>();
  auto future = done->get_future();
  pool_.Submit([work, done] {
    work();
    done->set_value();
  });
  future.get();
}

Result<std::shared_ptr<Job>> Jobs::Start(const std::shared_ptr<Session>& s, int count) {
  std::shared_ptr<Job> job;
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto n = store_.NextId("job");
    Status stored = n.ok() ? Status::Ok() : Status(n.error());
    if (n.ok()) {
      job = std::make_shared<Job>("j" + std::to_string(n.value()), s->id(), count, s->steps());
      stored = store_.CreateJob(job->Stored(), n.value());
    }
    if (!stored.ok()) {
      s->EndStep();
      return stored.error();
    }
    jobs_[job->id()] = job;
  }
  pool_.Submit([this, s, job] { Run(s, job); });
  return job;
}

void Jobs::Run(const std::shared_ptr<Session>& s, const std::shared_ptr<Job>& job) {
  job->state_ = Job::State::kRunning;
  for (int i = 0; i < job->total_; ++i) {
    if (stopping_) {  // the server stops under it: as after a kill, it ends where it got to
      job->state_ = Job::State::kInterrupted;
      break;
    }
    if (job->cancel_) {
      job->state_ = Job::State::kCancelled;
      break;
    }
    auto r = s->Step(std::nullopt);
    if (!r.ok()) {
      std::lock_guard<std::mutex> lock(job->mu_);
      job->error_ = r.error().message();
      job->state_ = Job::State::kFailed;
      break;
    }
    job->done_ = i + 1;
    Published(*s, r.value());
  }
  if (job->state_ == Job::State::kRunning) job->state_ = Job::State::kDone;
  // Every step it counts is committed already; were its end not stored, a restart lists it as
  // interrupted at the same step.
  (void)store_.UpdateJob(job->Stored());
  s->EndStep();
  events_.Publish("session:" + s->id(), "job", api::JobText(job->Status()));
}

std::shared_ptr<Job> Jobs::Find(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = jobs_.find(id);
  return it == jobs_.end() ? nullptr : it->second;
}

void Jobs::CancelAll() {
  stopping_ = true;
  std::lock_guard<std::mutex> lock(mu_);
  for (auto& [id, j] : jobs_) j->Cancel();
}

}  // namespace rulelab::server
