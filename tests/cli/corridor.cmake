# SPDX-License-Identifier: BSD-3-Clause
# The main job's acceptance through the CLI: simulate a corridor drive, process it
# (two formats in one pass), evaluate against truth.json, render the picture.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

include(${CMAKE_CURRENT_LIST_DIR}/run_json.cmake)

run_json(sim simulate corridor --output ${WORK}/corridor --frames 10 --format pgm)
run_json(proc process ${WORK}/corridor --output ${WORK}/corridor.ply --output ${WORK}/corridor.obj)
string(JSON frames GET "${proc}" frames)
string(JSON points GET "${proc}" points)
string(JSON skipped GET "${proc}" skipped_frames)
if(NOT frames EQUAL 10 OR NOT skipped EQUAL 0)
  message(FATAL_ERROR "process summary: ${proc}")
endif()

run_json(eval evaluate ${WORK}/corridor.ply --truth ${WORK}/corridor)
string(JSON n GET "${eval}" points)
string(JSON rms GET "${eval}" rms)
string(JSON p99 GET "${eval}" p99)
string(JSON coverage GET "${eval}" min_coverage)
message(STATUS "corridor: ${n} points, RMS ${rms} m, p99 ${p99} m, worst frame coverage ${coverage}")
if(NOT n EQUAL points)
  message(FATAL_ERROR "evaluate read ${n} points, process wrote ${points}")
endif()
if(rms GREATER 0.0002 OR p99 GREATER 0.001 OR coverage LESS 0.99)
  message(FATAL_ERROR "corridor acceptance failed: ${eval}")
endif()

# The OBJ holds the same points (to the micrometre): the same error.
run_json(eval_obj evaluate ${WORK}/corridor.obj --truth ${WORK}/corridor/truth.json)
string(JSON rms_obj GET "${eval_obj}" rms)
if(rms_obj GREATER 0.0002)
  message(FATAL_ERROR "corridor.obj: RMS ${rms_obj}")
endif()

run_json(view view ${WORK}/corridor.ply --output ${WORK}/corridor.png --cut-above 2.3 --width 400 --height 300)
file(READ ${WORK}/corridor.png magic LIMIT 4 HEX)
if(NOT magic STREQUAL "89504e47")
  message(FATAL_ERROR "corridor.png is not a PNG")
endif()
