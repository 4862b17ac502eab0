# engine/plan/: tasks, grounding, PRADA / A-PRADA / UCT, the exact evaluator and the agent loop
# (issue 12). Pure engine code: no JSON, no HTTP, no GL. It reads the relational core (logic),
# libPRADA's text formats (goals, reward files), the World interface and, for learning while
# acting, the learner; today all of these live in rulelab_engine.
add_library(rulelab_plan
  symbols.cpp
  task.cpp
  reward_file.cpp
  task_generators.cpp
  grounding.cpp
  belief.cpp
  relevance.cpp
  heuristic.cpp
  search.cpp
  prada.cpp
  uct.cpp
  exact.cpp
  planner.cpp
  agent.cpp
)
target_link_libraries(rulelab_plan PUBLIC rulelab_engine Threads::Threads)
