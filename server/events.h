// Server-Sent Events: topics ("session:<id>", "experiment:<id>") with subscribers, each of
// which has a bounded queue that an HTTP connection drains. Publishing never blocks.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace rulelab::server {

class EventHub {
 public:
  class Subscription {
   public:
    // Waits up to `timeout_ms` for events; returns them as SSE text (possibly empty). Returns
    // false when the hub is closing.
    bool Wait(int timeout_ms, std::string* out);

   private:
    friend class EventHub;
    std::mutex mu;
    std::condition_variable cv;
    std::deque<std::string> queue;
    bool closed = false;
  };

  // At most `n` subscriptions at a time (each open stream holds an HTTP worker).
  void set_max_subscribers(size_t n);
  // Every event of `topic` from now on is queued for the subscription (the oldest are dropped
  // beyond 1000 pending events: a slow client loses events, the server does not stall).
  // nullptr when the hub holds its maximum of subscriptions.
  std::shared_ptr<Subscription> Subscribe(const std::string& topic);
  void Unsubscribe(const std::string& topic, const std::shared_ptr<Subscription>& s);
  // `data` is one line of JSON.
  void Publish(const std::string& topic, const std::string& event, const std::string& data);
  // Closes the subscriptions of `topic` after the events already queued (its subject was
  // deleted: the streams send what they have, then end).
  void CloseTopic(const std::string& topic);
  // Wakes and closes every subscription (server shutdown).
  void Close();
  size_t subscribers() const;

 private:
  mutable std::mutex mu_;
  std::map<std::string, std::vector<std::shared_ptr<Subscription>>> topics_;
  bool closed_ = false;
  size_t max_subscribers_ = SIZE_MAX;
  size_t count_ = 0;
};

}  // namespace rulelab::server
