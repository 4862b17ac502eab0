// Renderer benchmarks: the representative desk scene (tests/render/scenes.h: a table, four
// blocks, three boxes one of them open, a ball, the gripper) from the front preset.
//   build-render/bench/render/bench_render --benchmark_min_time=3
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

#include "render/renderer.h"
#include "render/renderer_pool.h"
#include "tests/render/scenes.h"

namespace rulelab::render {
namespace {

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
  const Scene scene = testing::DeskScene();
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
  const Scene scene = testing::DeskScene();
  const RenderOptions o = DeskOptions(scene, int(state.range(0)), int(state.range(1)));
  Renderer& r = BenchRenderer();
  (void)r.Render(scene, o);
  TimeFrames(state, [&] { benchmark::DoNotOptimize(r.Render(scene, o).value().image.rgb.data()); });
}
BENCHMARK(BM_Render)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond)->UseRealTime();

// The PNG encoding alone, of the desk frame.
void BM_EncodePng(benchmark::State& state) {
  const Scene scene = testing::DeskScene();
  const Image image = BenchRenderer().Render(scene, DeskOptions(scene, int(state.range(0)), int(state.range(1)))).value().image;
  TimeFrames(state, [&] { benchmark::DoNotOptimize(EncodePng(image).value().data()); });
}
BENCHMARK(BM_EncodePng)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond)->UseRealTime();

// 20 frames of the desk with a block falling onto it (2 s of settling at 10 frames per second).
std::vector<Scene> FallingBlockFrames() {
  std::vector<Scene> frames;
  for (int k = 0; k < 20; ++k) {
    Scene s = testing::DeskScene();
    testing::AddBlock(s, 69, 0.05f, 0.20f, testing::kBlock + 0.2f * float(19 - k) / 19.0f, PaletteColour(6));
    frames.push_back(std::move(s));
  }
  return frames;
}

// Action replay: those 20 frames at 640x480 through RendererPool::RenderFrames; time per replay.
void BM_ReplayFrames(benchmark::State& state) {
  std::unique_ptr<RendererPool> pool = RendererPool::Create().value();
  const std::vector<Scene> frames = FallingBlockFrames();
  const RenderOptions o = DeskOptions(frames[0], 640, 480);
  (void)pool->RenderFrames(frames, o);
  TimeFrames(state, [&] { benchmark::DoNotOptimize(pool->RenderFrames(frames, o).value().data()); });
}
BENCHMARK(BM_ReplayFrames)->Unit(benchmark::kMillisecond)->UseRealTime();

// Two sessions asking for snapshots at the same time: two threads each render and encode 10 of
// those frames at 640x480 through one pool of state.range(0) renderers; time per 20 frames.
void BM_ConcurrentSnapshots(benchmark::State& state) {
  std::unique_ptr<RendererPool> pool = RendererPool::Create(int(state.range(0))).value();
  const std::vector<Scene> frames = FallingBlockFrames();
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
