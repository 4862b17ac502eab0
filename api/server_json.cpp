#include "api/server_json.h"

#include <cmath>

#include "api/base64.h"

namespace rulelab::api {

namespace {

Json LabelsJson(const std::vector<PictureLabel>& labels) {
  Json list = Json::array();
  for (const auto& l : labels) {
    list.push_back({{"id", l.id}, {"x", std::round(l.x * 10) / 10}, {"y", std::round(l.y * 10) / 10}, {"visible", l.visible}});
  }
  return list;
}

Json SessionJson(const SessionSummary& s) {
  Json j = {{"id", s.id},       {"created", s.created}, {"config", s.request ? ToJson(*s.request) : Json()},
            {"steps", s.steps}, {"busy", s.busy},       {"has_world", s.has_world}};
  if (s.request && !s.request->name.empty()) j["name"] = s.request->name;
  if (!s.damaged.empty()) j["damaged"] = s.damaged;
  if (s.steps_left) j["steps_left"] = *s.steps_left;
  if (s.failed) j["failed"] = true;
  if (s.last_step) j["last_step"] = ToJson(*s.last_step);
  return j;
}

Json JobJson(const JobStatus& job) {
  Json j = {{"id", job.id}, {"session", job.session}, {"steps", job.steps}, {"done", job.done}, {"state", job.state}};
  if (!job.error.empty()) j["error"] = job.error;
  return j;
}

}  // namespace

std::string ErrorBody(const Error& e) { return ErrorJson(e).dump(); }

std::string ErrorBody(const std::string& code, const std::string& message, const std::string& field) {
  return ErrorJson(code, message, field).dump();
}

std::string SessionBody(const SessionSummary& s) { return SessionJson(s).dump(); }

std::string SessionListBody(const std::vector<SessionSummary>& all) {
  Json list = Json::array();
  for (const auto& s : all) list.push_back(SessionJson(s));
  return Json({{"sessions", list}}).dump();
}

std::string StepBody(const HistoryRecord& r) { return Json({{"step", ToJson(r)}}).dump(); }

std::string StateBody(int64_t step, const Vocabulary& v, const State& state, const Facts* facts) {
  Json derived = Json::array();
  if (facts != nullptr) {
    for (SymbolId d : v.derivation_order()) {
      if (v.at(d).is_predicate()) {
        for (const auto& a : facts->TrueAtoms(d)) derived.push_back(ToJson(v, a));
      } else {
        for (const auto& value : facts->Values(d)) {
          Json j = ToJson(v, value.atom);
          j["value"] = value.value;
          derived.push_back(j);
        }
      }
    }
  }
  return Json({{"step", step}, {"state", ToJson(v, state)}, {"derived", derived}, {"text", ToString(v, state)}}).dump();
}

std::string RulesBody(int64_t step, const Vocabulary& v, const RuleSet& rules, const std::vector<int>& changed,
                      const std::vector<double>& covered) {
  Json j = ToJson(v, rules);
  Json texts = Json::array();
  for (const Rule& r : rules.rules) texts.push_back(FormatRule(v, r));
  Json body = {{"step", step}, {"rules", j["rules"]}, {"default_rule", j["default_rule"]}, {"changed", changed}, {"text", texts}};
  if (covered.size() == rules.rules.size() && !covered.empty()) body["covered"] = covered;
  return body.dump();
}

std::string ExperiencesBody(size_t total, long long offset, long long limit, const Vocabulary& v,
                            const std::vector<Experience>& page) {
  return Json({{"total", total}, {"offset", offset}, {"limit", limit}, {"experiences", ToJson(v, page)}}).dump();
}

std::string ActionsBody(const Vocabulary& v, const std::vector<GroundAtom>& actions) {
  Json list = Json::array();
  for (const auto& a : actions) list.push_back(ToString(v, a));
  return Json({{"actions", list}}).dump();
}

std::string SessionHelloEvent(const std::string& id, int64_t steps) {
  return Json({{"id", id}, {"steps", steps}}).dump();
}

std::string SessionDeletedEvent(const std::string& id) { return Json({{"id", id}}).dump(); }

std::string JobText(const JobStatus& j) { return JobJson(j).dump(); }

std::string JobBody(const JobStatus& j) { return Json({{"job", JobJson(j)}}).dump(); }

std::string HealthBody(size_t sessions) {
  return Json({{"status", "ok"}, {"sessions", sessions}, {"version", "0.1.0"}}).dump();
}

std::string LabelsText(const std::vector<PictureLabel>& labels) { return LabelsJson(labels).dump(); }

std::string ReplayBody(int64_t step, int fps, int width, int height, const std::vector<ReplayFrame>& frames) {
  Json list = Json::array();
  for (const auto& f : frames) list.push_back({{"png", Base64(f.png)}, {"labels", LabelsJson(f.labels)}});
  return Json({{"step", step}, {"fps", fps}, {"width", width}, {"height", height}, {"frames", list}}).dump();
}

}  // namespace rulelab::api
