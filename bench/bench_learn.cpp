// Learner benchmarks: learning libPRADA's data sets from scratch (the figures to compare with
// libPRADA's ~1 s and 651 s), and the canonical form of abstract reduction.
//   build/bench/bench_learn --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include "engine/formats/prada_experiences.h"
#include "engine/formats/prada_symbols.h"
#include "engine/learn/learner.h"
#include "engine/learn/reduction.h"
#include "engine/world/rules_world.h"

namespace rulelab {
namespace {

struct Data {
  Vocabulary v;
  std::vector<Experience> experiences;
};

const Data& Load(const std::string& symbols, const std::string& data) {
  static std::map<std::string, Data> cache;
  auto it = cache.find(data);
  if (it != cache.end()) return it->second;
  const std::string base = std::string(RULELAB_SOURCE_DIR) + "/data/libprada/";
  Data d;
  d.v = prada::ReadSymbols(base + symbols).value();
  d.experiences = prada::ReadExperiences(d.v, base + data).value().experiences;
  return cache.emplace(data, std::move(d)).first->second;
}

void Learn(benchmark::State& state, const Data& d, double p_min, double p_min_default) {
  learn::LearnerParameters p;
  p.score.p_min = p_min;
  p.score.p_min_default = p_min_default;
  p.seed = static_cast<uint64_t>(state.range(0));
  double score = 0;
  for (auto _ : state) {
    learn::Learner learner(d.v, p);
    benchmark::DoNotOptimize(learner.Fit(d.experiences).ok());
    score = learner.score();
  }
  state.counters["score"] = score;
}

void BM_LearnDesktop(benchmark::State& state) {
  Learn(state, Load("desktop/symbols.dat", "desktop/data.dat"), 1e-10, 1e-11);
}
BENCHMARK(BM_LearnDesktop)->DenseRange(1, 10)->Unit(benchmark::kMillisecond);

void BM_LearnScale(benchmark::State& state) {
  Learn(state, Load("scale/scaleSymbols.dat", "scale/scaleSamples.dat"), 1e-8, 1e-9);
}
BENCHMARK(BM_LearnScale)->Arg(12345)->DenseRange(1, 10)->Unit(benchmark::kMillisecond);

// The canonical form of an experience in a blocks world of ~20 objects (a table, 19 blocks in
// towers, one held) after a random action.
void BM_CanonicalKey20Objects(benchmark::State& state) {
  Vocabulary v = prada::ParseSymbols(
                     "grab 1 action binary\nputon 1 action binary\ntable 1 primitive binary\nblock 1 primitive binary\n"
                     "on 2 primitive binary\ninhand 1 primitive binary\nsize 1 primitive integers\n",
                     "symbols")
                     .value();
  std::string line = "table(10)";
  for (int b = 11; b <= 29; ++b) {
    line += " block(" + std::to_string(b) + ") size(" + std::to_string(b) + ")=" + std::to_string(1 + b % 3);
    const int below = (b - 11) % 4 == 0 ? 10 : b - 1;  // towers of four
    if (b != 29) line += " on(" + std::to_string(b) + " " + std::to_string(below) + ")";
  }
  line += " inhand(29)";
  Experience e;
  e.pre = prada::ParseStateLine(v, line, "state").value().state;
  e.action = GroundAtom(*v.Find("puton"), {14});
  e.post = e.pre;
  e.post.SetAtom(GroundAtom(*v.Find("inhand"), {29}), false);
  e.post.SetAtom(GroundAtom(*v.Find("on"), {29, 14}), true);
  for (auto _ : state) benchmark::DoNotOptimize(learn::CanonicalKey(v, e));
  state.counters["objects"] = static_cast<double>(e.pre.objects().size());
}
BENCHMARK(BM_CanonicalKey20Objects)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace rulelab
