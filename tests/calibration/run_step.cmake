# SPDX-License-Identifier: MIT
# run_step(COMMAND...): runs a command of a CLI test script, echoes its output, fails the test
# with its stderr when it fails, and leaves stdout+stderr in `last_output` for checks.
function(run_step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}")
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "failed (${status}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}${err}" PARENT_SCOPE)
endfunction()

# expect_refused(WHAT PATTERN COMMAND...): runs a command that must fail with stderr matching
# PATTERN; WHAT names the input in the failure message.
function(expect_refused what pattern)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(status EQUAL 0 OR NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "${what} was not refused (status ${status}):\n${out}${err}")
  endif()
endfunction()
