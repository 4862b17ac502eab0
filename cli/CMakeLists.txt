# cli/: the `rulelab` command-line program. It links neither the renderer nor the server: the
# commands that use them load their modules (engine/core/module.h) at first use, which is why
# building `rulelab` builds every module too.
add_executable(rulelab main.cpp common.cpp data_commands.cpp learn_commands.cpp world_commands.cpp experiment_command.cpp sweep_command.cpp serve_command.cpp desk_commands.cpp render_command.cpp export_command.cpp plan_commands.cpp)
target_link_libraries(rulelab PRIVATE rulelab_plan rulelab_render_api rulelab_mpi_api rulelab_api rulelab_worlds rulelab_desk rulelab_engine CLI11::CLI11)
get_property(rulelab_modules GLOBAL PROPERTY RULELAB_MODULES)
add_dependencies(rulelab ${rulelab_modules})
