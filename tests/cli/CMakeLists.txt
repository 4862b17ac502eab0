# Command-line tests: run the built `rulelab` on the reference data and on broken files, and
# check exit codes and output through run_cli.cmake.
set(data ${PROJECT_SOURCE_DIR}/data/libprada)
set(bad ${CMAKE_CURRENT_SOURCE_DIR}/data)

# rulelab_cli_test(NAME <name> EXIT <code> MATCH <regex> [STREAM stderr] ARGS <arg>...)
function(rulelab_cli_test)
  cmake_parse_arguments(T "" "NAME;EXIT;MATCH;STREAM" "ARGS" ${ARGN})
  if(NOT T_STREAM)
    set(T_STREAM stdout)
  endif()
  list(JOIN T_ARGS "|" joined)
  add_test(NAME cli.${T_NAME}
           COMMAND ${CMAKE_COMMAND} -DRULELAB=$<TARGET_FILE:rulelab> "-DARGS=${joined}" -DEXPECT_EXIT=${T_EXIT}
                   "-DEXPECT_OUTPUT=${T_MATCH}" -DEXPECT_STREAM=${T_STREAM} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
  # `rulelab render` creates an OSMesa context; OSMesa's own leaks are suppressed (tests/lsan.supp).
  set_tests_properties(cli.${T_NAME} PROPERTIES ENVIRONMENT "${RULELAB_LSAN_ENVIRONMENT}")
endfunction()

rulelab_cli_test(NAME score_desktop_json EXIT 0
  MATCH "\"penalty\":5\\.0,.*\"score\":-108\\.31685954593848[,}]"
  ARGS score --symbols ${data}/desktop/symbols.dat --data ${data}/desktop/data.dat
       --rules ${data}/desktop/libprada_learned_rules.dat --json)
rulelab_cli_test(NAME score_scale_json EXIT 0
  MATCH "\"log_likelihood\":-440\\.36656704247264,.*\"penalty\":45\\.0,.*\"score\":-485\\.36656704247264[,}]"
  ARGS score --symbols ${data}/scale/scaleSymbols.dat --data ${data}/scale/scaleSamples.dat
       --rules ${data}/scale/libprada_learned_rules.dat --p-min 1e-8 --p-min-default 1e-9 --json)
rulelab_cli_test(NAME score_desktop_text EXIT 0
  MATCH "score +-108\\.31685954593848\n"
  ARGS score --symbols ${data}/desktop/symbols.dat --data ${data}/desktop/data.dat
       --rules ${data}/desktop/libprada_learned_rules.dat)
rulelab_cli_test(NAME check_desktop_json EXIT 0
  MATCH "\"derived_mismatches\":0[,}].*\"transitions\":29[,}]"
  ARGS check --symbols ${data}/desktop/symbols.dat --data ${data}/desktop/data.dat --json)
rulelab_cli_test(NAME check_scale_json EXIT 0
  MATCH "\"derived_mismatches\":0[,}].*\"transitions\":160[,}]"
  ARGS check --symbols ${data}/scale/scaleSymbols.dat --data ${data}/scale/scaleSamples.dat --json)
rulelab_cli_test(NAME check_bad_data EXIT 2 STREAM stderr
  MATCH "bad_data\\.dat:4:[0-9]+: unknown symbol 'flying'"
  ARGS check --symbols ${data}/desktop/symbols.dat --data ${bad}/bad_data.dat)
rulelab_cli_test(NAME score_bad_rules EXIT 2 STREAM stderr
  MATCH "bad_rules\\.dat:6:[0-9]+: bad outcome probability '1\\.5'"
  ARGS score --symbols ${data}/desktop/symbols.dat --data ${data}/desktop/data.dat --rules ${bad}/bad_rules.dat)
rulelab_cli_test(NAME score_missing_file EXIT 2 STREAM stderr
  MATCH "cannot open '[^']*no_such_file\\.dat'"
  ARGS score --symbols ${bad}/no_such_file.dat --data ${data}/desktop/data.dat --rules ${bad}/bad_rules.dat)
rulelab_cli_test(NAME missing_option EXIT 2 STREAM stderr
  MATCH "--rules"
  ARGS score --symbols ${data}/desktop/symbols.dat --data ${data}/desktop/data.dat)

# The learner and the worlds from the command line.
rulelab_cli_test(NAME learn_desktop_json EXIT 0
  MATCH "\"score\":-40\\.6283"
  ARGS learn --symbols ${data}/desktop/symbols.dat --data ${data}/desktop/data.dat --seed 1 --json)
rulelab_cli_test(NAME learn_bad_data EXIT 2 STREAM stderr
  MATCH "bad_data\\.dat:4:[0-9]+: unknown symbol 'flying'"
  ARGS learn --symbols ${data}/desktop/symbols.dat --data ${bad}/bad_data.dat)
rulelab_cli_test(NAME render_thesis EXIT 0
  MATCH "wrote 320x240 front view"
  ARGS render --scenario thesis --seed 1 --steps 20 --width 320 --height 240 --out ${CMAKE_CURRENT_BINARY_DIR}/frame.png)
rulelab_cli_test(NAME render_bad_size EXIT 2 STREAM stderr
  MATCH "width must be in \\[64, 1920\\]"
  ARGS render --scenario thesis --width 10 --out ${CMAKE_CURRENT_BINARY_DIR}/bad.png)
rulelab_cli_test(NAME render_unknown_scenario EXIT 2 STREAM stderr
  MATCH "scenario"
  ARGS render --scenario nowhere --out ${CMAKE_CURRENT_BINARY_DIR}/bad.png)
rulelab_cli_test(NAME experiment_bad_setting EXIT 2 STREAM stderr
  MATCH "unknown setting 'batch\\+fuzzy'"
  ARGS experiment --world rules:${PROJECT_SOURCE_DIR}/data/worlds/slippery --settings batch+fuzzy --out ${CMAKE_CURRENT_BINARY_DIR}/exp)

# Planning (issue 12): libPRADA's demo recommendation, bad goals, no applicable plan, the agent loop.
set(demo_plan --symbols ${data}/desktop/symbols.dat --rules ${data}/desktop/plan_rules.dat --state ${data}/desktop/plan_state.dat)
rulelab_cli_test(NAME plan_libprada_demo EXIT 0
  MATCH "^\\{\"action\":\"grab\\(69\\)\",.*\"plan\":\\[\"grab\\(69\\)\",\"puton\\(67\\)\",\"grab\\(66\\)\",\"puton\\(69\\)\"\\],.*\"success_probability\":0\\.3357306,\"value\":0\\.1941528"
  ARGS plan ${demo_plan} --goal "on(66 69) on(69 67)" --planner prada --horizon 4 --samples 500 --discount 0.95 --seed 1 --json)
rulelab_cli_test(NAME plan_reward_file EXIT 0
  MATCH "\"action\":\"grab\\(69\\)\""
  ARGS plan ${demo_plan} --reward-file ${bad}/demo_reward.dat --json)
rulelab_cli_test(NAME plan_aprada EXIT 0
  MATCH "\"planner\":\"a-prada\""
  ARGS plan ${demo_plan} --goal "on(69 67)" --planner a-prada --json)
rulelab_cli_test(NAME plan_unknown_symbol EXIT 2 STREAM stderr
  MATCH "goal literal 'flying\\(66\\)': unknown symbol 'flying'"
  ARGS plan ${demo_plan} --goal "on(66 69) flying(66)" --json)
rulelab_cli_test(NAME plan_unknown_object EXIT 2 STREAM stderr
  MATCH "goal literal 'on\\(66 99\\)': object 99 is not in the state"
  ARGS plan ${demo_plan} --goal "on(66 99)" --json)
rulelab_cli_test(NAME plan_contradiction EXIT 2 STREAM stderr
  MATCH "goal literals 'on\\(66 69\\)' and '-on\\(66 69\\)' contradict each other"
  ARGS plan ${demo_plan} --goal "on(66 69) -on(66 69)" --json)
rulelab_cli_test(NAME plan_unreachable_literal EXIT 2 STREAM stderr
  MATCH "goal literal 'block\\(65\\)' can never hold"
  ARGS plan ${demo_plan} --goal "block(65)" --json)
rulelab_cli_test(NAME plan_no_action EXIT 0
  MATCH "\"action\":null,.*\"reason\":\"[^\"]+\",.*\"success_probability\":0\\.0"
  ARGS plan ${demo_plan} --goal "on(60 66)" --json)
rulelab_cli_test(NAME plan_goal_and_reward_file EXIT 2 STREAM stderr
  MATCH "excludes"
  ARGS plan ${demo_plan} --goal "on(66 69)" --reward-file ${bad}/demo_reward.dat)
rulelab_cli_test(NAME solve_slippery EXIT 0
  MATCH "^\\{\"decisions\":[0-9]+,\"episodes\":5,\"mean_steps\":[0-9.]+,\"plan_cpu_ms\":\\{[^}]+\\},\"plan_ms\":\\{\"median\":[0-9.e-]+,\"p90\":[0-9.e-]+\\},\"success_rate\":[0-9.]+,\"successes\":[0-9]\\}"
  ARGS solve --world rules:${PROJECT_SOURCE_DIR}/data/worlds/slippery --task tower:3 --true-rules --episodes 5 --max-steps 20 --seed 1 --json)
rulelab_cli_test(NAME solve_desk_true_rules EXIT 2 STREAM stderr
  MATCH "only a rules world has true rules"
  ARGS solve --world desk:thesis --task tower:3 --true-rules --episodes 1 --max-steps 5)
rulelab_cli_test(NAME solve_bad_task EXIT 2 STREAM stderr
  MATCH "tower:N takes a number of blocks N in \\[2, 100\\]"
  ARGS solve --world rules:${PROJECT_SOURCE_DIR}/data/worlds/slippery --task tower:x --true-rules)
rulelab_cli_test(NAME solve_needs_rules EXIT 2 STREAM stderr
  MATCH "give --rules, --true-rules or --learn"
  ARGS solve --world rules:${PROJECT_SOURCE_DIR}/data/worlds/slippery --task tower:3)
