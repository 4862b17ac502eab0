#include "api/plan_json.h"

#include "api/json_mapping.h"

namespace rulelab::api {

namespace {

using namespace check;

Result<plan::PlannerKind> PlannerKindFromJson(const Json& j, const std::string& path) {
  RULELAB_ASSIGN_OR_RETURN(std::string name, GetString(j, path));
  const std::optional<plan::PlannerKind> kind = plan::ParsePlannerKind(name);
  if (!kind) return Bad(path, "unknown planner '" + name + "' (prada, a-prada or uct)");
  return *kind;
}

// The planner's budget and look-ahead a session may ask for: enough for the planners' own
// defaults many times over, bounded so that one request cannot hold a worker for minutes.
constexpr int kMaxHorizon = 20;
constexpr int kMaxSamples = 20000;

}  // namespace

const char* PolicyKindName(PolicyKind kind) { return kind == PolicyKind::kPlan ? "plan" : "random"; }

Result<PolicyRequest> PolicyRequestFromJson(const Json& j) {
  PolicyRequest p;
  if (!j.is_object()) return Bad("policy", "expected an object");
  std::string kind = "random";
  if (j.contains("kind")) {
    RULELAB_ASSIGN_OR_RETURN(kind, GetString(j["kind"], "policy.kind"));
  }
  if (kind == "random") {
    RULELAB_RETURN_IF_ERROR(CheckObject(j, "policy", {"kind"}));
    return p;
  }
  if (kind != "plan") return Bad("policy.kind", "unknown policy '" + kind + "' (random or plan)");
  p.kind = PolicyKind::kPlan;
  RULELAB_RETURN_IF_ERROR(CheckObject(j, "policy", {"kind", "task", "planner", "explore", "random_steps", "max_steps",
                                                    "reset_walk", "horizon", "samples"}));
  if (j.contains("task")) {
    RULELAB_ASSIGN_OR_RETURN(p.task, GetString(j["task"], "policy.task"));
    if (p.task.empty() || p.task.size() > 2000) return Bad("policy.task", "expected a task of 1 to 2000 characters");
  }
  if (j.contains("planner")) {
    RULELAB_ASSIGN_OR_RETURN(p.planner, PlannerKindFromJson(j["planner"], "policy.planner"));
  }
  if (j.contains("explore")) {
    RULELAB_ASSIGN_OR_RETURN(p.explore, GetNumber(j["explore"], "policy.explore"));
    if (p.explore < 0 || p.explore > 1) return Bad("policy.explore", "must be in [0, 1]");
  }
  auto integer = [&](const char* key, int& out, long long lo, long long hi) -> Status {
    if (!j.contains(key)) return Status::Ok();
    RULELAB_ASSIGN_OR_RETURN(long long v, GetInteger(j[key], std::string("policy.") + key, lo, hi));
    out = static_cast<int>(v);
    return Status::Ok();
  };
  RULELAB_RETURN_IF_ERROR(integer("random_steps", p.random_steps, 0, 1000000));
  RULELAB_RETURN_IF_ERROR(integer("max_steps", p.max_steps, 1, 10000));
  RULELAB_RETURN_IF_ERROR(integer("reset_walk", p.reset_walk, 0, 1000));
  RULELAB_RETURN_IF_ERROR(integer("horizon", p.horizon, 1, kMaxHorizon));
  RULELAB_RETURN_IF_ERROR(integer("samples", p.samples, 1, kMaxSamples));
  return p;
}

Json ToJson(const PolicyRequest& p) {
  if (p.kind == PolicyKind::kRandom) return {{"kind", "random"}};
  return {{"kind", "plan"},
          {"task", p.task},
          {"planner", plan::PlannerKindName(p.planner)},
          {"explore", p.explore},
          {"random_steps", p.random_steps},
          {"max_steps", p.max_steps},
          {"reset_walk", p.reset_walk},
          {"horizon", p.horizon},
          {"samples", p.samples}};
}

plan::PlannerParameters PlannerParametersOf(const PolicyRequest& p) {
  plan::PlannerParameters params;
  params.kind = p.planner;
  params.horizon = p.horizon;
  params.samples = p.samples;
  return params;
}

plan::AgentParameters AgentParametersOf(const PolicyRequest& p, uint64_t seed) {
  plan::AgentParameters a;
  a.max_steps = p.max_steps;
  a.epsilon = p.explore;
  a.random_steps = p.random_steps;
  a.reset_walk = p.reset_walk;
  a.seed = seed;
  return a;
}

Result<PlanRequest> PlanRequestFromJson(const Json& j) {
  RULELAB_RETURN_IF_ERROR(CheckObject(j, "", {"goal", "planner", "horizon", "samples", "seed"}));
  PlanRequest r;
  if (j.contains("goal")) {
    RULELAB_ASSIGN_OR_RETURN(r.goal, GetString(j["goal"], "goal"));
    if (r.goal->size() > 10000) return Bad("goal", "at most 10000 characters");
  }
  if (j.contains("planner")) {
    RULELAB_ASSIGN_OR_RETURN(r.planner, PlannerKindFromJson(j["planner"], "planner"));
  }
  if (j.contains("horizon")) {
    RULELAB_ASSIGN_OR_RETURN(long long h, GetInteger(j["horizon"], "horizon", 1, kMaxHorizon));
    r.horizon = static_cast<int>(h);
  }
  if (j.contains("samples")) {
    RULELAB_ASSIGN_OR_RETURN(long long n, GetInteger(j["samples"], "samples", 1, kMaxSamples));
    r.samples = static_cast<int>(n);
  }
  if (j.contains("seed")) {
    RULELAB_ASSIGN_OR_RETURN(r.seed, GetUnsigned(j["seed"], "seed"));
  }
  return r;
}

Result<PlanRequest> PlanRequestFromBody(std::string_view body) {
  if (body.empty()) return PlanRequest{};
  RULELAB_ASSIGN_OR_RETURN(Json j, ParseText(body));
  return PlanRequestFromJson(j);
}

Json ToJson(const PlannedStep& s) {
  return {{"action", s.action}, {"changes", s.changes}, {"probability", Number(s.probability)}};
}

Result<PlannedStep> PlannedStepFromJson(const Json& j, const std::string& path) {
  RULELAB_RETURN_IF_ERROR(CheckObject(j, path, {"action", "changes", "probability"}, {"action"}));
  PlannedStep s;
  RULELAB_ASSIGN_OR_RETURN(s.action, GetString(j["action"], Member(path, "action")));
  if (j.contains("changes")) {
    RULELAB_ASSIGN_OR_RETURN(const Json* changes, GetArray(j["changes"], Member(path, "changes")));
    for (size_t i = 0; i < changes->size(); ++i) {
      RULELAB_ASSIGN_OR_RETURN(std::string c, GetString((*changes)[i], Index(Member(path, "changes"), i)));
      s.changes.push_back(std::move(c));
    }
  }
  if (j.contains("probability") && !j["probability"].is_null()) {
    RULELAB_ASSIGN_OR_RETURN(s.probability, GetNumber(j["probability"], Member(path, "probability")));
  }
  return s;
}

std::string PlanBody(const PlanAnswer& a) {
  Json plan = Json::array();
  for (const PlannedStep& s : a.plan) plan.push_back(ToJson(s));
  return Json{{"step", a.step},
              {"goal", a.goal},
              {"planner", a.planner},
              {"action", a.action ? Json(*a.action) : Json(nullptr)},
              {"plan", plan},
              {"value", Number(a.value)},
              {"goal_probability", Number(a.goal_probability)},
              {"reason", a.reason},
              {"samples", a.samples},
              {"plan_ms", 1e3 * a.plan_seconds}}
      .dump();
}

std::string EpisodesBody(PolicyKind policy, const std::vector<EpisodeSummary>& episodes) {
  Json list = Json::array();
  int finished = 0, successes = 0;
  double steps = 0;
  for (const EpisodeSummary& e : episodes) {
    list.push_back({{"index", e.index},
                    {"task", e.task},
                    {"first_step", e.first_step},
                    {"steps", e.steps},
                    {"success", e.success},
                    {"over", e.over},
                    {"planned", e.planned},
                    {"plan_ms_mean", e.plan_calls > 0 ? Json(1e3 * e.plan_seconds / e.plan_calls) : Json(nullptr)}});
    if (e.over) {
      ++finished;
      successes += e.success ? 1 : 0;
      steps += e.steps;
    }
  }
  return Json{{"policy", PolicyKindName(policy)},
              {"episodes", list},
              {"finished", finished},
              {"successes", successes},
              {"success_rate", finished > 0 ? Json(static_cast<double>(successes) / finished) : Json(nullptr)},
              {"mean_steps", finished > 0 ? Json(steps / finished) : Json(nullptr)}}
      .dump();
}

}  // namespace rulelab::api
