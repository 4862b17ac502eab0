// Recovery of a known model (issue 14): learn from experiences of a rules world and measure
// the learned rules against the world's true rules on held-out (state, action) pairs from
// separate trajectories (engine/learn/metrics.h): variational distance and held-out
// log-likelihood, per training seed, and their medians.
//   build/bench/learn_truth --world data/worlds/slippery --state state.dat --experiences 500
//       --seeds 1-5 [--noise world|flip|none] [--episode 50] [--held-out 40x50] [--set k=v ...]
// Training seed s samples the training trajectories from Rng(s) and seeds the learner with s.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bench/learner_options.h"
#include "engine/learn/metrics.h"
#include "engine/world/held_out.h"
#include "engine/world/rules_world.h"

namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0 : n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rulelab;
  std::string dir = "data/worlds/slippery", state = "state.dat", noise;
  int experiences = 500, episode = 50, first_seed = 1, last_seed = 5, held_runs = 40, held_steps = 50;
  learn::LearnerParameters base;
  bool verbose = false;
  for (int i = 1; i < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--verbose") {
      verbose = true;
      --i;
      continue;
    }
    const std::string v = i + 1 < argc ? argv[i + 1] : "";
    if (a == "--world") dir = v;
    else if (a == "--state") state = v;
    else if (a == "--noise") noise = v;
    else if (a == "--experiences") experiences = std::atoi(v.c_str());
    else if (a == "--episode") episode = std::atoi(v.c_str());
    else if (a == "--seeds") {
      if (std::sscanf(v.c_str(), "%d-%d", &first_seed, &last_seed) == 1) last_seed = first_seed;
    } else if (a == "--held-out") {
      std::sscanf(v.c_str(), "%dx%d", &held_runs, &held_steps);
    } else if (a == "--set") {
      if (!bench::ApplyLearnerOption(base, v)) {
        std::fprintf(stderr, "unknown --set %s\n", v.c_str());
        return 2;
      }
    } else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  auto loaded = LoadRulesWorld(dir + "/symbols.dat", dir + "/rules.dat", dir + "/" + state);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", loaded.error().message().c_str());
    return 2;
  }
  RulesWorldDescription d = std::move(loaded).value();
  if (!noise.empty()) {
    const auto m = ParseNoiseModel(noise);
    if (!m) {
      std::fprintf(stderr, "unknown noise model %s\n", noise.c_str());
      return 2;
    }
    d.noise = *m;
  }
  const Vocabulary& v = *d.vocabulary;
  // Held-out pairs: separate trajectories, each from the initial state.
  auto held = SampleHeldOut([&]() -> Result<std::unique_ptr<World>> { return std::unique_ptr<World>(std::make_unique<RulesWorld>(d)); },
                            held_runs, held_steps, 0);
  const RulesWorld truth_world(d);
  auto metrics = learn::HeldOutMetrics::Make(
      v, held.value(), [&](const State& pre, const GroundAtom& a) { return truth_world.Distribution(pre, a); }, base.score);
  if (!metrics.ok()) {
    std::fprintf(stderr, "%s\n", metrics.error().message().c_str());
    return 1;
  }
  std::printf("world %s (%s), noise %s, %d experiences in episodes of %d, held-out %zu pairs\n", dir.c_str(),
              state.c_str(), NoiseModelName(d.noise), experiences, episode, metrics.value().size());
  const learn::LearningMetrics truth = metrics.value().Evaluate(d.rules);
  std::printf("the true rules themselves: held-out log-likelihood %.4f\n", truth.held_out_log_likelihood);
  std::vector<double> vds, lls;
  for (int seed = first_seed; seed <= last_seed; ++seed) {
    RulesWorld world(d);
    Rng rng(static_cast<uint64_t>(seed));
    std::vector<Experience> train;
    for (int t = 0; t < experiences; ++t) {
      if (episode > 0 && t % episode == 0) world.Reset();
      train.push_back(world.Step(world.RandomAction(rng), rng).value());
    }
    learn::LearnerParameters p = base;
    p.seed = static_cast<uint64_t>(seed);
    learn::Learner learner(v, p);
    const auto t0 = std::chrono::steady_clock::now();
    if (!learner.Fit(train).ok()) return 1;
    const double ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const learn::LearningMetrics m = metrics.value().Evaluate(learner.rules());
    vds.push_back(*m.variational_distance);
    lls.push_back(m.held_out_log_likelihood);
    std::printf("seed %2d  rules %2zu  training score %10.3f  variational distance %.4f  held-out log-likelihood %.4f  "
                "(%.0f ms)\n",
                seed, learner.rules().rules.size(), learner.score(), *m.variational_distance, m.held_out_log_likelihood,
                ms);
    if (verbose) std::printf("%s\n", FormatRuleSet(v, learner.rules()).c_str());
  }
  std::printf("== median variational distance %.4f (min %.4f, max %.4f); median held-out log-likelihood %.4f\n",
              Median(vds), *std::min_element(vds.begin(), vds.end()), *std::max_element(vds.begin(), vds.end()),
              Median(lls));
  return 0;
}
