// Benchmarks of the desk world on the thesis scenario (issue 5: median wall time per action at
// most 20 ms, a 100-step run at most 3 s). Google Benchmark reports means; the per-action
// benchmark also reports medians as counters, since most random actions cannot work and cost
// microseconds while the physical ones cost milliseconds.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>

#include "engine/world/desk/builtins.h"
#include "engine/world/desk/desk_world.h"
#include "engine/world/desk/physics.h"

namespace rulelab::desk {
namespace {

ScenarioDescription Thesis() { return *FindBuiltinScenario("thesis"); }

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// One random action per iteration, in episodes of 100 (as in the experiments).
void BM_ThesisRandomAction(benchmark::State& state) {
  auto world = DeskWorld::Create(Thesis(), DeskVocabulary()).value();
  Rng rng(1);
  std::vector<double> all, performed;
  int t = 0;
  for (auto _ : state) {
    if (t++ % 100 == 0) world->Reset();
    const GroundAtom action = world->RandomAction(rng);
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(world->Step(action, rng));
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    all.push_back(ms);
    if (world->last_step().performed) performed.push_back(ms);
  }
  state.counters["median_ms"] = Median(all);
  state.counters["performed_median_ms"] = Median(performed);
  std::sort(performed.begin(), performed.end());
  state.counters["performed_p90_ms"] = performed.empty() ? 0 : performed[performed.size() * 9 / 10];
  state.counters["performed_share"] = static_cast<double>(performed.size()) / static_cast<double>(all.size());
}
BENCHMARK(BM_ThesisRandomAction)->Iterations(2000)->Unit(benchmark::kMillisecond);

// A fresh world from the scenario and 100 random actions: one run of the thesis's protocol.
void BM_Thesis100StepRun(benchmark::State& state) {
  const ScenarioDescription d = Thesis();
  uint64_t seed = 1;
  for (auto _ : state) {
    auto world = DeskWorld::Create(d, DeskVocabulary()).value();
    Rng rng(seed++);
    for (int t = 0; t < 100; ++t) benchmark::DoNotOptimize(world->Step(world->RandomAction(rng), rng));
  }
}
BENCHMARK(BM_Thesis100StepRun)->Unit(benchmark::kMillisecond);

// The parts of an action: building the Bullet world, one 240 Hz step, and perception.
void BM_BuildPhysics(benchmark::State& state) {
  const ScenarioDescription d = Thesis();
  const DeskConfiguration c = InitialConfiguration(d);
  for (auto _ : state) {
    PhysicsScene physics(d, c);
    benchmark::DoNotOptimize(&physics);
  }
}
BENCHMARK(BM_BuildPhysics)->Unit(benchmark::kMicrosecond);

void BM_PhysicsStep(benchmark::State& state) {
  const ScenarioDescription d = Thesis();
  PhysicsScene physics(d, InitialConfiguration(d));
  for (auto _ : state) physics.Step();
}
BENCHMARK(BM_PhysicsStep)->Unit(benchmark::kMicrosecond);

void BM_Perceive(benchmark::State& state) {
  const ScenarioDescription d = Thesis();
  const DeskConfiguration c = InitialConfiguration(d);
  const DeskSymbols symbols = DeskSymbols::Resolve(*DeskVocabulary()).value();
  for (auto _ : state) benchmark::DoNotOptimize(Perceive(symbols, d, c));
}
BENCHMARK(BM_Perceive)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace rulelab::desk
