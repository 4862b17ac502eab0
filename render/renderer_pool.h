// A fixed set of renderers shared by the sessions of a server, behind an interface with no GL:
// the server and `rulelab render` hold a RendererPool made in the renderer's module
// (LoadRendererPool, render/module.h), so that the programs that never draw never load OSMesa.
//
// What a pool does: each renderer (one OSMesa context) lives on a thread of its own, is made
// there and draws only there: a call hands its scene to the first free renderer's thread,
// waits for the frame, and encodes the PNG on the calling thread. Contexts are never moved
// between threads: one context per thread is the pattern found sound for OSMesa, and it keeps
// every context's thread (and llvmpipe's threads, made from it) at the priority the pool was
// given.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/result.h"
#include "engine/world/scene.h"
#include "render/options.h"

namespace rulelab::render {

// At most this many frames per RenderFrames call: 24 s of replay at 10 frames per second.
inline constexpr size_t kMaxReplayFrames = 240;
inline constexpr int kMaxPoolSize = 64;

// A frame as PNG bytes, with its size and its label anchors (see LabelAnchor).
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

  // Creates `size` renderers in this program, each on a thread of its own; 0 means
  // DefaultSize(). The threads (and llvmpipe's, which inherit it) run at `nice` (0-19) so that
  // drawing can yield to request threads. Fails with InvalidArgument (field "size") outside
  // [0, kMaxPoolSize] or "nice" outside [0, 19], or as Renderer::Create fails.
  // Defined by the renderer's library (rulelab_render, which links OSMesa): the renderer's tests,
  // its benchmark and the module use it; every other program calls LoadRendererPool instead.
  static Result<std::unique_ptr<RendererPool>> Create(int size = 0, int nice = 0);

  virtual ~RendererPool() = default;
  RendererPool(const RendererPool&) = delete;
  RendererPool& operator=(const RendererPool&) = delete;

  virtual int size() const = 0;

  // Renders and encodes one frame. Blocks while every renderer is busy. Fails with
  // InvalidArgument as ValidateOptions fails (at once, without waiting) or ValidateScene fails,
  // Internal on a GL error or as EncodePng fails.
  virtual Result<RenderedPng> RenderPng(const Scene& scene, const RenderOptions& options) = 0;

  // Renders and encodes `scenes` one after the other, e.g. the frames of an action's replay,
  // handing over one frame at a time so that other callers wait at most one frame. (Spreading
  // the frames over several renderers would not be faster: see DefaultSize.)
  // The result has one entry per scene, identical to what RenderPng gives for it. Fails with
  // InvalidArgument (field "frames") for more than kMaxReplayFrames scenes; otherwise with
  // the error of the first frame that fails, prefixed by "frame <index>", at once.
  virtual Result<std::vector<RenderedPng>> RenderFrames(const std::vector<Scene>& scenes,
                                                        const RenderOptions& options) = 0;

 protected:
  RendererPool() = default;
};

}  // namespace rulelab::render
