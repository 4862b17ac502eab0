# engine/: the relational core, the learner and the worlds. No HTTP, no JSON, no GL.
# One library per folder, each linking only the layers docs/architecture.md allows it
# (rulelab_layer_library, cmake/layers.cmake).
add_subdirectory(core)
add_subdirectory(logic)
add_subdirectory(formats)
add_subdirectory(learn)
add_subdirectory(world)  # and world/desk, the Bullet desk world
add_subdirectory(worlds)  # every kind of world from its typed description
# Planning with rules (engine/plan): above the learner and the worlds; experiments use it.
add_subdirectory(plan)
add_subdirectory(experiment)

# Everything but the desk world (which links Bullet), for programs and tests that use the
# engine as a whole.
add_library(rulelab_engine INTERFACE)
target_link_libraries(rulelab_engine INTERFACE
  rulelab_core rulelab_logic rulelab_formats rulelab_learn rulelab_world rulelab_experiment)
