// A fixed set of renderers shared by the sessions of a server: each call borrows one renderer
// (one OSMesa context) for as long as it draws, and encodes the PNG after giving it back.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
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
// REQUIRES: no call is in progress when the pool is destroyed.
class RendererPool {
 public:
  // The number of cores (std::thread::hardware_concurrency), in [1, 8], so that as many
  // requests as there are cores are drawn at once instead of queueing. That buys concurrency,
  // not throughput: llvmpipe already spreads each frame over every core, and on 2 cores two
  // frames drawn at once took 27 % longer in all than one after the other (docs/renderer.md).
  // Past 8 each context would only add memory (its render targets and compiled shaders).
  static int DefaultSize();

  // Creates `size` renderers; 0 means DefaultSize(). Fails with InvalidArgument (field
  // "size") outside [0, kMaxPoolSize], or as Renderer::Create fails.
  static Result<std::unique_ptr<RendererPool>> Create(int size = 0);

  RendererPool(const RendererPool&) = delete;
  RendererPool& operator=(const RendererPool&) = delete;

  int size() const { return int(renderers_.size()); }

  // Renders and encodes one frame. Blocks while every renderer is busy. Fails as
  // Renderer::Render and EncodePng fail; invalid options fail at once, without waiting.
  Result<RenderedPng> RenderPng(const Scene& scene, const RenderOptions& options);

  // Renders and encodes `scenes` one after the other on the calling thread, e.g. the frames
  // of an action's replay, borrowing a renderer for each frame so that other callers wait at
  // most one frame. (Spreading the frames over several renderers was slower: see DefaultSize.)
  // The result has one entry per scene, identical to what RenderPng gives for it. Fails with
  // InvalidArgument (field "frames") for more than kMaxReplayFrames scenes; otherwise with
  // the error of the first frame that fails, prefixed by "frame <index>", at once.
  Result<std::vector<RenderedPng>> RenderFrames(const std::vector<Scene>& scenes, const RenderOptions& options);

 private:
  explicit RendererPool(std::vector<std::unique_ptr<Renderer>> renderers);
  // Renders on a borrowed renderer, given back before the PNG is encoded.
  Result<RenderedPng> RenderOne(const Scene& scene, const RenderOptions& options);
  Renderer* Acquire();
  void Release(Renderer* renderer);

  std::vector<std::unique_ptr<Renderer>> renderers_;
  std::mutex mutex_;
  std::condition_variable idle_changed_;
  std::vector<Renderer*> idle_;  // guarded by mutex_
};

}  // namespace rulelab::render
