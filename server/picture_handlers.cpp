// Handlers of a session's pictures: the snapshot, the replay of its last action, and the replay
// of an episode of a planning session (its start, then the world after each step).
#include "server/handlers.h"
#include "server/http.h"

namespace rulelab::server {

namespace {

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

// What a picture is of: the session, its scene now and the size and camera asked for; or
// nothing, after answering what is wrong.
struct PictureOf {
  std::shared_ptr<Session> session;
  Scene scene;
  PictureRequest request;
};
std::optional<PictureOf> PictureOr4xx(Services& s, const httplib::Request& req, httplib::Response& res) {
  auto session = SessionOr404(s, req, res);
  if (!session) return std::nullopt;
  std::optional<Scene> scene = session->CurrentScene();
  if (!scene) {
    SendError(res, Error::Semantic("this session's world has no picture (only desk worlds do)"));
    return std::nullopt;
  }
  auto request = PictureRequestOf(req, s.options.limits);
  if (!request.ok()) {
    SendError(res, request.error());
    return std::nullopt;
  }
  return PictureOf{std::move(session), *std::move(scene), std::move(request).value()};
}

}  // namespace

void GetSnapshot(Services& s, const httplib::Request& req, httplib::Response& res) {
  auto p = PictureOr4xx(s, req, res);
  if (!p) return;
  // The step and the scene are read together enough: a step published in between only makes
  // the cache key name the older step for the newer picture once, which the next step replaces.
  auto picture = s.pictures.Take(p->session->id(), p->session->steps(), p->scene, p->request);
  if (!picture.ok()) return SendError(res, picture.error());
  res.set_header("Cache-Control", "no-store");
  res.set_header("X-Rulelab-Labels", picture.value().labels);
  res.set_content(std::move(picture.value().png), "image/png");
}

void GetReplay(Services& s, const httplib::Request& req, httplib::Response& res) {
  auto p = PictureOr4xx(s, req, res);
  if (!p) return;
  auto body = s.pictures.Replay(p->session->steps(), p->scene, p->session->LastActionFrames(), p->request);
  if (!body.ok()) return SendError(res, body.error());
  SendJson(res, 200, std::move(body).value());
}

void GetEpisodeReplay(Services& s, const httplib::Request& req, httplib::Response& res) {
  auto p = PictureOr4xx(s, req, res);
  if (!p) return;
  const std::string index_text = req.matches[2];
  if (index_text.empty() || index_text.size() > 9 ||
      index_text.find_first_not_of("0123456789") != std::string::npos) {
    return SendError(res, 404, "not_found", "no episode '" + index_text + "'");
  }
  const int index = std::stoi(index_text);
  std::vector<Scene> scenes = p->session->EpisodeScenes(index);
  if (scenes.empty()) {
    return SendError(res, 404, "not_found",
                     "no scenes of episode " + index_text + " (the last " +
                         std::to_string(Session::kKeptEpisodeScenes) + " episodes of a planning session are kept)");
  }
  const Scene first = scenes.front();
  auto body = s.pictures.Replay(p->session->steps(), first, std::move(scenes), p->request);
  if (!body.ok()) return SendError(res, body.error());
  SendJson(res, 200, std::move(body).value());
}

}  // namespace rulelab::server
