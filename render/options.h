// What a picture is asked for with, and what comes back with it, without GL: the image size and
// camera (RenderOptions) with their validation, the scene's validation, and where each object's
// label goes (LabelAnchor). Used by the programs that ask for pictures (the server, `rulelab
// render`) as well as by the renderer itself, so that bad input is refused before the renderer
// is loaded (render/module.h).
#pragma once

#include <cstddef>

#include "engine/core/result.h"
#include "engine/world/scene.h"
#include "render/camera.h"

namespace rulelab::render {

inline constexpr int kMinImageWidth = 64;
inline constexpr int kMinImageHeight = 64;
inline constexpr int kMaxImageWidth = 1920;
inline constexpr int kMaxImageHeight = 1080;
inline constexpr size_t kMaxSceneParts = 4096;

struct RenderOptions {
  int width = 640;   // pixels, [64, 1920]
  int height = 480;  // pixels, [64, 1080]
  Camera camera;     // CameraPreset frames a scene; the default suits a scene of extent ~1 m at the origin
};

// Ok, or InvalidArgument naming the bad field ("width", "height", or "camera.*").
Status ValidateOptions(const RenderOptions& options);

// Ok, or InvalidArgument (field "scene") when the scene has more than kMaxSceneParts parts, a
// part with a non-finite value, a negative size or a zero rotation, or a non-finite anchor.
// Rotations need not be normalised: the renderer normalises them.
Status ValidateScene(const Scene& scene);

// Where one object's label goes in a frame: the projection of its SceneObject::anchor.
struct LabelAnchor {
  ObjectId id = 0;
  // Pixel coordinates, origin at the image's top-left corner, x to the right, y down; pixel
  // (i, j) covers [i, i+1) x [j, j+1). Outside the image when the anchor is out of view; both 0
  // when the anchor is behind the camera.
  float x = 0.0f;
  float y = 0.0f;
  // In front of the camera, inside the image, and not hidden: the depth buffer at its pixel is
  // no nearer than the anchor, less a tolerance of 1 cm + 0.2 % of its distance (the anchor sits
  // on its object's surface). An object under another one, or inside a closed box, is hidden.
  bool visible = false;

  bool operator==(const LabelAnchor&) const = default;
};

}  // namespace rulelab::render
