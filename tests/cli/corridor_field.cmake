# SPDX-License-Identifier: BSD-3-Clause
# Issue 14's drive through the CLI: a corridor under the field conditions (docs/simulation.md),
# processed with continuity selection and evaluated against truth.json (docs/extraction.md,
# "Field frames").
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

include(${CMAKE_CURRENT_LIST_DIR}/run_json.cmake)

run_json(sim simulate corridor --conditions field --output ${WORK}/corridor --frames 40 --format pgm)
run_json(proc process ${WORK}/corridor --output ${WORK}/corridor.ply --selection continuity)
run_json(eval evaluate ${WORK}/corridor.ply --truth ${WORK}/corridor)
string(JSON rms GET "${eval}" rms)
string(JSON p99 GET "${eval}" p99)
string(JSON coverage GET "${eval}" min_coverage)
message(STATUS "field corridor: RMS ${rms} m, p99 ${p99} m, worst frame coverage ${coverage}")
# Issue 14 asks for RMS <= 0.3 mm and p99 <= 2 mm (0.26 mm and 0.83 mm measured).
if(p99 GREATER 0.002 OR rms GREATER 0.0003 OR coverage LESS 0.97)
  message(FATAL_ERROR "field corridor failed: ${eval}")
endif()
