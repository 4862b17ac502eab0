// Splitting independent work items over threads without changing results: item i is computed
// by the same function whatever thread runs it, and callers reduce per-item results in index
// order afterwards.
#pragma once

#include <algorithm>
#include <thread>
#include <vector>

namespace rulelab::plan {

// Calls f(begin, end, worker) on `threads` contiguous ranges covering [0, n); worker 0 runs on
// the calling thread. Returns when all have finished. REQUIRES: f does not throw.
template <class F>
void ParallelFor(int n, int threads, F&& f) {
  threads = std::max(1, std::min(threads, n));
  if (threads <= 1) {
    if (n > 0) f(0, n, 0);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(static_cast<size_t>(threads - 1));
  const int chunk = (n + threads - 1) / threads;
  for (int w = 1; w < threads; ++w) {
    const int begin = std::min(n, w * chunk), end = std::min(n, (w + 1) * chunk);
    if (begin < end) pool.emplace_back([&f, begin, end, w]() { f(begin, end, w); });
  }
  f(0, std::min(n, chunk), 0);
  for (std::thread& t : pool) t.join();
}

}  // namespace rulelab::plan
