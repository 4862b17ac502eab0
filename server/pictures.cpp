#include "server/pictures.h"

#include "api/server_json.h"
#include "render/module.h"

namespace rulelab::server {

namespace {

std::vector<api::PictureLabel> Labels(const std::vector<render::LabelAnchor>& anchors) {
  std::vector<api::PictureLabel> labels;
  labels.reserve(anchors.size());
  for (const auto& a : anchors) labels.push_back({a.id, a.x, a.y, a.visible});
  return labels;
}

Result<render::RenderOptions> Options(const Scene& scene, const PictureRequest& r) {
  render::RenderOptions o;
  o.width = r.width;
  o.height = r.height;
  auto camera = render::CameraPreset(r.camera, scene);
  if (!camera.ok()) return Error::InvalidArgument("camera: one of front, top, side", "camera");
  o.camera = camera.value();
  return o;
}

// The scene with the labels the page shows: the gripper gets one (id kGripperLabel, above its
// palm), and the table's goes to the front left corner of its top, where no object stands (at
// the front edge's middle it sat beside whatever stood there).
Scene Labelled(const Scene& scene) {
  Scene out = scene;
  const ScenePart* top = nullptr;
  const ScenePart* palm = nullptr;
  for (const ScenePart& p : scene.parts) {
    if (p.role == "table" && (!top || p.size[0] * p.size[1] > top->size[0] * top->size[1])) top = &p;
    if (p.role == "gripper" && (!palm || p.position[2] > palm->position[2])) palm = &p;
  }
  for (SceneObject& o : out.objects) {
    if (o.kind == "table" && top) {
      o.anchor = {top->position[0] - 0.5f * top->size[0] + 0.06f, top->position[1] - 0.5f * top->size[1] + 0.04f,
                  top->position[2] + 0.5f * top->size[2]};
    }
  }
  if (palm) {
    out.objects.push_back(
        {kGripperLabel, "gripper", {palm->position[0], palm->position[1], palm->position[2] + 0.5f * palm->size[2]}});
  }
  return out;
}

}  // namespace

Pictures::Pictures() = default;
Pictures::~Pictures() = default;

PictureBounds Pictures::Bounds(const ServerLimits& limits) {
  return {render::kMinImageWidth, std::min(limits.max_image_width, render::kMaxImageWidth), render::kMinImageHeight,
          std::min(limits.max_image_height, render::kMaxImageHeight)};
}

Result<render::RendererPool*> Pictures::Renderers() {
  std::lock_guard<std::mutex> lock(mu_);
  if (!renderers_) {
    // One renderer: on 2 cores two are no faster in all, and with two drawing at once llvmpipe
    // (Mesa 22.3.6) crashed under the load benchmark (docs/renderer.md). Rendering is work,
    // below the HTTP threads' priority: nice 5, which llvmpipe's own threads inherit.
    auto pool = render::LoadRendererPool(1, 5);  // the renderer module, opened at the first picture
    if (!pool.ok()) return Error::Internal("the renderer could not start: " + pool.error().message());
    renderers_ = std::move(pool).value();
  }
  return renderers_.get();
}

Result<Snapshot> Pictures::Take(const std::string& session, int64_t step, const Scene& scene, const PictureRequest& r) {
  RULELAB_ASSIGN_OR_RETURN(render::RenderOptions options, Options(scene, r));
  const std::string key =
      std::to_string(step) + " " + std::to_string(r.width) + " " + std::to_string(r.height) + " " + r.camera;
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = cache_.find(session);
    if (it != cache_.end() && it->second.key == key) return it->second.picture;
  }
  RULELAB_ASSIGN_OR_RETURN(render::RendererPool * pool, Renderers());
  RULELAB_ASSIGN_OR_RETURN(render::RenderedPng png, pool->RenderPng(Labelled(scene), options));
  Snapshot picture{std::move(png.png), api::LabelsText(Labels(png.anchors))};
  std::lock_guard<std::mutex> lock(mu_);
  cache_[session] = {key, picture};
  return picture;
}

void Pictures::Forget(const std::string& session) {
  std::lock_guard<std::mutex> lock(mu_);
  cache_.erase(session);
}

Result<std::string> Pictures::Replay(int64_t step, const Scene& scene, std::vector<Scene> frames,
                                     const PictureRequest& r) {
  RULELAB_ASSIGN_OR_RETURN(render::RenderOptions options, Options(scene, r));
  if (frames.size() > render::kMaxReplayFrames) frames.resize(render::kMaxReplayFrames);
  for (Scene& f : frames) f = Labelled(f);
  std::vector<api::ReplayFrame> drawn;
  if (!frames.empty()) {
    RULELAB_ASSIGN_OR_RETURN(render::RendererPool * pool, Renderers());
    RULELAB_ASSIGN_OR_RETURN(std::vector<render::RenderedPng> pngs, pool->RenderFrames(frames, options));
    for (auto& p : pngs) drawn.push_back({std::move(p.png), Labels(p.anchors)});
  }
  return api::ReplayBody(step, 10, r.width, r.height, drawn);
}

}  // namespace rulelab::server
