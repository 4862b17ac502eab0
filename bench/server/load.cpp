// Load on a running `rulelab serve`: S sessions stepping continuously while C clients read
// histories (and snapshots, when the world has pictures), each client one request every
// `--interval-ms` (a dashboard polls; it does not spin). With `--history full` every read is
// the whole history, which grows with every step; with `--history since` a client asks only for
// the steps after the last one it has (`?since=N`), as a polling client would. Reports per
// request kind the count, failures and latency percentiles; exits 1 if any request failed.
//   build/bench/server/server_load --port 8080 --sessions 8 --clients 50 --seconds 20
//       [--world desk|rules] [--interval-ms 100] [--history full|since] [--policy random|plan]
#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace {

struct Samples {
  std::mutex mu;
  std::vector<double> ms;
  long failures = 0;
  void Add(double x, const httplib::Result& r) {
    std::lock_guard<std::mutex> lock(mu);
    ms.push_back(x);
    if (r && r->status == 200) return;
    if (++failures <= 5) {
      std::fprintf(stderr, "failed: %s\n", r ? (std::to_string(r->status) + " " + r->body.substr(0, 200)).c_str()
                                              : httplib::to_string(r.error()).c_str());
    }
  }
};

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

double Ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  int port = 8080, sessions = 8, clients = 50, seconds = 20, interval_ms = 100;
  std::string world = "desk", history = "full", policy = "random";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--port")) port = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--sessions")) sessions = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--clients")) clients = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--seconds")) seconds = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--world")) world = argv[i + 1];
    if (!std::strcmp(argv[i], "--interval-ms")) interval_ms = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--history")) history = argv[i + 1];
    if (!std::strcmp(argv[i], "--policy")) policy = argv[i + 1];
  }
  if (policy != "random" && policy != "plan") {
    std::fprintf(stderr, "--policy: expected 'random' or 'plan'\n");
    return 2;
  }
  if (history != "full" && history != "since") {
    std::fprintf(stderr, "--history: expected 'full' or 'since'\n");
    return 2;
  }
  // A planning session plans every step (a PRADA decision, 500 samples) on the step workers.
  const std::string policy_json = policy == "plan" ? R"(,"policy":{"kind":"plan","task":"tower:3"})" : "";
  const std::string body = (world == "desk" ? R"({"world":{"kind":"desk","scenario":"thesis"})"
                                            : R"({"world":{"kind":"rules","name":"slippery"})") +
                           policy_json + "}";
  std::vector<std::string> ids;
  {
    httplib::Client c("127.0.0.1", port);
    for (int s = 0; s < sessions; ++s) {
      auto r = c.Post("/api/v1/sessions", body, "application/json");
      if (!r || r->status != 201) {
        std::fprintf(stderr, "cannot create a session: %s\n", r ? r->body.c_str() : "no answer");
        return 1;
      }
      const size_t at = r->body.find("\"id\":\"") + 6;
      ids.push_back(r->body.substr(at, r->body.find('"', at) - at));
    }
  }
  Samples steps, histories, snapshots;
  const auto start = std::chrono::steady_clock::now();
  std::atomic<bool> stop{false};
  std::vector<std::thread> threads;
  for (int s = 0; s < sessions; ++s) {
    threads.emplace_back([&, s] {
      httplib::Client c("127.0.0.1", port);
      c.set_keep_alive(true);
      c.set_tcp_nodelay(true);  // as curl and browsers do: else a POST's body waits ~40 ms (Nagle)
      while (!stop) {
        const auto t0 = std::chrono::steady_clock::now();
        auto r = c.Post("/api/v1/sessions/" + ids[static_cast<size_t>(s)] + "/steps", "{}", "application/json");
        steps.Add(Ms(t0), r);
      }
    });
  }
  for (int k = 0; k < clients; ++k) {
    threads.emplace_back([&, k] {
      httplib::Client c("127.0.0.1", port);
      c.set_keep_alive(true);
      c.set_tcp_nodelay(true);  // as curl and browsers do: else a POST's body waits ~40 ms (Nagle)
      size_t i = static_cast<size_t>(k);
      std::vector<long long> last_step(ids.size(), 0);  // per session, the last step this client has
      while (!stop) {
        const size_t session = i++ % ids.size();
        const std::string& id = ids[session];
        const bool picture = world == "desk" && i % 4 == 0;
        const std::string query = history == "since" ? "?since=" + std::to_string(last_step[session]) : "";
        const auto t0 = std::chrono::steady_clock::now();
        auto r = picture ? c.Get("/api/v1/sessions/" + id + "/snapshot.png?width=320&height=240")
                         : c.Get("/api/v1/sessions/" + id + "/history" + query);
        const double ms = Ms(t0);
        (picture ? snapshots : histories).Add(ms, r);
        if (!picture && r && r->status == 200) {
          const size_t at = r->body.rfind("\"step\":");
          if (at != std::string::npos) last_step[session] = std::atoll(r->body.c_str() + at + 7);
        }
        if (!picture && ms > 100) {
          std::fprintf(stderr, "slow history: %.0f ms at %.2f s\n", ms,
                       std::chrono::duration<double>(t0 - start).count());
        }
        std::this_thread::sleep_until(t0 + std::chrono::milliseconds(interval_ms));
      }
    });
  }
  std::this_thread::sleep_for(std::chrono::seconds(seconds));
  stop = true;
  for (auto& t : threads) t.join();
  std::printf("%-28s %8s %8s %9s %9s %9s %9s\n", "request", "count", "failed", "p50 ms", "p90 ms", "p99 ms", "max ms");
  for (auto [name, s] : {std::pair{"POST steps (8 sessions)", &steps}, std::pair{history == "full" ? "GET history (JSON)" : "GET history?since= (JSON)", &histories},
                         std::pair{"GET snapshot.png 320x240", &snapshots}}) {
    if (s->ms.empty()) continue;
    std::printf("%-28s %8zu %8ld %9.2f %9.2f %9.2f %9.2f\n", name, s->ms.size(), s->failures, Percentile(s->ms, 0.5),
                Percentile(s->ms, 0.9), Percentile(s->ms, 0.99), Percentile(s->ms, 1.0));
  }
  return steps.failures + histories.failures + snapshots.failures == 0 ? 0 : 1;
}
