# Experiments with planning success as a measure (engine/experiment/planning_evaluation.h), and
# sweeps' storage and scheduling (sweep.h, sweep_scheduler.h).
add_executable(rulelab_experiment_tests
  planning_evaluation_test.cpp
  comparison_test.cpp
  sweep_test.cpp
)
target_include_directories(rulelab_experiment_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(rulelab_experiment_tests PRIVATE rulelab_experiment GTest::gtest_main)
target_compile_definitions(rulelab_experiment_tests PRIVATE RULELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(rulelab_experiment_tests DISCOVERY_TIMEOUT 60)
