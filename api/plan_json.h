// JSON of planning in sessions (api/openapi.yaml): a session's policy, the request and answer
// of POST /api/v1/sessions/{id}/plan, the planned steps a history record shows, and the
// episodes of GET /api/v1/sessions/{id}/episodes.
//
// A policy (the "policy" member of a session's creation request):
//   {"kind":"random"}                          act at random (the default, as sessions always did)
//   {"kind":"plan","task":"tower:3","planner":"prada","explore":0.1,
//    "random_steps":0,"max_steps":20,"reset_walk":20,"horizon":4,"samples":500}
// A planning session runs the agent loop (engine/plan/agent.h): episodes of `task`
// (a task generator: tower:N, clearance, inbox[:X], goal:<literals>), each at most
// `max_steps` actions from a start shuffled by `reset_walk` random actions; it plans with the
// rules learned so far, explores with probability `explore` and for its first `random_steps`
// steps. Budgets are in samples only, so that a session repeats bit for bit.
//
// A plan request (POST .../plan): {"goal":"on(62 61) on(63 62)"} plans for that goal in the
// session's current state with its current rules; without "goal", for the planning session's
// current task. "planner", "horizon", "samples" and "seed" override the policy's (or the
// defaults). Nothing is acted or stored.
//
// Every FromJson is strict, as in session_json.h.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "api/json_check.h"
#include "engine/plan/agent.h"
#include "engine/plan/planner.h"

namespace rulelab::api {

enum class PolicyKind { kRandom, kPlan };
const char* PolicyKindName(PolicyKind kind);  // "random", "plan"

struct PolicyRequest {
  PolicyKind kind = PolicyKind::kRandom;
  // The members below apply to kPlan.
  std::string task = "tower:3";
  plan::PlannerKind planner = plan::PlannerKind::kPrada;
  double explore = 0.1;   // the share of random actions while planning (AgentParameters::epsilon)
  int random_steps = 0;   // the session's first steps, all random
  int max_steps = 20;     // actions per episode
  int reset_walk = 20;    // random actions shuffling each episode's start
  int horizon = 4;
  int samples = 500;
  bool operator==(const PolicyRequest&) const = default;
};
// Errors name "policy.<member>".
Result<PolicyRequest> PolicyRequestFromJson(const Json& j);
// {"kind":"random"}, or every member of a plan policy.
Json ToJson(const PolicyRequest& p);
// The planner's and the agent's parameters of a plan policy; the agent's seed is `seed`.
plan::PlannerParameters PlannerParametersOf(const PolicyRequest& p);
plan::AgentParameters AgentParametersOf(const PolicyRequest& p, uint64_t seed);

struct PlanRequest {
  std::optional<std::string> goal;
  std::optional<plan::PlannerKind> planner;
  std::optional<int> horizon, samples;
  std::optional<uint64_t> seed;
};
Result<PlanRequest> PlanRequestFromJson(const Json& j);
Result<PlanRequest> PlanRequestFromBody(std::string_view body);  // empty: {}

// One action of a plan with the outcome the rules predict as most likely for it (its changes
// to the state, e.g. "on(61 62)", "-inhand(61)") and that outcome's probability, each in the
// most likely state of the step before.
struct PlannedStep {
  std::string action;
  std::vector<std::string> changes;
  double probability = 0;
  bool operator==(const PlannedStep&) const = default;
};
Json ToJson(const PlannedStep& s);            // {"action","changes","probability"}
Result<PlannedStep> PlannedStepFromJson(const Json& j, const std::string& path);

// The answer of POST .../plan.
struct PlanAnswer {
  int64_t step = 0;           // the session's step whose state was planned in
  std::string goal;           // the goal planned for, as the task prints it
  std::string planner;        // "prada", "a-prada", "uct"
  std::optional<std::string> action;
  std::vector<PlannedStep> plan;
  double value = 0;
  double goal_probability = 0;
  std::string reason;
  int samples = 0;
  double plan_seconds = 0;
};
// {"step","goal","planner","action"(null when none),"plan","value","goal_probability","reason",
//  "samples","plan_ms"}
std::string PlanBody(const PlanAnswer& a);

// One episode of a planning session, as the history's records add up to it.
struct EpisodeSummary {
  int index = 0;
  std::string task;
  int64_t first_step = 0;     // the session's step that began it
  int steps = 0;
  bool success = false;
  bool over = false;          // false for the episode in progress
  int planned = 0;            // steps the planner chose
  double plan_seconds = 0;    // summed over its planner calls
  int plan_calls = 0;
};
// {"policy","episodes":[{"index","task","first_step","steps","success","over","planned",
//  "plan_ms_mean"}...],"finished","successes","success_rate","mean_steps"}: the last four over
// the finished episodes (success_rate and mean_steps null when none finished).
std::string EpisodesBody(PolicyKind policy, const std::vector<EpisodeSummary>& episodes);

}  // namespace rulelab::api
