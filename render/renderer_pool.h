// A fixed set of renderers shared by the sessions of a server. Each renderer (one OSMesa
// context) lives on a thread of its own, is made there and draws only there: a call hands its
// scene to the first free renderer's thread, waits for the frame, and encodes the PNG on the
// calling thread. Contexts are never moved between threads: one context per thread is the
// pattern STACK.md found sound, and it keeps every context's thread (and llvmpipe's threads,
// made from it) at the priority the pool was given.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/core/result.h"
#include "engine/world/scene.h"
#include "render/renderer.h"

namespace rulelab::render {

// At most this many frames per RenderFrames call: 24 s of replay at 10 frames per second.
inline constexpr size_t kMaxReplayFrames = 240;
inline constexpr int kMaxPoolSize = 64;

// A frame as PNG bytes, with its size and its label anchors (see Frame and LabelAnchor).
struct RenderedPng {
  std::string png;
  int width = 0;
  int height = 0;
  std::vector<LabelAnchor> anchors;
};

// Threading: every member function may be called from any number of threads at once.
// REQUIRES: no call is in progress when the pool is destroyed (the destructor finishes the
// frames already handed over, then destroys each context on its own thread).
class RendererPool {
 public:
  // The number of cores (std::thread::hardware_concurrency), in [1, 8], so that as many
  // requests as there are cores are drawn at once instead of queueing. That buys concurrency,
  // not throughput: llvmpipe already spreads each frame over every core, and on 2 cores two
  // frames drawn at once took about as long in all as one after the other (docs/renderer.md).
  // Past 8 each context would only add memory (its render targets and compiled shaders).
  static int DefaultSize();

  // Creates `size` renderers, each on a thread of its own; 0 means DefaultSize(). The threads
  // (and llvmpipe's, which inherit it) run at `nice` (0-19) so that drawing can yield to
  // request threads. Fails with InvalidArgument (field "size") outside [0, kMaxPoolSize] or
  // "nice" outside [0, 19], or as Renderer::Create fails.
  static Result<std::unique_ptr<RendererPool>> Create(int size = 0, int nice = 0);
  ~RendererPool();

  RendererPool(const RendererPool&) = delete;
  RendererPool& operator=(const RendererPool&) = delete;

  int size() const { return int(threads_.size()); }

  // Renders and encodes one frame. Blocks while every renderer is busy. Fails as
  // Renderer::Render and EncodePng fail; invalid options fail at once, without waiting.
  Result<RenderedPng> RenderPng(const Scene& scene, const RenderOptions& options);

  // Renders and encodes `scenes` one after the other, e.g. the frames of an action's replay,
  // handing over one frame at a time so that other callers wait at most one frame. (Spreading
  // the frames over several renderers would not be faster: see DefaultSize.)
  // The result has one entry per scene, identical to what RenderPng gives for it. Fails with
  // InvalidArgument (field "frames") for more than kMaxReplayFrames scenes; otherwise with
  // the error of the first frame that fails, prefixed by "frame <index>", at once.
  Result<std::vector<RenderedPng>> RenderFrames(const std::vector<Scene>& scenes, const RenderOptions& options);

 private:
  RendererPool() = default;
  // One renderer's thread: makes the renderer (reporting how that went through `made`), then
  // draws what is handed over until the pool is destroyed.
  void Serve(int nice, std::function<void(Status)> made);
  // Draws on the first free renderer's thread; the PNG is encoded on the calling thread.
  Result<RenderedPng> RenderOne(const Scene& scene, const RenderOptions& options);

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable work_changed_;
  std::deque<std::function<void(Renderer&)>> work_;  // guarded by mutex_
  bool stopping_ = false;                            // guarded by mutex_
};

}  // namespace rulelab::render
