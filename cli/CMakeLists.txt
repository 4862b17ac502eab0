# cli/: the `rulelab` command-line program.
add_executable(rulelab main.cpp common.cpp data_commands.cpp learn_commands.cpp world_commands.cpp experiment_command.cpp serve_command.cpp desk_commands.cpp render_command.cpp export_command.cpp)
target_link_libraries(rulelab PRIVATE rulelab_server rulelab_render rulelab_api rulelab_desk rulelab_engine CLI11::CLI11)
