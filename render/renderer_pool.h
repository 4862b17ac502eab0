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
  // The number of cores (std::thread::hardware_concurrency), in [1, 8]. More contexts than
  // cores do not render faster: llvmpipe already spreads each frame over every core. Past 8
  // each context would only add memory (its render targets and compiled shaders).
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

  // Renders and encodes `scenes` in order, e.g. the frames of an action's replay, on up to
  // size() renderers at once (borrowed frame by frame, so other callers are not starved).
  // The result has one entry per scene, identical to what RenderPng gives for it. Fails with
  // InvalidArgument (field "frames") for more than kMaxReplayFrames scenes; otherwise with
  // the error of the first frame that fails, prefixed by "frame <index>".
  Result<std::vector<RenderedPng>> RenderFrames(const std::vector<Scene>& scenes, const RenderOptions& options);

 private:
  explicit RendererPool(std::vector<std::unique_ptr<Renderer>> renderers);
  // Renders on a borrowed renderer, returned before the PNG is encoded.
  Result<RenderedPng> RenderOne(const Scene& scene, const RenderOptions& options);
  Renderer* Acquire();
  void Release(Renderer* renderer);

  std::vector<std::unique_ptr<Renderer>> renderers_;
  std::mutex mutex_;
  std::condition_variable idle_changed_;
  std::vector<Renderer*> idle_;  // guarded by mutex_
};

}  // namespace rulelab::render
