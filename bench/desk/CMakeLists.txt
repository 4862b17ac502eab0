# The Bullet desk world: wall time per action and per 100-step run on the thesis scenario.
# Figures, machine and command: docs/desk_world.md.
add_executable(bench_desk bench_desk.cpp)
target_link_libraries(bench_desk PRIVATE rulelab_desk benchmark::benchmark_main)
