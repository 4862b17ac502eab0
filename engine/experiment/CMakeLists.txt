# engine/experiment: the thesis's six-setting comparison over any world.
rulelab_layer_library(rulelab_experiment SOURCES experiment.cpp USES rulelab_learn rulelab_world)
