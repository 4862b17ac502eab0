# engine/experiment: the thesis's six-setting comparison over any world, and planning success
# as a measure of each setting's rules (planning_evaluation).
rulelab_layer_library(rulelab_experiment SOURCES experiment.cpp planning_evaluation.cpp comparison.cpp
  USES rulelab_learn rulelab_world rulelab_plan)
