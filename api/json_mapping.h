// The one place where rulelab's value types meet JSON (nlohmann-json).
//
// Every type has ToJson and a strict FromJson: FromJson rejects unknown members, wrong
// types and meaningless values with an Error whose field() is the JSON path of the offending
// member ("rules[2].context[0].symbol"), so a client can show the message next to the input.
// The shapes are documented as schemas in api/openapi.yaml.
//
//   atom        {"symbol":"on","args":[65,60]}
//   value       {"symbol":"size","args":[65],"value":3}
//   state       {"objects":[60,65],"atoms":[atom...],"values":[value...]}
//   experience  {"pre":state,"action":atom,"post":state,"weight":1}
//   literal     {"symbol":"on","args":["X","Y"],"relation":"true"}    relation: true false = < <= > >= =? +=
//               {"symbol":"size","args":["X"],"relation":"<=","value":2}
//   rule        {"action":{"symbol":"grab","args":["X"]},"context":[literal...],
//                "outcomes":[{"probability":0.8,"changes":[literal...]}],"noise":0.2}
//   rule set    {"rules":[rule...],"default_rule":{"no_change":0.5,"noise":0.5}}
//   symbol      {"name":"clear","arity":1,"kind":"conjunction","range":"binary",
//                "definition":"All Y -on(Y X)"}          (definitions in libPRADA's syntax)
//   vocabulary  {"symbols":[symbol...]}
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/result.h"
#include "engine/logic/rule.h"
#include "engine/logic/score.h"

namespace rulelab::api {

using Json = nlohmann::json;

Json ToJson(const Vocabulary& v);
Result<Vocabulary> VocabularyFromJson(const Json& j, const std::string& path = "symbols");

Json ToJson(const Vocabulary& v, const GroundAtom& atom);
Result<GroundAtom> AtomFromJson(const Vocabulary& v, const Json& j, const std::string& path);

Json ToJson(const Vocabulary& v, const State& s);
Result<State> StateFromJson(const Vocabulary& v, const Json& j, const std::string& path);

Json ToJson(const Vocabulary& v, const Experience& e);
Result<Experience> ExperienceFromJson(const Vocabulary& v, const Json& j, const std::string& path);
Json ToJson(const Vocabulary& v, const std::vector<Experience>& es);
Result<std::vector<Experience>> ExperiencesFromJson(const Vocabulary& v, const Json& j, const std::string& path);

Json ToJson(const Vocabulary& v, const Literal& l);
Result<Literal> LiteralFromJson(const Vocabulary& v, const Json& j, const std::string& path);

Json ToJson(const Vocabulary& v, const Rule& r);
Result<Rule> RuleFromJson(const Vocabulary& v, const Json& j, const std::string& path);

Json ToJson(const Vocabulary& v, const RuleSet& rs);
Result<RuleSet> RuleSetFromJson(const Vocabulary& v, const Json& j, const std::string& path = "");

// The score of a rule set: score, log_likelihood, penalty, experiences, and per rule (the
// default rule last) how many experiences it covers.
Json ToJson(const RuleSetScore& s, size_t num_experiences);

// A JSON number for a double that may be infinite (a zero likelihood): null then.
Json Number(double x);

// {"error":{"code":..., "message":..., "field":...}}, field null when empty: the one error body
// of the API. The code is ErrorCodeName's, or one the server adds ("busy", "unauthorized", ...).
Json ErrorJson(const Error& e);
Json ErrorJson(const std::string& code, const std::string& message, const std::string& field = "");

}  // namespace rulelab::api
