# api/: the OpenAPI contract and all JSON mapping of rulelab's value types, requests and answers.
add_library(rulelab_api
  json_check.cpp
  json_mapping.cpp
  experiment_json.cpp
  sweep_json.cpp
  learner_json.cpp
  world_spec.cpp
  session_json.cpp
  plan_json.cpp
  server_json.cpp research_json.cpp
  base64.cpp
  scenario_json.cpp
)
rulelab_layer(rulelab_api USES rulelab_engine rulelab_plan rulelab_desk rulelab_worlds nlohmann_json::nlohmann_json)
