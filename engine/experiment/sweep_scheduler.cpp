#include "engine/experiment/sweep_scheduler.h"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <thread>

namespace rulelab {

namespace {

std::string PairHeader(SweepPair p) { return std::to_string(p.cell) + " " + std::to_string(p.run); }

std::string PairName(SweepPair p) { return "cell " + std::to_string(p.cell) + ", run " + std::to_string(p.run); }

// "<cell> <run>" then, optionally, a newline and the rest.
bool ParsePair(const std::string& bytes, SweepPair& pair, std::string* rest) {
  const size_t eol = bytes.find('\n');
  const std::string head = bytes.substr(0, eol);
  char extra = 0;
  if (std::sscanf(head.c_str(), "%d %d%c", &pair.cell, &pair.run, &extra) != 2) return false;
  if (rest) *rest = eol == std::string::npos ? std::string() : bytes.substr(eol + 1);
  return true;
}

}  // namespace

Result<SweepTally> CoordinateSweep(const std::vector<SweepPair>& todo, int local_jobs, const SweepPairRunner& run,
                                   const SweepPairSink& sink, Messenger* messenger) {
  const int ranks = messenger ? messenger->size() : 1;
  if (local_jobs < 1 && ranks < 2) local_jobs = 1;
  struct Completed {
    SweepPair pair;
    Result<std::string> text;
  };
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<SweepPair> pending(todo.begin(), todo.end());
  std::deque<Completed> completed;
  bool stopping = false;
  int local_alive = local_jobs;

  auto local_worker = [&]() {
    std::unique_lock<std::mutex> lock(mutex);
    while (!stopping && !pending.empty()) {
      const SweepPair pair = pending.front();
      pending.pop_front();
      lock.unlock();
      Result<std::string> text = run(pair);
      lock.lock();
      completed.push_back({pair, std::move(text)});
      changed.notify_all();
    }
    --local_alive;
    changed.notify_all();
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < local_jobs; ++j) threads.emplace_back(local_worker);

  SweepTally tally;
  std::optional<Error> failure;
  int remote_in_flight = 0;
  // Per worker rank: pairs handed out and not yet back, and requests not yet answered.
  std::vector<int> in_flight(static_cast<size_t>(ranks), 0), wants(static_cast<size_t>(ranks), 0);
  const size_t workers = static_cast<size_t>(ranks - 1) + static_cast<size_t>(local_jobs);
  auto fail = [&](Error e) {
    if (!failure) failure = std::move(e);
    std::lock_guard<std::mutex> lock(mutex);
    stopping = true;
    pending.clear();
  };
  auto take = [&]() -> std::optional<SweepPair> {
    std::lock_guard<std::mutex> lock(mutex);
    if (stopping || pending.empty()) return std::nullopt;
    const SweepPair pair = pending.front();
    pending.pop_front();
    return pair;
  };
  auto give = [&](SweepPair pair, const std::string& text, bool remote) {
    if (failure) return;  // after a failure nothing more is stored
    if (Status s = sink(pair, text); !s.ok()) return fail(s.error());
    ++tally.pairs;
    if (remote) ++tally.remote_pairs;
  };

  while (true) {
    bool progressed = false;
    std::deque<Completed> mine;
    {
      std::lock_guard<std::mutex> lock(mutex);
      mine.swap(completed);
    }
    for (Completed& c : mine) {
      progressed = true;
      if (c.text.ok()) {
        give(c.pair, c.text.value(), false);
      } else {
        fail(c.text.error().WithContext(PairName(c.pair)));
      }
    }
    if (messenger && ranks > 1) {
      while (true) {
        auto polled = messenger->Poll();
        if (!polled.ok()) {
          fail(polled.error());
          break;
        }
        if (!polled.value()) break;
        progressed = true;
        const Messenger::Message& m = *polled.value();
        SweepPair pair;
        std::string rest;
        if (m.tag == kSweepResultTag || m.tag == kSweepFailedTag) {
          if (!ParsePair(m.bytes, pair, &rest)) {
            fail(Error::Internal("rank " + std::to_string(m.from) + " sent a result without its pair"));
            continue;
          }
          --remote_in_flight;
          --in_flight[static_cast<size_t>(m.from)];
          if (m.tag == kSweepResultTag) {
            give(pair, rest, true);
          } else {
            fail(Error::Internal("rank " + std::to_string(m.from) + ", " + PairName(pair) + ": " + rest));
          }
        } else if (m.tag != kSweepReadyTag) {
          fail(Error::Internal("rank " + std::to_string(m.from) + " sent an unexpected message (tag " +
                               std::to_string(m.tag) + ")"));
          continue;
        }
        ++wants[static_cast<size_t>(m.from)];  // kReady and kResult each ask for a pair
      }
      // Answer what can be answered: a worker holds up to two pairs (the one it runs and the
      // next, so that it never waits for the round trip), except near the end, where a second
      // pair would wait behind the first while another worker is idle. Once all are handed
      // out, the requests stay unanswered (the worker waits for kStop).
      for (int w = 1; w < ranks && !failure; ++w) {
        const size_t i = static_cast<size_t>(w);
        while (wants[i] > 0) {
          {
            std::lock_guard<std::mutex> lock(mutex);
            if (stopping || pending.empty() || (in_flight[i] > 0 && pending.size() <= workers)) break;
          }
          const auto next = take();
          if (!next) break;
          if (Status s = messenger->Send(w, kSweepAssignTag, PairHeader(*next)); !s.ok()) {
            fail(s.error());
            break;
          }
          --wants[i];
          ++in_flight[i];
          ++remote_in_flight;
        }
      }
    }
    std::unique_lock<std::mutex> lock(mutex);
    const bool locals_done = local_alive == 0 && completed.empty();
    if (locals_done && (failure || (pending.empty() && remote_in_flight == 0))) break;
    if (!progressed) {
      // Woken by a local result or a thread's end at once; otherwise the messenger is polled
      // again within 1 ms. (Not "until no thread is alive": with --jobs 0 that holds from the
      // start, and rank 0 would spin.)
      const int alive = local_alive;
      changed.wait_for(lock, std::chrono::milliseconds(messenger && ranks > 1 ? 1 : 100),
                       [&]() { return !completed.empty() || local_alive != alive; });
    }
  }
  for (auto& t : threads) t.join();
  if (failure) return *failure;
  for (int r = 1; r < ranks; ++r) RULELAB_RETURN_IF_ERROR(messenger->Send(r, kSweepStopTag, ""));
  return tally;
}

Status WorkSweep(Messenger& messenger, const SweepPairRunner& run) {
  // Two requests: the pair to run and the next (CoordinateSweep says when it sends the second).
  RULELAB_RETURN_IF_ERROR(messenger.Send(0, kSweepReadyTag, ""));
  RULELAB_RETURN_IF_ERROR(messenger.Send(0, kSweepReadyTag, ""));
  std::deque<SweepPair> assigned;
  auto take = [&](const Messenger::Message& m) -> Result<bool> {  // false: kStop
    if (m.tag == kSweepStopTag) return false;
    SweepPair pair;
    if (m.tag != kSweepAssignTag || !ParsePair(m.bytes, pair, nullptr)) {
      return Error::Internal("rank 0 sent an unexpected message (tag " + std::to_string(m.tag) + ")");
    }
    assigned.push_back(pair);
    return true;
  };
  bool stopped = false;
  while (true) {
    // What has arrived, without waiting; then wait only when there is nothing to run.
    while (!stopped) {
      RULELAB_ASSIGN_OR_RETURN(std::optional<Messenger::Message> m, messenger.Poll());
      if (!m) break;
      RULELAB_ASSIGN_OR_RETURN(const bool more, take(*m));
      stopped = !more;
    }
    if (assigned.empty()) {
      if (stopped) return Status::Ok();
      RULELAB_ASSIGN_OR_RETURN(const Messenger::Message m, messenger.Receive(0));
      RULELAB_ASSIGN_OR_RETURN(const bool more, take(m));
      stopped = !more;
      continue;
    }
    const SweepPair pair = assigned.front();
    assigned.pop_front();
    Result<std::string> text = run(pair);
    if (text.ok()) {
      RULELAB_RETURN_IF_ERROR(messenger.Send(0, kSweepResultTag, PairHeader(pair) + "\n" + text.value()));
    } else {
      RULELAB_RETURN_IF_ERROR(messenger.Send(0, kSweepFailedTag, PairHeader(pair) + "\n" + text.error().message()));
    }
  }
}

}  // namespace rulelab
