// Renderer benchmarks on the desk world's own scenes (engine/world/desk/desk_scene.h), from the
// front preset: the thesis scenario as it starts (the table, four blocks, three boxes, one of
// them open and one with a block inside, the gripper: what a new session shows), and the
// replay frames of a physical action in it (what the server draws for an action's replay).
//   build/bench/render/bench_render --benchmark_min_time=3
//
// Each benchmark also reports the median and 90th percentile of the single iterations it timed
// (counters median_ms, p90_ms), since the targets are stated as medians and this machine is
// shared: a mean is pulled up by the odd frame that waits for another process. cpu_ms is the
// median CPU time of the whole process per iteration: llvmpipe draws on its own threads, so
// Google Benchmark's CPU column (the calling thread only) says little.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <memory>
#include <thread>
#include <vector>

#include "engine/world/desk/builtins.h"
#include "engine/core/rng.h"
#include "engine/world/desk/desk_scene.h"
#include "engine/world/desk/desk_world.h"
#include "render/renderer.h"
#include "render/renderer_pool.h"

namespace rulelab::render {
namespace {

// The thesis scenario as it starts.
Scene DeskScene() {
  const desk::ScenarioDescription d = *desk::FindBuiltinScenario("thesis");
  return desk::BuildScene(d, desk::InitialConfiguration(d));
}

// The replay frames (about ten per second of the action) of the first random action, seed 1,
// that moves something for at least 15 frames: a grab or put-on carried out by the physics.
std::vector<Scene> ActionFrames() {
  auto world = desk::DeskWorld::Create(*desk::FindBuiltinScenario("thesis"), desk::DeskVocabulary()).value();
  Rng rng(1);
  while (true) {
    (void)world->Step(world->RandomAction(rng), rng).value();
    if (world->last_step().performed && world->LastActionFrames().size() >= 15) return world->LastActionFrames();
  }
}

Renderer& BenchRenderer() {
  static std::unique_ptr<Renderer> renderer = Renderer::Create().value();
  return *renderer;
}

RenderOptions DeskOptions(const Scene& scene, int width, int height) {
  RenderOptions o;
  o.width = width;
  o.height = height;
  o.camera = CameraPreset("front", scene).value();
  return o;
}

double ProcessCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

// Times each iteration of `body`: the median and 90th percentile of the wall time, and the
// median of the process's CPU time, in milliseconds.
template <class Body>
void TimeFrames(benchmark::State& state, Body body) {
  std::vector<double> wall, cpu;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = ProcessCpuMs();
    body();
    cpu.push_back(ProcessCpuMs() - cpu_start);
    wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  state.counters["median_ms"] = wall[wall.size() / 2];
  state.counters["p90_ms"] = wall[wall.size() * 9 / 10];
  state.counters["cpu_ms"] = cpu[cpu.size() / 2];
}

// What a snapshot request costs: the frame and its PNG.
void BM_RenderPng(benchmark::State& state) {
  const Scene scene = DeskScene();
  const RenderOptions o = DeskOptions(scene, int(state.range(0)), int(state.range(1)));
  Renderer& r = BenchRenderer();
  (void)r.Render(scene, o);  // allocate the render targets for this size outside the timing
  size_t bytes = 0;
  TimeFrames(state, [&] {
    Frame frame = r.Render(scene, o).value();
    const std::string png = EncodePng(frame.image).value();
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  });
  state.counters["png_kib"] = double(bytes) / 1024.0;
}
BENCHMARK(BM_RenderPng)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond)->UseRealTime();

// The frame alone (shadow pass, lit pass, resolve, read-back, anchors).
void BM_Render(benchmark::State& state) {
  const Scene scene = DeskScene();
  const RenderOptions o = DeskOptions(scene, int(state.range(0)), int(state.range(1)));
  Renderer& r = BenchRenderer();
  (void)r.Render(scene, o);
  TimeFrames(state, [&] { benchmark::DoNotOptimize(r.Render(scene, o).value().image.rgb.data()); });
}
BENCHMARK(BM_Render)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond)->UseRealTime();

// The PNG encoding alone, of the desk frame.
void BM_EncodePng(benchmark::State& state) {
  const Scene scene = DeskScene();
  const Image image = BenchRenderer().Render(scene, DeskOptions(scene, int(state.range(0)), int(state.range(1)))).value().image;
  TimeFrames(state, [&] { benchmark::DoNotOptimize(EncodePng(image).value().data()); });
}
BENCHMARK(BM_EncodePng)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond)->UseRealTime();

// Action replay: those frames at 640x480 through RendererPool::RenderFrames; time per replay.
void BM_ReplayFrames(benchmark::State& state) {
  std::unique_ptr<RendererPool> pool = RendererPool::Create().value();
  const std::vector<Scene> frames = ActionFrames();
  const RenderOptions o = DeskOptions(frames[0], 640, 480);
  (void)pool->RenderFrames(frames, o);
  TimeFrames(state, [&] { benchmark::DoNotOptimize(pool->RenderFrames(frames, o).value().data()); });
  state.counters["frames"] = double(frames.size());
}
BENCHMARK(BM_ReplayFrames)->Unit(benchmark::kMillisecond)->UseRealTime();

// Two sessions asking for snapshots at the same time: two threads each render and encode every
// other one of those frames at 640x480 through one pool of state.range(0) renderers; time for
// all of them.
void BM_ConcurrentSnapshots(benchmark::State& state) {
  std::unique_ptr<RendererPool> pool = RendererPool::Create(int(state.range(0))).value();
  const std::vector<Scene> frames = ActionFrames();
  const RenderOptions o = DeskOptions(frames[0], 640, 480);
  const auto session = [&](size_t first) {
    for (size_t i = first; i < frames.size(); i += 2) benchmark::DoNotOptimize(pool->RenderPng(frames[i], o).value().png.data());
  };
  session(0);
  TimeFrames(state, [&] {
    std::thread other(session, 1);
    session(0);
    other.join();
  });
}
BENCHMARK(BM_ConcurrentSnapshots)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace rulelab::render
