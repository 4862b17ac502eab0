// The camera's math and presets, without GL.
#include "render/camera.h"
#include "render/camera_math.h"

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

#include "test_support.h"
#include "tests/render/scenes.h"

namespace rulelab::render {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

Eigen::Vector3f Apply(const Eigen::Matrix4f& m, const Eigen::Vector3f& p) {
  const Eigen::Vector4f h = m * p.homogeneous();
  return h.head<3>() / h.w();
}

TEST(CameraTest, EyeFollowsAzimuthAndElevation) {
  Camera c;
  c.target = {1, 2, 3};
  c.distance = 2;
  c.elevation_deg = 0;
  c.azimuth_deg = 0;  // from the front: the -y side
  EXPECT_TRUE(EyePosition(c).isApprox(Eigen::Vector3f(1, 0, 3), 1e-5f));
  c.azimuth_deg = 90;  // from +x
  EXPECT_TRUE(EyePosition(c).isApprox(Eigen::Vector3f(3, 2, 3), 1e-5f));
  c.azimuth_deg = 0;
  c.elevation_deg = 89;  // nearly straight down
  const Eigen::Vector3f eye = EyePosition(c);
  EXPECT_NEAR(eye.z(), 3 + 2 * std::sin(89 * 3.14159265f / 180), 1e-5f);
  EXPECT_NEAR((eye - Eigen::Vector3f(1, 2, 3)).norm(), 2.0f, 1e-5f);
}

TEST(CameraTest, ViewMatrixPutsTargetAheadAndZUp) {
  Camera c;
  c.target = {0.5f, -0.25f, 0.1f};
  c.azimuth_deg = 37;
  c.elevation_deg = 20;
  c.distance = 3;
  const Eigen::Matrix4f view = ViewMatrix(c);
  EXPECT_TRUE(Apply(view, EyePosition(c)).isZero(1e-5f));
  EXPECT_TRUE(Apply(view, {0.5f, -0.25f, 0.1f}).isApprox(Eigen::Vector3f(0, 0, -3), 1e-5f));
  // A point above the target appears above it on screen (positive y in eye space).
  EXPECT_GT(Apply(view, {0.5f, -0.25f, 0.6f}).y(), 0.1f);
}

TEST(CameraTest, ProjectionMapsTheFrustumToClipSpace) {
  Camera c;
  c.fov_deg = 60;
  const Eigen::Matrix4f p = ProjectionMatrix(c, 2.0f, 0.5f, 10.0f);
  EXPECT_NEAR(Apply(p, {0, 0, -0.5f}).z(), -1.0f, 1e-5f);
  EXPECT_NEAR(Apply(p, {0, 0, -10.0f}).z(), 1.0f, 1e-5f);
  // The top of the view at depth 1 is tan(30 degrees) up; the right edge twice as far out.
  const float t = std::tan(30 * 3.14159265f / 180);
  EXPECT_NEAR(Apply(p, {0, t, -1}).y(), 1.0f, 1e-5f);
  EXPECT_NEAR(Apply(p, {2 * t, 0, -1}).x(), 1.0f, 1e-5f);
}

TEST(CameraTest, ValidationNamesTheBadField) {
  EXPECT_TRUE(ValidateCamera(Camera{}).ok());
  const auto field = [](Camera c) {
    const Status s = ValidateCamera(c);
    EXPECT_FALSE(s.ok());
    if (s.ok()) return std::string();
    EXPECT_EQ(s.error().code(), ErrorCode::kInvalidArgument);
    return s.error().field();
  };
  Camera c;
  c.azimuth_deg = kNaN;
  EXPECT_EQ(field(c), "camera.azimuth_deg");
  c = {};
  c.azimuth_deg = kInf;
  EXPECT_EQ(field(c), "camera.azimuth_deg");
  c = {};
  c.elevation_deg = 89.5f;
  EXPECT_EQ(field(c), "camera.elevation_deg");
  c.elevation_deg = -90;
  EXPECT_EQ(field(c), "camera.elevation_deg");
  c = {};
  c.distance = 0;
  EXPECT_EQ(field(c), "camera.distance");
  c.distance = -1;
  EXPECT_EQ(field(c), "camera.distance");
  c.distance = kInf;
  EXPECT_EQ(field(c), "camera.distance");
  c = {};
  c.target = {0, kNaN, 0};
  EXPECT_EQ(field(c), "camera.target");
  c = {};
  c.fov_deg = 5;
  EXPECT_EQ(field(c), "camera.fov_deg");
  c.fov_deg = 170;
  EXPECT_EQ(field(c), "camera.fov_deg");
  // The limits themselves are valid; any azimuth is.
  c = {};
  c.elevation_deg = -89;
  c.fov_deg = 120;
  c.azimuth_deg = -720;
  EXPECT_TRUE(ValidateCamera(c).ok());
}

TEST(CameraTest, PresetsAimAtTheFocusAndFitTheExtent) {
  Scene scene = testing::TowerScene();
  scene.focus = {0.1f, 0.2f, 0.05f};
  scene.extent = 0.5f;
  for (const char* name : kCameraPresetNames) {
    SCOPED_TRACE(name);
    ASSERT_OK_AND_ASSIGN(const Camera c, CameraPreset(name, scene));
    EXPECT_TRUE(ValidateCamera(c).ok());
    EXPECT_EQ(c.target, scene.focus);
    // The bounding sphere subtends exactly the vertical field of view.
    EXPECT_NEAR(std::asin(scene.extent / c.distance), 0.5f * c.fov_deg * 3.14159265f / 180, 1e-5f);
  }
  ASSERT_OK_AND_ASSIGN(const Camera front, CameraPreset("front", scene));
  ASSERT_OK_AND_ASSIGN(const Camera side, CameraPreset("side", scene));
  ASSERT_OK_AND_ASSIGN(const Camera top, CameraPreset("top", scene));
  EXPECT_EQ(front.azimuth_deg, 0);
  EXPECT_EQ(side.azimuth_deg, 90);
  EXPECT_EQ(top.elevation_deg, kMaxElevationDeg);
  EXPECT_LT(front.elevation_deg, 45);
}

TEST(CameraTest, PresetErrors) {
  const Scene scene = testing::TowerScene();
  auto bad = CameraPreset("isometric", scene);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().field(), "camera");
  EXPECT_NE(bad.error().message().find("isometric"), std::string::npos);
  for (float extent : {0.0f, -1.0f, kNaN, kInf}) {
    Scene s = scene;
    s.extent = extent;
    auto r = CameraPreset("front", s);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().field(), "scene");
  }
  Scene s = scene;
  s.focus = {kNaN, 0, 0};
  EXPECT_FALSE(CameraPreset("top", s).ok());
}

}  // namespace
}  // namespace rulelab::render
