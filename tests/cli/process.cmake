# SPDX-License-Identifier: BSD-3-Clause
# omniprof process as a user runs it: a good run, then each kind of bad input must
# give a clear error, a non-zero exit and no output file.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

function(make_dataset dir)
  execute_process(COMMAND ${MAKE_DATASET} ${dir} ${ARGN} RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "make_test_dataset ${dir} failed: ${err}")
  endif()
endfunction()

# expect_failure_to(NAME DATASET OUTPUT PATTERN): the error must match PATTERN.
function(expect_failure_to name dataset out pattern)
  execute_process(COMMAND ${OMNIPROF} process ${dataset} --output ${out}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE err)
  if(NOT rc)
    message(FATAL_ERROR "${name}: exit status 0, expected an error")
  endif()
  if(NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "${name}: error does not match '${pattern}': ${err}")
  endif()
  if(EXISTS ${out})
    message(FATAL_ERROR "${name}: ${out} was left behind")
  endif()
  get_filename_component(base ${out} NAME)
  file(GLOB leftovers ${WORK}/.${base}*)
  if(leftovers)
    message(FATAL_ERROR "${name}: temporary files left: ${leftovers}")
  endif()
  message(STATUS "${name}: ${err}")
endfunction()

function(expect_failure name dataset pattern)
  expect_failure_to(${name} ${dataset} ${WORK}/${name}.ply "${pattern}")
endfunction()

# --- a good run, every output format, with odometry covering frames 1..4 of 6 ---
make_dataset(${WORK}/good --frames 6 --odometry 1 4)
foreach(ext ply obj pcd)
  execute_process(COMMAND ${OMNIPROF} process ${WORK}/good --output ${WORK}/good.${ext} --json
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "process to .${ext} failed: ${err}")
  endif()
  string(JSON frames GET "${out}" frames)
  string(JSON points GET "${out}" points)
  string(JSON skipped GET "${out}" skipped_frames)
  string(JSON fps GET "${out}" fps)
  string(JSON seconds GET "${out}" seconds)
  if(NOT frames EQUAL 6 OR NOT skipped EQUAL 2 OR points LESS 1000)
    message(FATAL_ERROR ".${ext}: unexpected summary ${out}")
  endif()
  if(NOT EXISTS ${WORK}/good.${ext})
    message(FATAL_ERROR "no ${WORK}/good.${ext}")
  endif()
endforeach()
file(STRINGS ${WORK}/good.obj vertices REGEX "^v ")
list(LENGTH vertices n)
if(NOT n EQUAL points)
  message(FATAL_ERROR "good.obj holds ${n} vertices, the summary says ${points}")
endif()
# stderr is not a terminal here: no progress line.
execute_process(COMMAND ${OMNIPROF} process ${WORK}/good --output ${WORK}/quiet.ply
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc OR NOT err STREQUAL "")
  message(FATAL_ERROR "process wrote to a non-terminal stderr: ${err}")
endif()

# --- truncated image ---
make_dataset(${WORK}/truncated --frames 3)
execute_process(COMMAND truncate -s 300 ${WORK}/truncated/frames/00000001.png RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "cannot truncate")
endif()
expect_failure(truncated ${WORK}/truncated "00000001\\.png: not a readable image")

# --- corrupt image ---
make_dataset(${WORK}/corrupt --frames 3)
file(WRITE ${WORK}/corrupt/frames/00000002.png "this is not a PNG file")
expect_failure(corrupt ${WORK}/corrupt "00000002\\.png")

# --- image size disagreeing with sensor.json ---
make_dataset(${WORK}/size --frames 2)
file(READ ${WORK}/size/sensor.json sensor)
string(REPLACE "\"width\": 320" "\"width\": 330" sensor "${sensor}")
file(WRITE ${WORK}/size/sensor.json "${sensor}")
expect_failure(size ${WORK}/size "0000000[01]\\.png: image is 320 x 240 but the sensor file says 330 x 240")

# --- bit depth disagreeing with sensor.json ---
make_dataset(${WORK}/depth --frames 2)
file(READ ${WORK}/depth/sensor.json sensor)
string(REPLACE "\"pixel_size\"" "\"bit_depth\": 12, \"pixel_size\"" sensor "${sensor}")
file(WRITE ${WORK}/depth/sensor.json "${sensor}")
expect_failure(depth ${WORK}/depth "0000000[01]\\.png: image has 8 significant bits but the sensor file says camera\\.bit_depth 12")

# --- malformed CSV rows: frames.csv and odometry.csv, naming file and line ---
make_dataset(${WORK}/badcsv --frames 3)
file(WRITE ${WORK}/badcsv/frames.csv "index,timestamp_ns\n0,0\n1,40000000\n2,8000x000\n")
expect_failure(badcsv ${WORK}/badcsv "frames\\.csv:4: timestamp_ns '8000x000' is not an integer")
make_dataset(${WORK}/badodo --frames 3 --odometry 0 2)
file(APPEND ${WORK}/badodo/odometry.csv "2000000000,1,2,3\n")
expect_failure(badodo ${WORK}/badodo "odometry\\.csv:[0-9]+: expected 8 fields")

# --- non-increasing odometry timestamps ---
make_dataset(${WORK}/backwards --frames 3)
file(WRITE ${WORK}/backwards/odometry.csv
  "timestamp_ns,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n2000000000,1,0,0,1,0,0,0\n1500000000,2,0,0,1,0,0,0\n")
expect_failure(backwards ${WORK}/backwards "odometry\\.csv:4: timestamp 1500000000 does not increase")

# --- empty dataset ---
make_dataset(${WORK}/empty --frames 0)
expect_failure(empty ${WORK}/empty "holds no frames")
expect_failure(nodir ${WORK}/does-not-exist "does not exist")

# --- unwritable output path; unknown extension ---
expect_failure_to(unwritable ${WORK}/good ${WORK}/no-such-dir/c.ply "cannot write .*no-such-dir/c\\.ply")
expect_failure_to(extension ${WORK}/good ${WORK}/extension.xyz "unknown point-cloud extension")
