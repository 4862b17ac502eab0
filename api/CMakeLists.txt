# api/: the OpenAPI contract and all JSON mapping of rulelab's value types.
add_library(rulelab_api json_mapping.cpp experiment_json.cpp learner_json.cpp world_spec.cpp session_json.cpp)
target_link_libraries(rulelab_api PUBLIC rulelab_engine nlohmann_json::nlohmann_json)
