# SPDX-License-Identifier: BSD-3-Clause
# omniprof process --refine as a user runs it (docs/reconstruction.md): a corridor drive
# with jittered odometry gets closer to the truth, writes trajectory.csv and reports its
# windows; without --refine nothing of it appears; bad use is a clear error.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

include(${CMAKE_CURRENT_LIST_DIR}/run_json.cmake)

file(WRITE ${WORK}/jitter.json
     [=[{"odometry_error": {"jitter_position": 0.005, "jitter_rotation_deg": 0.3, "scale": 0.01}}]=])
file(MAKE_DIRECTORY ${WORK}/plain ${WORK}/refined)
run_json(sim simulate corridor --output ${WORK}/drive --frames 60 --format pgm --config ${WORK}/jitter.json)
if(NOT EXISTS ${WORK}/drive/truth_trajectory.csv)
  message(FATAL_ERROR "simulate wrote no truth_trajectory.csv for a moving sensor")
endif()

# Without --refine: the outputs of before, no trajectory, no refinement report.
run_json(plain process ${WORK}/drive --output ${WORK}/plain/cloud.ply)
string(JSON has_refinement ERROR_VARIABLE missing GET "${plain}" refinement)
if(NOT missing OR EXISTS ${WORK}/plain/trajectory.csv)
  message(FATAL_ERROR "process without --refine refined: ${plain}")
endif()

run_json(refined process ${WORK}/drive --output ${WORK}/refined/cloud.ply --refine)
string(JSON windows GET "${refined}" refinement window_count)
string(JSON trajectory GET "${refined}" refinement trajectory)
string(JSON before GET "${refined}" refinement rms_before)
string(JSON after GET "${refined}" refinement rms_after)
string(JSON points GET "${refined}" points)
string(JSON plain_points GET "${plain}" points)
message(STATUS "refine: ${windows} windows, residual RMS ${before} -> ${after} m")
if(windows LESS 1 OR NOT after LESS before OR NOT points EQUAL plain_points)
  message(FATAL_ERROR "refinement report: ${refined}")
endif()
if(NOT trajectory STREQUAL "${WORK}/refined/trajectory.csv")
  message(FATAL_ERROR "trajectory written to ${trajectory}")
endif()
file(STRINGS ${trajectory} rows)
list(LENGTH rows n)
math(EXPR poses "${n} - 1")
if(NOT poses EQUAL 60)
  message(FATAL_ERROR "trajectory.csv holds ${poses} poses for 60 frames")
endif()

run_json(eval_plain evaluate ${WORK}/plain/cloud.ply --truth ${WORK}/drive)
run_json(eval_refined evaluate ${WORK}/refined/cloud.ply --truth ${WORK}/drive)
string(JSON rms_plain GET "${eval_plain}" rms)
string(JSON rms_refined GET "${eval_refined}" rms)
message(STATUS "refine: world error RMS ${rms_plain} -> ${rms_refined} m")
if(NOT rms_refined LESS rms_plain)
  message(FATAL_ERROR "--refine did not bring the cloud closer to the truth")
endif()

# --trajectory names the file; it needs --refine.
run_json(named process ${WORK}/drive --output ${WORK}/named.ply --refine --trajectory ${WORK}/poses.csv)
if(NOT EXISTS ${WORK}/poses.csv)
  message(FATAL_ERROR "--trajectory ${WORK}/poses.csv not written")
endif()
execute_process(COMMAND ${OMNIPROF} process ${WORK}/drive --output ${WORK}/bad.ply --trajectory ${WORK}/t.csv
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc OR NOT err MATCHES "--refine" OR EXISTS ${WORK}/bad.ply)
  message(FATAL_ERROR "--trajectory without --refine: status ${rc}, ${err}")
endif()

# --straight-walls: a short L corridor (straight stretches of 2.5 m, a frame each
# centimetre) whose odometry drifts 0.5 deg/m in heading. The bias is found and removed;
# the cloud comes within 2 mm of the truth, where --refine alone leaves it centimetres off.
file(WRITE ${WORK}/drift.json
     [=[{"lcorridor": {"first_leg": 3.5, "second_leg": 3.5}, "drive": {"frame_spacing": 0.01},
        "odometry_error": {"heading_bias_deg_per_m": 0.5}}]=])
run_json(sim_l simulate lcorridor --output ${WORK}/turn --format pgm --config ${WORK}/drift.json)
run_json(walls process ${WORK}/turn --output ${WORK}/walls.ply --refine --straight-walls --threads 2)
string(JSON applied GET "${walls}" refinement heading_bias applied)
string(JSON bias GET "${walls}" refinement heading_bias deg_per_m)
message(STATUS "straight walls: heading bias ${bias} deg/m, removed: ${applied}")
if(NOT applied OR bias LESS 0.48 OR bias GREATER 0.52)
  message(FATAL_ERROR "--straight-walls: ${walls}")
endif()
run_json(eval_walls evaluate ${WORK}/walls.ply --truth ${WORK}/turn)
string(JSON rms_walls GET "${eval_walls}" rms)
message(STATUS "straight walls: world error RMS ${rms_walls} m")
if(NOT rms_walls LESS 0.002)
  message(FATAL_ERROR "--straight-walls left the L corridor ${rms_walls} m RMS off")
endif()
# The comparison with --refine alone takes minutes under ASan and checks no memory the
# run above did not: the other builds do it.
if(NOT SANITIZED)
  run_json(local process ${WORK}/turn --output ${WORK}/local.ply --refine --threads 2)
  string(JSON bias_key ERROR_VARIABLE no_bias GET "${local}" refinement heading_bias)
  run_json(eval_local evaluate ${WORK}/local.ply --truth ${WORK}/turn)
  string(JSON rms_local GET "${eval_local}" rms)
  message(STATUS "--refine alone: world error RMS ${rms_local} m")
  if(NOT no_bias OR NOT rms_local GREATER 0.01)
    message(FATAL_ERROR "--refine without --straight-walls: ${rms_local} m, ${local}")
  endif()
endif()
execute_process(COMMAND ${OMNIPROF} process ${WORK}/turn --output ${WORK}/bad.ply --straight-walls
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "--refine" OR EXISTS ${WORK}/bad.ply)
  message(FATAL_ERROR "--straight-walls without --refine: status ${rc}, ${err}")
endif()
