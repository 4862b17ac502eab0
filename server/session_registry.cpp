#include "server/session_registry.h"

#include <chrono>
#include <cstdlib>

namespace rulelab::server {

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

SessionRegistry::SessionRegistry(Store& store, const ServerLimits& limits, std::string data_dir)
    : store_(store), limits_(limits), data_dir_(std::move(data_dir)) {}

SessionEnvironment SessionRegistry::Environment() const { return {&store_, limits_, data_dir_}; }

Status SessionRegistry::RestoreAll(std::vector<std::string>& problems) {
  RULELAB_ASSIGN_OR_RETURN(auto stored, store_.Sessions());
  for (const StoredSession& ss : stored) {
    const uint64_t n = std::strtoull(ss.id.c_str() + 1, nullptr, 10);
    {
      std::lock_guard<std::mutex> lock(mu_);
      next_ = std::max(next_, n + 1);
    }
    auto request = api::SessionRequestFromBody(ss.config);
    if (!request.ok()) {
      problems.push_back(ss.id + ": " + request.error().message());
      continue;
    }
    auto session = Session::Create(ss.id, request.value(), ss.created, Environment());
    if (!session.ok()) {
      problems.push_back(ss.id + ": " + session.error().message());
      continue;
    }
    RULELAB_ASSIGN_OR_RETURN(auto snapshot, store_.LatestSnapshot(ss.id));
    RULELAB_ASSIGN_OR_RETURN(auto steps, store_.Steps(ss.id));
    if (Status s = session.value()->Restore(steps, snapshot); !s.ok()) {
      problems.push_back(ss.id + ": " + s.error().message());
      continue;
    }
    std::lock_guard<std::mutex> lock(mu_);
    sessions_[ss.id] = std::move(session).value();
  }
  return Status::Ok();
}

Result<std::shared_ptr<Session>> SessionRegistry::Create(const api::SessionRequest& request) {
  std::string id;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (sessions_.size() >= limits_.max_sessions) {
      return Error(ErrorCode::kSemantic, "the server holds " + std::to_string(limits_.max_sessions) +
                                             " sessions, its limit; delete one first");
    }
    id = "s" + std::to_string(next_++);
  }
  const double created = Now();
  RULELAB_ASSIGN_OR_RETURN(std::unique_ptr<Session> session, Session::Create(id, request, created, Environment()));
  RULELAB_RETURN_IF_ERROR(store_.CreateSession({id, api::SessionRequestText(request), created}));
  std::shared_ptr<Session> s = std::move(session);
  std::lock_guard<std::mutex> lock(mu_);
  sessions_[id] = s;
  return s;
}

std::shared_ptr<Session> SessionRegistry::Find(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = sessions_.find(id);
  return it == sessions_.end() ? nullptr : it->second;
}

Status SessionRegistry::Delete(const std::shared_ptr<Session>& s) {
  RULELAB_RETURN_IF_ERROR(store_.DeleteSession(s->id()));
  std::lock_guard<std::mutex> lock(mu_);
  sessions_.erase(s->id());
  return Status::Ok();
}

std::vector<std::shared_ptr<Session>> SessionRegistry::All() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<std::shared_ptr<Session>> all;
  for (const auto& [id, s] : sessions_) all.push_back(s);
  return all;
}

size_t SessionRegistry::size() const {
  std::lock_guard<std::mutex> lock(mu_);
  return sessions_.size();
}

api::SessionSummary Summary(const Session& s) {
  api::SessionSummary summary;
  summary.id = s.id();
  summary.created = s.created();
  summary.request = &s.request();
  summary.steps = s.steps();
  summary.busy = s.busy();
  summary.has_world = s.has_world();
  summary.steps_left = s.StepsLeft();
  summary.failed = s.failed();
  summary.last_step = s.LastStep();
  return summary;
}

}  // namespace rulelab::server
