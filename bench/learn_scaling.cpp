// The scaling study (issue 14; the thesis's open question, §6.2): learning time and memory
// against the number of objects, of experiences and of symbols. One point per process, so
// that the peak resident set is the point's own; bench/scaling_study.py runs the grid, writes
// the tables and draws the charts in docs/.
//   build/bench/learn_scaling --objects 20 --experiences 1000 --symbols 0 --setting batch [--seed 1] [--set k=v]
// The world: the slippery gripper's rules (data/worlds/slippery) over a table and objects-1
// blocks in towers of four, with the world's declared noise, plus `symbols` extra unary
// predicates (attr0, attr1, ...) that hold at random, fixed per block and irrelevant to the
// dynamics, so that the vocabulary grows and so does every operator's neighbourhood.
// Experiences: random actions in episodes of 50 from the initial state.
// Prints one CSV line:
//   setting,objects,experiences,symbols,stored,rules,score,seconds,median_update_ms,p90_update_ms,
//   last_tenth_update_ms,peak_rss_mb,cpu_seconds
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/learner_options.h"
#include "engine/formats/prada_text.h"
#include "engine/learn/learner.h"
#include "engine/world/rules_world.h"

namespace {

double PeakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// CPU time of the whole process, every thread's (the multi-start search's too): on a loaded
// machine the honest measure of work, where wall time also counts waiting for a core.
double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rulelab;
  int objects = 10, symbols = 0;
  long experiences = 500;
  std::string setting = "batch", dir = "data/worlds/slippery";
  uint64_t seed = 1;
  learn::LearnerParameters p;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--objects") objects = std::max(2, std::atoi(v.c_str()));
    else if (a == "--experiences") experiences = std::atol(v.c_str());
    else if (a == "--symbols") symbols = std::max(0, std::atoi(v.c_str()));
    else if (a == "--setting") setting = v;
    else if (a == "--world") dir = v;
    else if (a == "--seed") seed = std::strtoull(v.c_str(), nullptr, 10);
    else if (a == "--set" && bench::ApplyLearnerOption(p, v)) continue;
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  const auto s = learn::ParseSetting(setting);
  if (!s) {
    std::fprintf(stderr, "unknown setting %s\n", setting.c_str());
    return 2;
  }
  // The vocabulary with the extra predicates, and the initial state.
  auto symbols_text = prada::ReadFile(dir + "/symbols.dat");
  auto rules_text = prada::ReadFile(dir + "/rules.dat");
  auto noise_text = prada::ReadFile(dir + "/noise.dat");
  if (!symbols_text.ok() || !rules_text.ok()) {
    std::fprintf(stderr, "cannot read %s\n", dir.c_str());
    return 2;
  }
  std::string vocabulary = symbols_text.value();
  for (int k = 0; k < symbols; ++k) vocabulary += "attr" + std::to_string(k) + " 1 primitive binary\n";
  Rng attributes(seed * 7919 + 17);
  std::string state = "table(10)";
  for (int b = 11; b < 10 + objects; ++b) {
    const int below = (b - 11) % 4 == 0 ? 10 : b - 1;  // towers of four
    state += " block(" + std::to_string(b) + ") on(" + std::to_string(b) + " " + std::to_string(below) + ")";
    for (int k = 0; k < symbols; ++k) {
      if (attributes.Bernoulli(0.5)) state += " attr" + std::to_string(k) + "(" + std::to_string(b) + ")";
    }
  }
  auto d = ParseRulesWorld(vocabulary, rules_text.value(), state, "scaling", noise_text.ok() ? noise_text.value() : "");
  if (!d.ok()) {
    std::fprintf(stderr, "%s\n", d.error().message().c_str());
    return 2;
  }
  RulesWorld world(d.value());
  Rng rng(seed);
  std::vector<Experience> trajectory;
  trajectory.reserve(static_cast<size_t>(experiences));
  for (long t = 0; t < experiences; ++t) {
    if (t % 50 == 0) world.Reset();
    trajectory.push_back(world.Step(world.RandomAction(rng), rng).value());
  }
  p.mode = s->first;
  p.reduction = s->second;
  p.seed = seed;
  learn::Learner learner(*d.value().vocabulary, p);
  std::vector<double> updates;
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = ProcessCpuSeconds();
  if (p.mode == learn::LearningMode::kBatch) {
    if (!learner.Fit(trajectory).ok()) return 1;
  } else {
    updates.reserve(trajectory.size());
    for (const Experience& e : trajectory) {
      const auto u0 = std::chrono::steady_clock::now();
      if (!learner.Update(e).ok()) return 1;
      updates.push_back(1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - u0).count());
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_seconds = ProcessCpuSeconds() - cpu0;
  std::vector<double> last(updates.end() - static_cast<long>(updates.size() / 10), updates.end());
  std::printf("%s,%d,%ld,%d,%zu,%zu,%.4f,%.4f,%.4f,%.4f,%.4f,%.1f,%.4f\n", setting.c_str(), objects, experiences,
              symbols, learner.experiences_stored(), learner.rules().rules.size(), learner.score(), seconds,
              Percentile(updates, 0.5), Percentile(updates, 0.9), Percentile(last, 0.5), PeakRssMb(), cpu_seconds);
  if (std::getenv("LEARN_SCALING_RULES")) std::printf("%s\n", FormatRuleSet(*d.value().vocabulary, learner.rules()).c_str());
  return 0;
}
