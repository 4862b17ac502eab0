// Rendering on several threads at once: one renderer per thread, and the shared pool, give
// byte-identical PNGs to the same scenes rendered one at a time; action replay.
#include <latch>
#include <thread>

#include "render/renderer_pool.h"
#include "tests/render/render_test_support.h"
#include "tests/render/scenes.h"

namespace rulelab::render {
namespace {

using testing::SharedRenderer;

struct Job {
  Scene scene;
  RenderOptions options;
};

RenderOptions With(const Scene& scene, const char* preset, int width, int height) {
  RenderOptions o;
  o.width = width;
  o.height = height;
  o.camera = CameraPreset(preset, scene).value();
  return o;
}

// Four different scenes, cameras and sizes.
std::vector<Job> Jobs() {
  std::vector<Job> jobs;
  for (auto [scene, preset, w, h] : {std::tuple{testing::TowerScene(), "front", 320, 240},
                                     {testing::BoxesScene(), "top", 400, 300},
                                     {testing::GripperScene(), "side", 256, 256},
                                     {testing::ThesisScene(), "front", 640, 480}}) {
    jobs.push_back({scene, With(scene, preset, w, h)});
  }
  return jobs;
}

std::string MustRenderPng(Renderer& r, const Job& job) {
  auto frame = r.Render(job.scene, job.options);
  if (!frame.ok()) return "error: " + frame.error().message();
  auto png = EncodePng(frame->image);
  return png.ok() ? std::move(png).value() : "error: " + png.error().message();
}

// The PNGs of the jobs rendered one at a time on one renderer; checked to be distinct images.
std::vector<std::string> SequentialReference(const std::vector<Job>& jobs) {
  std::vector<std::string> out;
  for (const Job& job : jobs) out.push_back(MustRenderPng(SharedRenderer(), job));
  for (size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].rfind("error", 0), std::string::npos) << out[i];
    for (size_t j = 0; j < i; ++j) EXPECT_NE(out[i], out[j]) << "jobs " << i << " and " << j << " look the same";
  }
  return out;
}

constexpr int kRounds = 3;  // each thread renders its scene this often, so that the threads overlap

TEST(ConcurrencyTest, FourThreadsWithOwnRenderersMatchSequentialRendering) {
  const std::vector<Job> jobs = Jobs();
  const std::vector<std::string> reference = SequentialReference(jobs);
  std::vector<std::unique_ptr<Renderer>> renderers;
  for (size_t i = 0; i < jobs.size(); ++i) {
    ASSERT_OK_AND_ASSIGN(auto r, Renderer::Create());
    renderers.push_back(std::move(r));
  }
  std::vector<std::vector<std::string>> got(jobs.size());
  std::latch start(ptrdiff_t(jobs.size()));
  std::vector<std::thread> threads;
  for (size_t i = 0; i < jobs.size(); ++i) {
    threads.emplace_back([&, i] {
      start.arrive_and_wait();
      for (int k = 0; k < kRounds; ++k) got[i].push_back(MustRenderPng(*renderers[i], jobs[i]));
    });
  }
  for (auto& t : threads) t.join();
  for (size_t i = 0; i < jobs.size(); ++i)
    for (int k = 0; k < kRounds; ++k) EXPECT_TRUE(got[i][k] == reference[i]) << "job " << i << " round " << k;
}

TEST(ConcurrencyTest, PoolSharedByMoreThreadsThanRenderersMatchesSequentialRendering) {
  const std::vector<Job> jobs = Jobs();
  const std::vector<std::string> reference = SequentialReference(jobs);
  ASSERT_OK_AND_ASSIGN(auto pool, RendererPool::Create(2));  // 4 threads wait their turn for 2 renderers
  std::vector<std::vector<Result<RenderedPng>>> got(jobs.size());
  std::latch start(ptrdiff_t(jobs.size()));
  std::vector<std::thread> threads;
  for (size_t i = 0; i < jobs.size(); ++i) {
    threads.emplace_back([&, i] {
      start.arrive_and_wait();
      for (int k = 0; k < kRounds; ++k) got[i].push_back(pool->RenderPng(jobs[i].scene, jobs[i].options));
    });
  }
  for (auto& t : threads) t.join();
  for (size_t i = 0; i < jobs.size(); ++i) {
    for (int k = 0; k < kRounds; ++k) {
      ASSERT_OK(got[i][k]);
      EXPECT_TRUE(got[i][k]->png == reference[i]) << "job " << i << " round " << k;
      EXPECT_EQ(got[i][k]->width, jobs[i].options.width);
      EXPECT_EQ(got[i][k]->height, jobs[i].options.height);
      EXPECT_EQ(got[i][k]->anchors.size(), jobs[i].scene.objects.size());
    }
  }
}

