# The renderer's benchmark: the desk world's scenes rendered and PNG-encoded at 640x480 and
# 1280x720. Figures, machine and command: docs/renderer.md.
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE rulelab_render rulelab_desk rulelab_desk_physics benchmark::benchmark_main)
