# SPDX-License-Identifier: BSD-3-Clause
# omniprof calibrate mount as a user runs it (docs/reconstruction.md): a short L-corridor
# drive, rendered and extracted, with the mount in its sensor file turned 1 degree in yaw
# and shifted 10 mm forward and 15 mm left; the estimate comes back near the truth, the
# vertical lever arm is reported held, the sensor file is written. Bad input is a clear
# error and leaves no file.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

include(${CMAKE_CURRENT_LIST_DIR}/run_json.cmake)

function(expect_within what value lo hi)
  if(value LESS lo OR value GREATER hi)
    message(FATAL_ERROR "${what} = ${value}, outside [${lo}, ${hi}]")
  endif()
endfunction()

# A failed run with `pattern` on stderr and nothing at `output`.
function(expect_refused pattern output)
  execute_process(COMMAND ${OMNIPROF} ${ARGN} OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 1 OR NOT err MATCHES "${pattern}" OR EXISTS ${output})
    message(FATAL_ERROR "omniprof ${ARGN}: expected exit 1 matching '${pattern}' and no ${output}, got ${rc}: ${err}")
  endif()
endfunction()

# Legs of 2 m and a frame each centimetre: 358 frames through one turn.
file(WRITE ${WORK}/short.json
     [=[{"lcorridor": {"first_leg": 2.0, "second_leg": 2.0}, "drive": {"frame_spacing": 0.01}}]=])
run_json(sim simulate lcorridor --output ${WORK}/drive --format pgm --config ${WORK}/short.json)

# The true mount (base x forward, sensor z along it) turned by 1 degree about base z.
file(READ ${WORK}/drive/sensor.json sensor)
string(JSON sensor SET "${sensor}" mount translation 0 0.81)
string(JSON sensor SET "${sensor}" mount translation 1 0.015)
string(JSON sensor SET "${sensor}" mount rotation
       "[0.495617693783, 0.495617693783, 0.504344229281, 0.504344229281]")
file(WRITE ${WORK}/perturbed.json "${sensor}")

run_json(cal calibrate mount ${WORK}/drive --sensor ${WORK}/perturbed.json --min-gap 50
         --output ${WORK}/calibrated.json)
message(STATUS "calibrate mount: ${cal}")
string(JSON yaw GET "${cal}" parameters yaw correction)
string(JSON dx GET "${cal}" parameters x correction)
string(JSON dy GET "${cal}" parameters y correction)
string(JSON held_count LENGTH "${cal}" held)
string(JSON held GET "${cal}" held 0)
string(JSON z_sigma TYPE "${cal}" parameters z sigma)
string(JSON output GET "${cal}" output)
expect_within("yaw correction (deg)" ${yaw} -1.1 -0.9)
expect_within("x correction (m)" ${dx} -0.013 -0.007)
expect_within("y correction (m)" ${dy} -0.018 -0.012)
if(NOT held_count EQUAL 1 OR NOT held STREQUAL "z" OR NOT z_sigma STREQUAL "NULL")
  message(FATAL_ERROR "expected z held without a sigma: ${cal}")
endif()
foreach(key mount start covariance residuals rms_before rms_after rounds seconds frames)
  string(JSON v ERROR_VARIABLE missing GET "${cal}" ${key})
  if(missing)
    message(FATAL_ERROR "calibrate mount: missing JSON key ${key}")
  endif()
endforeach()
if(NOT output STREQUAL "${WORK}/calibrated.json")
  message(FATAL_ERROR "written to ${output}")
endif()
file(READ ${WORK}/calibrated.json written)
string(JSON tx GET "${written}" mount translation 0)
string(JSON ty GET "${written}" mount translation 1)
string(JSON tz GET "${written}" mount translation 2)
expect_within("written lever arm x" ${tx} 0.797 0.803)
expect_within("written lever arm y" ${ty} -0.003 0.003)
expect_within("written lever arm z (held)" ${tz} 0.9999 1.0001)

# Bad input: nothing written.
expect_refused("no-such-drive" ${WORK}/x.json calibrate mount ${WORK}/no-such-drive --output ${WORK}/x.json)
run_json(straight simulate corridor --output ${WORK}/straight --frames 40 --format pgm)
expect_refused("determines none.*turns" ${WORK}/x.json calibrate mount ${WORK}/straight --output ${WORK}/x.json)
string(REGEX REPLACE "0\\.81[0-9]*" "NaN" nan_sensor "${sensor}")
file(WRITE ${WORK}/nan.json "${nan_sensor}")
expect_refused("nan.json" ${WORK}/x.json calibrate mount ${WORK}/drive --sensor ${WORK}/nan.json
               --output ${WORK}/x.json)
# JSON has no NaN; a YAML sensor file (JSON is YAML) does, and the mount is checked.
string(REPLACE "NaN" ".nan" nan_yaml "${nan_sensor}")
file(WRITE ${WORK}/nan.yaml "${nan_yaml}")
expect_refused("mount.translation.*not finite" ${WORK}/x.json calibrate mount ${WORK}/drive
               --sensor ${WORK}/nan.yaml --output ${WORK}/x.json)
expect_refused("input sensor file" ${WORK}/x.json calibrate mount ${WORK}/drive
               --sensor ${WORK}/perturbed.json --output ${WORK}/perturbed.json)
expect_refused("frames" ${WORK}/x.json calibrate mount ${WORK}/drive --frames 9:3 --output ${WORK}/x.json)
