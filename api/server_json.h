// The bodies of the server's answers (api/openapi.yaml), as JSON text, built from plain data so
// that server/ writes no JSON itself: sessions and their reads, jobs, health, pictures, errors,
// and the data of the events a session's stream sends. Experiments are in experiment_json.h.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "api/session_json.h"
#include "engine/logic/facts.h"

namespace rulelab::api {

// ---- errors ----------------------------------------------------------------------------------

// {"error":{"code":"busy","message":"...","field":null}}: the one error body. ErrorJson (in
// json_mapping.h) names the code of an Error; the server adds codes of its own (busy, ...).
std::string ErrorBody(const Error& e);
std::string ErrorBody(const std::string& code, const std::string& message, const std::string& field = "");

// ---- sessions --------------------------------------------------------------------------------

// What a researcher writes on a session (PATCH /api/v1/sessions/{id}).
struct SessionNotes {
  std::vector<std::string> tags;  // at most kMaxTags, each 1 to kMaxTagBytes of [A-Za-z0-9 _.:+-], no repeats
  std::string notes;              // at most kMaxNotesBytes
  static constexpr size_t kMaxTags = 16, kMaxTagBytes = 32, kMaxNotesBytes = 4000;
};
// The body of a PATCH: an object with "tags" (array of strings) and/or "notes" (string), nothing
// else; what it leaves out stays as in `current`. InvalidArgument naming the field ("tags",
// "tags[2]", "notes") when it breaks SessionNotes' limits.
Result<SessionNotes> SessionNotesFromBody(std::string_view body, const SessionNotes& current);
// The stored forms: tags as a JSON array; back (kInternal when malformed).
std::string TagsText(const std::vector<std::string>& tags);
Result<std::vector<std::string>> TagsFromText(std::string_view text);

struct SessionSummary {
  std::string id;
  double created = 0;
  const SessionRequest* request = nullptr;  // the session's own (not copied: it may hold an upload)
  int64_t steps = 0;
  bool busy = false;
  bool has_world = false;
  std::optional<size_t> steps_left;       // data sessions
  bool failed = false;
  std::optional<HistoryRecord> last_step;
  // A stored session that could not be restored: why (request is then null, config is null).
  std::string damaged;
  SessionNotes notes;  // the researcher's tags and notes (PATCH)
};
// {"id","created","config","steps","busy","has_world"[,"name"][,"steps_left"][,"failed"][,"last_step"]
//  [,"damaged"]}; a damaged session's config is null.
std::string SessionBody(const SessionSummary& s);
std::string SessionListBody(const std::vector<SessionSummary>& all);  // {"sessions":[...]}
std::string StepBody(const HistoryRecord& r);                         // {"step":record}
// {"step","state","derived","text"}: `facts` (the derived facts of `state`) may be null when
// they could not be derived; "derived" is then empty.
std::string StateBody(int64_t step, const Vocabulary& v, const State& state, const Facts* facts);
// {"step","rules","default_rule","changed","text"[,"covered"]}: "covered" (per rule, the
// experiences seen it covers) when given.
std::string RulesBody(int64_t step, const Vocabulary& v, const RuleSet& rules, const std::vector<int>& changed,
                      const std::vector<double>& covered = {});
// {"total","offset","limit","experiences"}
std::string ExperiencesBody(size_t total, long long offset, long long limit, const Vocabulary& v,
                            const std::vector<Experience>& page);
std::string ActionsBody(const Vocabulary& v, const std::vector<GroundAtom>& actions);  // {"actions":["grab(61)"...]}
std::string SessionHelloEvent(const std::string& id, int64_t steps);   // {"id","steps"}
std::string SessionDeletedEvent(const std::string& id);                // {"id"}

// ---- jobs ------------------------------------------------------------------------------------

struct JobStatus {
  std::string id;
  std::string session;
  int steps = 0;
  int done = 0;
  std::string state;  // "queued", "running", "done", "cancelled", "failed"
  std::string error;  // when failed
};
std::string JobText(const JobStatus& j);  // {"id","session","steps","done","state"[,"error"]}
std::string JobBody(const JobStatus& j);  // {"job":...}

// ---- health and pictures ---------------------------------------------------------------------

std::string HealthBody(size_t sessions);  // {"status":"ok","sessions","version"}

// Where an object's label goes in a picture (render::LabelAnchor, without the render types).
struct PictureLabel {
  ObjectId id = 0;
  float x = 0, y = 0;  // pixels; rounded to 0.1 (in float, as the renderer gives them) in the JSON
  bool visible = false;
};
std::string LabelsText(const std::vector<PictureLabel>& labels);  // [{"id","x","y","visible"}...]

struct ReplayFrame {
  std::string png;  // PNG bytes; Base64 in the JSON
  std::vector<PictureLabel> labels;
};
// {"step","fps","width","height","frames":[{"png","labels"}...]}
std::string ReplayBody(int64_t step, int fps, int width, int height, const std::vector<ReplayFrame>& frames);

}  // namespace rulelab::api
