#include "render/camera_math.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace rulelab::render {
namespace {

constexpr float kDegToRad = std::numbers::pi_v<float> / 180.0f;

Eigen::Vector3f ToEigen(const Vec3& v) { return {v[0], v[1], v[2]}; }

}  // namespace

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