// The frames of an action: a block dropped onto the tower, settling over 12 frames.
std::vector<Scene> DropFrames() {
  std::vector<Scene> frames;
  for (int k = 0; k < 12; ++k) {
    Scene s = testing::TowerScene();
    testing::AddBlock(s, 66, -0.10f, 0.05f, 3 * testing::kBlock + 0.2f * float(11 - k) / 11.0f, PaletteColour(6));
    frames.push_back(std::move(s));
  }
  return frames;
}

TEST(ConcurrencyTest, ReplayFramesEqualSingleRendersInOrder) {
  const std::vector<Scene> frames = DropFrames();
  ASSERT_OK_AND_ASSIGN(auto pool, RendererPool::Create(2));
  const RenderOptions o = With(frames[0], "front", 320, 240);
  ASSERT_OK_AND_ASSIGN(const std::vector<RenderedPng> replay, pool->RenderFrames(frames, o));
  ASSERT_EQ(replay.size(), frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    ASSERT_OK_AND_ASSIGN(const RenderedPng single, pool->RenderPng(frames[i], o));
    EXPECT_TRUE(replay[i].png == single.png) << "frame " << i;
    EXPECT_EQ(replay[i].anchors, single.anchors) << "frame " << i;
    if (i > 0) {
      EXPECT_NE(replay[i].png, replay[i - 1].png) << "frames " << i - 1 << " and " << i;
    }
  }
  // The falling block's label moves down the picture as it falls.
  EXPECT_LT(replay.front().anchors.back().y, replay.back().anchors.back().y);
  ASSERT_OK_AND_ASSIGN(const std::vector<RenderedPng> none, pool->RenderFrames({}, o));
  EXPECT_TRUE(none.empty());
}

TEST(ConcurrencyTest, ReplayErrors) {
  ASSERT_OK_AND_ASSIGN(auto pool, RendererPool::Create(2));
  std::vector<Scene> frames = DropFrames();
  RenderOptions o = With(frames[0], "front", 320, 240);
  frames[3].parts[0].size[1] = -1;
  auto bad_frame = pool->RenderFrames(frames, o);
  ASSERT_FALSE(bad_frame.ok());
  EXPECT_EQ(bad_frame.error().field(), "scene");
  EXPECT_EQ(bad_frame.error().message().rfind("frame 3: ", 0), 0u) << bad_frame.error().message();

  auto too_many = pool->RenderFrames(std::vector<Scene>(kMaxReplayFrames + 1), o);
  ASSERT_FALSE(too_many.ok());
  EXPECT_EQ(too_many.error().field(), "frames");

  o.width = 10000;
  auto bad_size = pool->RenderFrames(DropFrames(), o);
  ASSERT_FALSE(bad_size.ok());
  EXPECT_EQ(bad_size.error().field(), "width");
  auto bad_single = pool->RenderPng(frames[0], o);
  ASSERT_FALSE(bad_single.ok());
  EXPECT_EQ(bad_single.error().field(), "width");
}

TEST(ConcurrencyTest, PoolSize) {
  for (int size : {-1, kMaxPoolSize + 1}) {
    auto pool = RendererPool::Create(size);
    ASSERT_FALSE(pool.ok());
    EXPECT_EQ(pool.error().field(), "size");
  }
  const int cores = int(std::thread::hardware_concurrency());
  EXPECT_EQ(RendererPool::DefaultSize(), std::clamp(cores, 1, 8));
  ASSERT_OK_AND_ASSIGN(auto pool, RendererPool::Create());
  EXPECT_EQ(pool->size(), RendererPool::DefaultSize());
}

}  // namespace
}  // namespace rulelab::render
