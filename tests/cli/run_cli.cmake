# Runs one `rulelab` command and checks its exit code and output; used by tests/cli/CMakeLists.txt.
#
#   cmake -DRULELAB=<exe> -DARGS=<args separated by |> -DEXPECT_EXIT=<code> -DEXPECT_OUTPUT=<regex>
#         [-DEXPECT_STREAM=stdout|stderr] -P run_cli.cmake
#
# EXPECT_OUTPUT is a CMake regular expression matched against the chosen stream (stdout by
# default).
foreach(var RULELAB ARGS EXPECT_EXIT EXPECT_OUTPUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_cli.cmake: ${var} is not set")
  endif()
endforeach()
if(NOT DEFINED EXPECT_STREAM)
  set(EXPECT_STREAM stdout)
endif()
string(REPLACE "|" ";" arg_list "${ARGS}")
execute_process(COMMAND "${RULELAB}" ${arg_list}
                RESULT_VARIABLE exit_code OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(report "command: ${RULELAB} ${arg_list}\nexit code: ${exit_code}\nstdout: ${out}\nstderr: ${err}")
if(NOT "${exit_code}" STREQUAL "${EXPECT_EXIT}")
  message(FATAL_ERROR "expected exit code ${EXPECT_EXIT}\n${report}")
endif()
if(EXPECT_STREAM STREQUAL "stderr")
  set(text "${err}")
else()
  set(text "${out}")
endif()
if(NOT text MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "expected ${EXPECT_STREAM} to match '${EXPECT_OUTPUT}'\n${report}")
endif()
