# engine/: the relational core, the learner and the worlds. No HTTP, no JSON, no GL.
add_library(rulelab_engine
  core/result.cpp
  logic/vocabulary.cpp
  logic/state.cpp
  logic/facts.cpp
  logic/rule.cpp
  logic/coverage.cpp
  logic/score.cpp
  logic/prediction.cpp
  formats/prada_text.cpp
  formats/prada_symbols.cpp
  formats/prada_experiences.cpp
  formats/prada_rules.cpp
  formats/prada_check.cpp
  formats/ppddl_lexer.cpp
  formats/ppddl_parser.cpp
  formats/ppddl_check.cpp
  formats/ppddl_writer.cpp
  formats/ppddl_formulas.cpp
  formats/ppddl_effects.cpp
  formats/ppddl_import.cpp
  formats/ppddl_export.cpp
  learn/dataset.cpp
  learn/fit.cpp
  learn/outcomes.cpp
  learn/rule_edit.cpp
  learn/evaluator.cpp
  learn/hypothesis.cpp
  learn/rule_language.cpp
  learn/operators.cpp
  learn/search.cpp
  learn/multistart.cpp
  learn/learner.cpp
  learn/reduction.cpp
  learn/parameters.cpp
  learn/experience_store.cpp
  learn/metrics.cpp
  world/rules_world.cpp
  world/held_out.cpp
  world/ppddl_world.cpp
  experiment/experiment.cpp
)
target_include_directories(rulelab_engine PUBLIC ${PROJECT_SOURCE_DIR})
pkg_check_modules(NAUTY REQUIRED IMPORTED_TARGET nauty)
target_link_libraries(rulelab_engine PUBLIC Eigen3::Eigen Threads::Threads PRIVATE PkgConfig::NAUTY)

# The Bullet desk world is a library of its own (it links Bullet; the core does not).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/world/desk/CMakeLists.txt)
  add_subdirectory(world/desk)
endif()

# The one function that makes worlds of every kind from their description
# (world/world_factory.h): above both the rules world and the desk world, so it links both.
add_library(rulelab_worlds world/world_factory.cpp)
target_link_libraries(rulelab_worlds PUBLIC rulelab_desk rulelab_engine)
