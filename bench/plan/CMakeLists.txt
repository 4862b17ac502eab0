# Planning benchmarks (issue 12): grounding, one PRADA / UCT decision, exact plan evaluation.
# Figures, machine and command: docs/planning.md.
add_executable(bench_plan bench_plan.cpp)
target_link_libraries(bench_plan PRIVATE rulelab_plan benchmark::benchmark_main)
target_compile_definitions(bench_plan PRIVATE RULELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
