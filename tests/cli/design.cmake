# SPDX-License-Identifier: BSD-3-Clause
# omniprof design on the paper's specification: the JSON must hold Table 4.
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${OMNIPROF} design --max-range 3 --max-error 0.01 --width 2320 --height 1728
                        --pixel-size 7e-6 --magnification 0.75 --frame-rate 25 --json
                OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "design failed: ${rc}")
endif()
string(JSON a GET "${out}" curvature)
string(JSON b GET "${out}" baseline)
if(a LESS 48.21 OR a GREATER 48.23)
  message(FATAL_ERROR "curvature ${a} is not 48.22")
endif()
if(b LESS 0.7567 OR b GREATER 0.7571)
  message(FATAL_ERROR "baseline ${b} is not 0.7569")
endif()
foreach(key focal_length mirror_diameter mirror_depth max_range_error max_angle_error_deg)
  string(JSON v ERROR_VARIABLE err GET "${out}" ${key})
  if(err)
    message(FATAL_ERROR "missing JSON key ${key}")
  endif()
endforeach()
# A specification with no solution is a clear error and a non-zero exit.
execute_process(COMMAND ${OMNIPROF} design --max-range 3 --max-error 0.0001 --width 2320 --height 1728
                        --pixel-size 7e-6 --magnification 0.75
                ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc OR NOT err MATCHES "max-error")
  message(FATAL_ERROR "impossible spec: expected an error naming max-error, got ${rc}: ${err}")
endif()
