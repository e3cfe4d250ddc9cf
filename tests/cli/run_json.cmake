# SPDX-License-Identifier: BSD-3-Clause
# run_json(VAR ARGS...): runs `omniprof ARGS... --json`, fails the test on a non-zero exit,
# and sets VAR to what it printed on stdout.
function(run_json var)
  execute_process(COMMAND ${OMNIPROF} ${ARGN} --json OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "omniprof ${ARGN} failed: ${err}")
  endif()
  set(${var} "${out}" PARENT_SCOPE)
endfunction()
