// Pictures of a session's desk world: snapshots (PNG, with the objects' label anchors) and
// the replay of its last action, drawn by OSMesa renderers made on the first request for one.
//
// The last picture of each session is kept: the same step, size and camera give the same bytes
// (rendering is deterministic), so readers polling a session share one render per step.
//
// This header names no render/ type, so that the files that include httplib.h never include
// render/camera.h: that brings in Eigen, and httplib.h's <resolv.h> defines a macro `_res`
// that breaks Eigen 3.4 when it comes first. pictures.cpp includes render/ and not httplib.
//
// Thread-safe.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "engine/core/result.h"
#include "engine/world/scene.h"
#include "server/options.h"

namespace rulelab::render {
class RendererPool;
}

namespace rulelab::server {

// The label id of the gripper (not an object of the world): the page marks it, selects nothing.
inline constexpr ObjectId kGripperLabel = -1;

// A picture as a request asks for it (?width=&height=&camera=).
struct PictureRequest {
  int width = 640;
  int height = 480;
  std::string camera = "front";  // a preset: front, top, side
};

struct PictureBounds {
  int min_width, max_width, min_height, max_height;
};

struct Snapshot {
  std::string png;
  std::string labels;  // JSON (api::LabelsText)
};

class Pictures {
 public:
  Pictures();
  ~Pictures();

  // The sizes a request may ask for: the renderer's, within the server's limits.
  static PictureBounds Bounds(const ServerLimits& limits);

  // The picture of `scene`, the scene of session `session` at step `step`. Fails with
  // InvalidArgument (field "camera") for an unknown camera, or as the renderer fails.
  Result<Snapshot> Take(const std::string& session, int64_t step, const Scene& scene, const PictureRequest& r);
  // The body of GET .../replay (api::ReplayBody): `frames` (at most render::kMaxReplayFrames
  // are drawn) framed by the camera for `scene`, the session's scene now.
  Result<std::string> Replay(int64_t step, const Scene& scene, std::vector<Scene> frames, const PictureRequest& r);
  // Drops what is kept for session `session` (it was deleted).
  void Forget(const std::string& session);

 private:
  // The renderers, made on first use: the one place that makes them.
  Result<render::RendererPool*> Renderers();

  std::mutex mu_;  // guards the two below
  std::unique_ptr<render::RendererPool> renderers_;
  struct Cached {
    std::string key;  // "<step> <width> <height> <camera>"
    Snapshot picture;
  };
  std::map<std::string, Cached> cache_;  // by session
};

}  // namespace rulelab::server
