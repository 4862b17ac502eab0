#include "render/camera.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace rulelab::render {
namespace {

constexpr float kDegToRad = std::numbers::pi_v<float> / 180.0f;

bool Finite(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

Eigen::Vector3f ToEigen(const Vec3& v) { return {v[0], v[1], v[2]}; }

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

Eigen::Vector3f EyePosition(const Camera& c) {
  const float az = c.azimuth_deg * kDegToRad;
  const float el = c.elevation_deg * kDegToRad;
  const Eigen::Vector3f dir(std::sin(az) * std::cos(el), -std::cos(az) * std::cos(el), std::sin(el));
  return ToEigen(c.target) + c.distance * dir;
}

Eigen::Matrix4f LookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& centre, const Eigen::Vector3f& up) {
  const Eigen::Vector3f f = (centre - eye).normalized();
  const Eigen::Vector3f s = f.cross(up).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4f ViewMatrix(const Camera& c) {
  // With |elevation| <= 89 degrees the view direction is never parallel to +z.
  return LookAt(EyePosition(c), ToEigen(c.target), Eigen::Vector3f::UnitZ());
}

Eigen::Matrix4f ProjectionMatrix(const Camera& c, float aspect, float near_m, float far_m) {
  const float t = 1.0f / std::tan(0.5f * c.fov_deg * kDegToRad);
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = (far_m + near_m) / (near_m - far_m);
  p(2, 3) = 2.0f * far_m * near_m / (near_m - far_m);
  p(3, 2) = -1.0f;
  return p;
}

}  // namespace rulelab::render
