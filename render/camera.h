// The renderer's camera: an orbit around a target, given by azimuth, elevation and distance,
// with named presets that frame a scene. Plain data, no GL and no Eigen: the matrices the
// renderer draws with are in render/camera_math.h, private to render/.
//
// Angles are in degrees in the scene's frame (metres, z up, engine/world/scene.h). The camera
// looks at `target` from
//   target + distance * (sin(az) cos(el), -cos(az) cos(el), sin(el)),
// so azimuth 0 looks from the front (the -y side) towards +y, azimuth 90 from the +x side, and
// elevation 90 would look straight down. The image's "up" is the world's +z projected, or +y
// when looking down. Elevation is limited to [-89, 89] so that "up" is always defined.
#pragma once

#include <array>
#include <string>

#include "engine/core/result.h"
#include "engine/world/scene.h"

namespace rulelab::render {

struct Camera {
  float azimuth_deg = 0.0f;     // any finite value; 0 = front, 90 = from +x
  float elevation_deg = 30.0f;  // [-89, 89]
  float distance = 3.0f;        // metres from target to eye; > 0
  Vec3 target{0.0f, 0.0f, 0.0f};
  float fov_deg = 40.0f;        // vertical field of view, [10, 120]
};

inline constexpr float kMinElevationDeg = -89.0f;
inline constexpr float kMaxElevationDeg = 89.0f;
inline constexpr float kMinFovDeg = 10.0f;
inline constexpr float kMaxFovDeg = 120.0f;

// The presets CameraPreset knows, in the order a user interface should list them.
inline constexpr std::array<const char*, 3> kCameraPresetNames = {"front", "top", "side"};

// Ok, or InvalidArgument naming the bad field ("camera.azimuth_deg", "camera.distance", ...):
// every value finite, distance > 0, elevation and field of view in their ranges.
Status ValidateCamera(const Camera& camera);

// A camera named `name` ("front", "top" or "side") aimed at scene.focus from far enough that a
// sphere of radius scene.extent around the focus fits the vertical field of view (and so any
// image at least as wide as it is tall). Fails with InvalidArgument (field "camera") for an
// unknown name, and (field "scene") when the scene's focus or extent is not finite or extent <= 0.
Result<Camera> CameraPreset(const std::string& name, const Scene& scene);

}  // namespace rulelab::render
