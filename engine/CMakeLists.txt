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
  learn/metrics.cpp
  world/rules_world.cpp
  world/held_out.cpp
  experiment/experiment.cpp
)
target_include_directories(rulelab_engine PUBLIC ${PROJECT_SOURCE_DIR})
pkg_check_modules(NAUTY REQUIRED IMPORTED_TARGET nauty)
target_link_libraries(rulelab_engine PUBLIC Eigen3::Eigen Threads::Threads PRIVATE PkgConfig::NAUTY)

# The Bullet desk world is a library of its own (it links Bullet; the core does not).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/world/desk/CMakeLists.txt)
  add_subdirectory(world/desk)
endif()
