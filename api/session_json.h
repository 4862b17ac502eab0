// JSON of session creation requests (POST /api/v1/sessions).
//
//   {"world":{"kind":"desk","scenario":"thesis"},
//    "learner":{"mode":"incremental","reduction":"exact", ...learner parameters...},
//    "seed":1, "name":"my session"}
// An empty body {} means exactly that (the defaults). World kinds:
//   desk   {"kind":"desk","scenario":"thesis"|"tower"|"balls"}
//   rules  {"kind":"rules","name":"slippery"}  a built-in ground-truth world, or
//          {"kind":"rules","symbols":"<text>","rules":"<text>","state":"<text>"[,"noise":"flip"|"none"]}
//   data   {"kind":"data","symbols":"<text>","experiences":"<SASAS text>"} or with
//          "experiences":[experience JSON...]: no world; steps feed these experiences in order
#pragma once

#include <string>

#include "api/json_mapping.h"
#include "engine/learn/learner.h"

namespace rulelab::api {

struct WorldRequest {
  std::string kind = "desk";
  std::string scenario = "thesis";  // desk
  std::string name;                 // rules: a built-in world
  std::string symbols, rules, state;  // rules: inline files; data: symbols
  std::string noise = "flip";       // rules
  std::string experiences_text;     // data, libPRADA format
  Json experiences_json;            // data, JSON format (an array), or null
};

struct SessionRequest {
  WorldRequest world;
  learn::LearnerParameters learner;  // defaults: incremental, exact reduction
  uint64_t seed = 1;
  std::string name;
};

// The learner defaults of a session: incremental learning with exact reduction.
learn::LearnerParameters DefaultSessionLearner();

// Strict: unknown members, wrong types and bad values are errors naming the field.
Result<SessionRequest> SessionRequestFromJson(const Json& j);
// The normalised request (defaults filled in); SessionRequestFromJson(ToJson(r)) == r.
Json ToJson(const SessionRequest& r);
Json ToJson(const WorldRequest& w);

}  // namespace rulelab::api
