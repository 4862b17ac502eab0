#include "render/renderer_pool.h"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>
#include <utility>

#include "engine/core/thread_priority.h"
#include "render/renderer.h"

namespace rulelab::render {
namespace {

// The pool of OSMesa contexts (see RendererPool).
class ContextPool final : public RendererPool {
 public:
  ~ContextPool() override;
  int size() const override { return int(threads_.size()); }
  Result<RenderedPng> RenderPng(const Scene& scene, const RenderOptions& options) override;
  Result<std::vector<RenderedPng>> RenderFrames(const std::vector<Scene>& scenes,
                                                const RenderOptions& options) override;

 private:
  friend class rulelab::render::RendererPool;  // Create starts the threads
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

}  // namespace

int RendererPool::DefaultSize() {
  const unsigned cores = std::thread::hardware_concurrency();  // 0 when unknown
  return int(std::clamp(cores, 1u, 8u));
}

Result<std::unique_ptr<RendererPool>> RendererPool::Create(int size, int nice) {
  if (size < 0 || size > kMaxPoolSize)
    return Error::InvalidArgument("pool size must be in [0, 64] (0: one renderer per core)", "size");
  if (nice < 0 || nice > 19) return Error::InvalidArgument("nice must be in [0, 19]", "nice");
  if (size == 0) size = DefaultSize();
  std::unique_ptr<ContextPool> pool(new ContextPool());
  for (int i = 0; i < size; ++i) {
    // Shared, so that the promise outlives set_value even when the waiter returns at once.
    auto made = std::make_shared<std::promise<Status>>();
    std::future<Status> result = made->get_future();
    pool->threads_.emplace_back([p = pool.get(), nice, made] {
      p->Serve(nice, [made](Status s) { made->set_value(std::move(s)); });
    });
    // A renderer that cannot be made stops the pool; the destructor joins the threads so far.
    if (Status s = result.get(); !s.ok()) return s.error();
  }
  return std::unique_ptr<RendererPool>(std::move(pool));
}

ContextPool::~ContextPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  work_changed_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void ContextPool::Serve(int nice, std::function<void(Status)> made) {
  LowerThisThreadsPriority(nice);  // before the context exists, so llvmpipe's threads inherit it
  Result<std::unique_ptr<Renderer>> renderer = Renderer::Create();
  const bool ok = renderer.ok();
  made(ok ? Status::Ok() : Status(renderer.error()));
  if (!ok) return;
  while (true) {
    std::function<void(Renderer&)> draw;
    {
      std::unique_lock lock(mutex_);
      work_changed_.wait(lock, [&] { return stopping_ || !work_.empty(); });
      if (work_.empty()) return;  // stopping, and nothing left to draw; the context goes here
      draw = std::move(work_.front());
      work_.pop_front();
    }
    draw(*renderer.value());
  }
}

Result<RenderedPng> ContextPool::RenderOne(const Scene& scene, const RenderOptions& options) {
  auto drawn = std::make_shared<std::promise<Result<Frame>>>();
  std::future<Result<Frame>> result = drawn->get_future();
  {
    std::lock_guard lock(mutex_);
    // `scene` and `options` are used only before set_value, while this thread still waits.
    work_.push_back([&scene, &options, drawn](Renderer& r) { drawn->set_value(r.Render(scene, options)); });
  }
  work_changed_.notify_one();
  Result<Frame> frame = result.get();
  if (!frame.ok()) return frame.error();
  RULELAB_ASSIGN_OR_RETURN(std::string png, EncodePng(frame->image));
  return RenderedPng{std::move(png), frame->image.width, frame->image.height, std::move(frame->anchors)};
}

Result<RenderedPng> ContextPool::RenderPng(const Scene& scene, const RenderOptions& options) {
  RULELAB_RETURN_IF_ERROR(ValidateOptions(options));
  return RenderOne(scene, options);
}

Result<std::vector<RenderedPng>> ContextPool::RenderFrames(const std::vector<Scene>& scenes,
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
