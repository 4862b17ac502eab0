// A long incremental run: N steps of a rules world, one learner, timing every step and
// recording peak memory at checkpoints. It shows that with exact reduction the cost per step
// stays small and memory stops growing once the reduced set stops growing.
//   build/bench/long_run --world data/worlds/slippery --steps 100000 --setting incremental+exact
// Episodes of 50 actions from the initial state keep the world's states bounded (the noise
// outcomes would otherwise drift it through ever new states), so the reduced set saturates.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "engine/learn/learner.h"
#include "engine/world/rules_world.h"

namespace {

long PeakRssKb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = "data/worlds/slippery", setting = "incremental+exact", state = "state.dat";
  long steps = 100000;
  long episode = 50;  // reset to the initial state every this many steps (0: never)
  std::string noise = "flip";
  uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--world")) dir = argv[i + 1];
    else if (!std::strcmp(argv[i], "--steps")) steps = std::atol(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--setting")) setting = argv[i + 1];
    else if (!std::strcmp(argv[i], "--state")) state = argv[i + 1];
    else if (!std::strcmp(argv[i], "--seed")) seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (!std::strcmp(argv[i], "--episode")) episode = std::atol(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--noise")) noise = argv[i + 1];
  }
  auto d = rulelab::LoadRulesWorld(dir + "/symbols.dat", dir + "/rules.dat", dir + "/" + state);
  if (!d.ok()) {
    std::fprintf(stderr, "%s\n", d.error().message().c_str());
    return 2;
  }
  const auto s = rulelab::learn::ParseSetting(setting);
  if (!s) {
    std::fprintf(stderr, "unknown setting %s\n", setting.c_str());
    return 2;
  }
  rulelab::learn::LearnerParameters p;
  p.mode = s->first;
  p.reduction = s->second;
  p.seed = seed;
  d.value().noise = *rulelab::ParseNoiseModel(noise);
  rulelab::RulesWorld world(d.value());
  rulelab::learn::Learner learner(*d.value().vocabulary, p);
  rulelab::Rng rng(seed);
  std::vector<double> window;  // seconds per step since the last checkpoint
  std::printf("%10s %10s %10s %12s %12s %12s %12s %10s\n", "steps", "stored", "rules", "median ms", "p90 ms",
              "max ms", "score", "peak RSS MB");
  long next_checkpoint = 1000;
  for (long t = 1; t <= steps; ++t) {
    if (episode > 0 && t > 1 && (t - 1) % episode == 0) world.Reset();
    const auto e = world.Step(world.RandomAction(rng), rng);
    const auto t0 = std::chrono::steady_clock::now();
    if (!learner.Update(e.value()).ok()) return 1;
    window.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (t == next_checkpoint || t == steps) {
      std::printf("%10ld %10zu %10zu %12.3f %12.3f %12.3f %12.2f %10.1f\n", t, learner.experiences_stored(),
                  learner.rules().rules.size(), 1e3 * Percentile(window, 0.5), 1e3 * Percentile(window, 0.9),
                  1e3 * Percentile(window, 1.0), learner.score(), static_cast<double>(PeakRssKb()) / 1024);
      std::fflush(stdout);
      window.clear();
      next_checkpoint = t < 10000 ? t + 1000 : t + 10000;
    }
  }
  return 0;
}
