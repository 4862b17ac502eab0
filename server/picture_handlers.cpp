// Handlers of a session's pictures: the snapshot and the replay of its last action.
#include "server/handlers.h"
#include "server/http.h"

namespace rulelab::server {

namespace {

constexpr const char* kNoPicture = "this session's world has no picture (only desk worlds do)";

// ?width=&height=&camera=, within the renderer's and the server's bounds (the camera is
// checked when the picture is taken: presets frame the scene).
Result<PictureRequest> PictureRequestOf(const httplib::Request& req, const ServerLimits& limits) {
  const PictureBounds b = Pictures::Bounds(limits);
  PictureRequest p;
  RULELAB_ASSIGN_OR_RETURN(long long width, IntParam(req, "width", p.width, b.min_width, b.max_width));
  RULELAB_ASSIGN_OR_RETURN(long long height, IntParam(req, "height", p.height, b.min_height, b.max_height));
  p.width = static_cast<int>(width);
  p.height = static_cast<int>(height);
  p.camera = Param(req, "camera", p.camera);
  return p;
}

}  // namespace

void GetSnapshot(Services& s, const httplib::Request& req, httplib::Response& res) {
  auto session = SessionOr404(s, req, res);
  if (!session) return;
  const std::optional<Scene> scene = session->CurrentScene();
  if (!scene) return SendError(res, Error::Semantic(kNoPicture));
  auto request = PictureRequestOf(req, s.options.limits);
  if (!request.ok()) return SendError(res, request.error());
  // The step and the scene are read together enough: a step published in between only makes
  // the cache key name the older step for the newer picture once, which the next step replaces.
  auto picture = s.pictures.Take(session->id(), session->steps(), *scene, request.value());
  if (!picture.ok()) return SendError(res, picture.error());
  res.set_header("Cache-Control", "no-store");
  res.set_header("X-Rulelab-Labels", picture.value().labels);
  res.set_content(std::move(picture.value().png), "image/png");
}

void GetReplay(Services& s, const httplib::Request& req, httplib::Response& res) {
  auto session = SessionOr404(s, req, res);
  if (!session) return;
  const std::optional<Scene> scene = session->CurrentScene();
  if (!scene) return SendError(res, Error::Semantic(kNoPicture));
  auto request = PictureRequestOf(req, s.options.limits);
  if (!request.ok()) return SendError(res, request.error());
  auto body = s.pictures.Replay(session->steps(), *scene, session->LastActionFrames(), request.value());
  if (!body.ok()) return SendError(res, body.error());
  SendJson(res, 200, std::move(body).value());
}

}  // namespace rulelab::server
