# engine/worlds: the typed world description (world_spec.h) and the one function that makes
# worlds of every kind from it (world_factory.h). It is above both the rules world and the desk
# world, so it links both; nothing in engine/world or engine/world/desk may use it.
rulelab_layer_library(rulelab_worlds SOURCES world_factory.cpp USES rulelab_world rulelab_desk)
