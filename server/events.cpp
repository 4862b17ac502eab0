#include "server/events.h"

#include <algorithm>
#include <chrono>

namespace rulelab::server {

namespace {
constexpr size_t kMaxPending = 1000;
}

bool EventHub::Subscription::Wait(int timeout_ms, std::string* out) {
  std::unique_lock<std::mutex> lock(mu);
  cv.wait_for(lock, std::chrono::milliseconds(timeout_ms), [this] { return closed || !queue.empty(); });
  // Events queued before a close are still delivered (a subject's "deleted").
  out->clear();
  while (!queue.empty()) {
    *out += queue.front();
    queue.pop_front();
  }
  return !closed;
}

void EventHub::set_max_subscribers(size_t n) {
  std::lock_guard<std::mutex> lock(mu_);
  max_subscribers_ = n;
}

std::shared_ptr<EventHub::Subscription> EventHub::Subscribe(const std::string& topic) {
  std::lock_guard<std::mutex> lock(mu_);
  if (count_ >= max_subscribers_) return nullptr;
  auto s = std::make_shared<Subscription>();
  s->closed = closed_;
  topics_[topic].push_back(s);
  ++count_;
  return s;
}

void EventHub::CloseTopic(const std::string& topic) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = topics_.find(topic);
  if (it == topics_.end()) return;
  for (auto& s : it->second) {
    {
      std::lock_guard<std::mutex> l(s->mu);
      s->closed = true;
    }
    s->cv.notify_all();
  }
}

void EventHub::Unsubscribe(const std::string& topic, const std::shared_ptr<Subscription>& s) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = topics_.find(topic);
  if (it == topics_.end()) return;
  count_ -= std::erase(it->second, s);
  if (it->second.empty()) topics_.erase(it);
}

void EventHub::Publish(const std::string& topic, const std::string& event, const std::string& data) {
  const std::string text = "event: " + event + "\ndata: " + data + "\n\n";
  std::vector<std::shared_ptr<Subscription>> subs;
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = topics_.find(topic);
    if (it == topics_.end()) return;
    subs = it->second;
  }
  for (const auto& s : subs) {
    {
      std::lock_guard<std::mutex> lock(s->mu);
      s->queue.push_back(text);
      while (s->queue.size() > kMaxPending) s->queue.pop_front();
    }
    s->cv.notify_one();
  }
}

void EventHub::Close() {
  std::lock_guard<std::mutex> lock(mu_);
  closed_ = true;
  for (auto& [topic, subs] : topics_) {
    for (auto& s : subs) {
      {
        std::lock_guard<std::mutex> l(s->mu);
        s->closed = true;
      }
      s->cv.notify_all();
    }
  }
}

size_t EventHub::subscribers() const {
  std::lock_guard<std::mutex> lock(mu_);
  return count_;
}

}  // namespace rulelab::server
