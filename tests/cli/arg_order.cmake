# SPDX-License-Identifier: BSD-3-Clause
# Options that may be repeated take one value each: a positional argument after them
# must not be taken as another value. Every such option, before and after the positional.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

include(${CMAKE_CURRENT_LIST_DIR}/run_json.cmake)

# run_ok(NAME ARGS...): the command must succeed and report 3 frames.
function(run_ok name)
  run_json(out ${ARGN})
  string(JSON frames GET "${out}" frames)
  if(NOT frames EQUAL 3)
    message(FATAL_ERROR "${name}: unexpected summary ${out}")
  endif()
endfunction()

function(expect_files name)
  foreach(f IN LISTS ARGN)
    if(NOT EXISTS ${f})
      message(FATAL_ERROR "${name}: ${f} not written")
    endif()
  endforeach()
endfunction()

execute_process(COMMAND ${MAKE_DATASET} ${WORK}/ds --frames 3 RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "make_test_dataset failed: ${err}")
endif()

# process: --output (repeatable)
run_ok(process_after process ${WORK}/ds --output ${WORK}/after.ply -o ${WORK}/after.obj)
expect_files(process_after ${WORK}/after.ply ${WORK}/after.obj)
run_ok(process_before process --output ${WORK}/before.ply -o ${WORK}/before.obj ${WORK}/ds)
expect_files(process_before ${WORK}/before.ply ${WORK}/before.obj)

# capture: --set (repeatable)
run_ok(capture_after capture sim:board --set frames=3 --set rate=100 --output ${WORK}/cap_after --quiet)
expect_files(capture_after ${WORK}/cap_after/frames.csv)
run_ok(capture_before capture --set frames=3 --set rate=100 sim:board --output ${WORK}/cap_before --quiet)
expect_files(capture_before ${WORK}/cap_before/frames.csv)

# Two values after one --output: the second is an unexpected argument, said so.
execute_process(COMMAND ${OMNIPROF} process ${WORK}/ds --output ${WORK}/x.ply ${WORK}/y.ply
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc OR NOT err MATCHES "not expected: .*y\\.ply")
  message(FATAL_ERROR "two values after one --output: exit ${rc}: ${err}")
endif()

# capture: --laser (repeatable). No laser here: both orders must reach the laser's own
# error rather than stop at "SOURCE is required".
foreach(order before after)
  if(order STREQUAL before)
    set(args --laser serial:/dev/omniprof-no-laser sim:board)
  else()
    set(args sim:board --laser serial:/dev/omniprof-no-laser)
  endif()
  execute_process(COMMAND ${OMNIPROF} capture ${args} --output ${WORK}/laser_${order} --quiet
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc OR NOT err MATCHES "laser\\.protocol")
    message(FATAL_ERROR "capture --laser ${order} SOURCE: exit ${rc}: ${err}")
  endif()
endforeach()
