#include "render/camera.h"

#include <cmath>
#include <numbers>

namespace rulelab::render {
namespace {

constexpr float kDegToRad = std::numbers::pi_v<float> / 180.0f;

bool Finite(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

}  // namespace

Status ValidateCamera(const Camera& c) {
  if (!std::isfinite(c.azimuth_deg))
    return Error::InvalidArgument("camera azimuth must be a finite number of degrees", "camera.azimuth_deg");
  if (!std::isfinite(c.elevation_deg) || c.elevation_deg < kMinElevationDeg || c.elevation_deg > kMaxElevationDeg)
    return Error::InvalidArgument("camera elevation must be in [-89, 89] degrees", "camera.elevation_deg");
  if (!std::isfinite(c.distance) || c.distance <= 0.0f)
    return Error::InvalidArgument("camera distance must be a finite number of metres > 0", "camera.distance");
  if (!Finite(c.target))
    return Error::InvalidArgument("camera target must have finite coordinates", "camera.target");
  if (!std::isfinite(c.fov_deg) || c.fov_deg < kMinFovDeg || c.fov_deg > kMaxFovDeg)
    return Error::InvalidArgument("camera field of view must be in [10, 120] degrees", "camera.fov_deg");
  return Status::Ok();
}

Result<Camera> CameraPreset(const std::string& name, const Scene& scene) {
  if (!Finite(scene.focus) || !std::isfinite(scene.extent) || scene.extent <= 0.0f)
    return Error::InvalidArgument("scene focus must be finite and its extent > 0 to frame a camera", "scene");
  Camera c;
  c.target = scene.focus;
  // The bounding sphere touches the top and bottom of the view at this distance.
  c.distance = scene.extent / std::sin(0.5f * c.fov_deg * kDegToRad);
  if (name == "front") {
    c.azimuth_deg = 0.0f;
    c.elevation_deg = 30.0f;
  } else if (name == "side") {
    c.azimuth_deg = 90.0f;
    c.elevation_deg = 30.0f;
  } else if (name == "top") {
    c.azimuth_deg = 0.0f;
    c.elevation_deg = kMaxElevationDeg;
  } else {
    return Error::InvalidArgument("unknown camera preset '" + name + "' (front, top, side)", "camera");
  }
  return c;
}

}  // namespace rulelab::render
