# engine/learn: the learner (Pasula et al. 2007, section 5.2) with reduction (nauty).
pkg_check_modules(NAUTY REQUIRED IMPORTED_TARGET nauty)
rulelab_layer_library(rulelab_learn
  SOURCES dataset.cpp fit.cpp outcomes.cpp rule_edit.cpp evaluator.cpp hypothesis.cpp operators.cpp search.cpp
          learner.cpp reduction.cpp parameters.cpp experience_store.cpp rule_language.cpp
          multistart.cpp metrics.cpp
  USES rulelab_logic
  PRIVATE Eigen3::Eigen PkgConfig::NAUTY)
