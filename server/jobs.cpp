#include "server/jobs.h"

#include <future>

namespace rulelab::server {

api::JobStatus Job::Status() const {
  static const char* kStates[] = {"queued", "running", "done", "cancelled", "failed"};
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

std::shared_ptr<Job> Jobs::Start(const std::shared_ptr<Session>& s, int count) {
  std::shared_ptr<Job> job;
  {
    std::lock_guard<std::mutex> lock(mu_);
    job = std::make_shared<Job>("j" + std::to_string(next_++), s->id(), count);
    jobs_[job->id()] = job;
  }
  pool_.Submit([this, s, job] { Run(s, job); });
  return job;
}

void Jobs::Run(const std::shared_ptr<Session>& s, const std::shared_ptr<Job>& job) {
  job->state_ = Job::State::kRunning;
  for (int i = 0; i < job->total_; ++i) {
    if (job->cancel_ || stopping_) {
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
