#include "render/options.h"

#include <cmath>
#include <string>

namespace rulelab::render {
namespace {

bool Finite(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }
bool Finite(const Quat& q) {
  return std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]) && std::isfinite(q[3]);
}

}  // namespace

Status ValidateOptions(const RenderOptions& o) {
  if (o.width < kMinImageWidth || o.width > kMaxImageWidth)
    return Error::InvalidArgument("width must be in [64, 1920] pixels, not " + std::to_string(o.width), "width");
  if (o.height < kMinImageHeight || o.height > kMaxImageHeight)
    return Error::InvalidArgument("height must be in [64, 1080] pixels, not " + std::to_string(o.height), "height");
  return ValidateCamera(o.camera);
}

Status ValidateScene(const Scene& scene) {
  if (scene.parts.size() > kMaxSceneParts)
    return Error::InvalidArgument("scene has " + std::to_string(scene.parts.size()) + " parts; at most " +
                                      std::to_string(kMaxSceneParts) + " are drawn",
                                  "scene");
  for (size_t i = 0; i < scene.parts.size(); ++i) {
    const ScenePart& p = scene.parts[i];
    const std::string where = "scene part " + std::to_string(i) + " (" + p.role + ")";
    if (!Finite(p.position) || !Finite(p.rotation) || !Finite(p.colour))
      return Error::InvalidArgument(where + " has a non-finite value", "scene");
    const int axes = p.shape == PartShape::kSphere ? 1 : 3;  // a sphere uses only size[0]
    for (int k = 0; k < axes; ++k) {
      if (!std::isfinite(p.size[k])) return Error::InvalidArgument(where + " has a non-finite size", "scene");
      if (p.size[k] < 0) return Error::InvalidArgument(where + " has a negative size", "scene");
    }
    const float q2 = p.rotation[0] * p.rotation[0] + p.rotation[1] * p.rotation[1] +
                     p.rotation[2] * p.rotation[2] + p.rotation[3] * p.rotation[3];
    if (!(q2 > 1e-12f)) return Error::InvalidArgument(where + " has a zero rotation quaternion", "scene");
  }
  for (const SceneObject& o : scene.objects)
    if (!Finite(o.anchor))
      return Error::InvalidArgument("scene object " + std::to_string(o.id) + " has a non-finite anchor", "scene");
  return Status::Ok();
}

}  // namespace rulelab::render
