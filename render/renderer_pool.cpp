#include "render/renderer_pool.h"

#include <algorithm>
#include <thread>
#include <utility>

namespace rulelab::render {

int RendererPool::DefaultSize() {
  const unsigned cores = std::thread::hardware_concurrency();  // 0 when unknown
  return int(std::clamp(cores, 1u, 8u));
}

Result<std::unique_ptr<RendererPool>> RendererPool::Create(int size) {
  if (size < 0 || size > kMaxPoolSize)
    return Error::InvalidArgument("pool size must be in [0, 64] (0: one renderer per core)", "size");
  if (size == 0) size = DefaultSize();
  std::vector<std::unique_ptr<Renderer>> renderers;
  for (int i = 0; i < size; ++i) {
    RULELAB_ASSIGN_OR_RETURN(auto renderer, Renderer::Create());
    renderers.push_back(std::move(renderer));
  }
  return std::unique_ptr<RendererPool>(new RendererPool(std::move(renderers)));
}

RendererPool::RendererPool(std::vector<std::unique_ptr<Renderer>> renderers) : renderers_(std::move(renderers)) {
  for (auto& r : renderers_) idle_.push_back(r.get());
}

Renderer* RendererPool::Acquire() {
  std::unique_lock lock(mutex_);
  idle_changed_.wait(lock, [&] { return !idle_.empty(); });
  Renderer* r = idle_.back();
  idle_.pop_back();
  return r;
}

void RendererPool::Release(Renderer* renderer) {
  {
    std::lock_guard lock(mutex_);
    idle_.push_back(renderer);
  }
  idle_changed_.notify_one();
}

Result<RenderedPng> RendererPool::RenderOne(const Scene& scene, const RenderOptions& options) {
  Renderer* renderer = Acquire();
  Result<Frame> frame = renderer->Render(scene, options);
  Release(renderer);
  if (!frame.ok()) return frame.error();
  RULELAB_ASSIGN_OR_RETURN(std::string png, EncodePng(frame->image));
  return RenderedPng{std::move(png), frame->image.width, frame->image.height, std::move(frame->anchors)};
}

Result<RenderedPng> RendererPool::RenderPng(const Scene& scene, const RenderOptions& options) {
  RULELAB_RETURN_IF_ERROR(ValidateOptions(options));
  return RenderOne(scene, options);
}

Result<std::vector<RenderedPng>> RendererPool::RenderFrames(const std::vector<Scene>& scenes,
                                                           const RenderOptions& options) {
  if (scenes.size() > kMaxReplayFrames)
    return Error::InvalidArgument("at most " + std::to_string(kMaxReplayFrames) + " frames per replay, not " +
                                      std::to_string(scenes.size()),
                                  "frames");
  RULELAB_RETURN_IF_ERROR(ValidateOptions(options));
  std::vector<RenderedPng> frames;
  frames.reserve(scenes.size());
  for (size_t i = 0; i < scenes.size(); ++i) {
    Result<RenderedPng> frame = RenderOne(scenes[i], options);
    if (!frame.ok()) return frame.error().WithContext("frame " + std::to_string(i));
    frames.push_back(std::move(frame).value());
  }
  return frames;
}

}  // namespace rulelab::render
