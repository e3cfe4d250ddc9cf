find_package(GTest REQUIRED)
include(GoogleTest)

# One gtest program per area keeps rebuilds small.
function(omniprof_unit_test name)
  add_executable(${name} ${ARGN})
  omniprof_program_settings(${name})
  target_link_libraries(${name} PRIVATE omniprof::core omniprof::io omniprof::sim omniprof::plot
                                        omniprof::acquisition GTest::gtest_main GTest::gmock)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

# Synthetic frames with known line radii, shared by the extraction tests and benchmarks.
add_library(omniprof_synthetic_frame STATIC support/synthetic_frame.cpp)
omniprof_program_settings(omniprof_synthetic_frame)
target_include_directories(omniprof_synthetic_frame PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(omniprof_synthetic_frame PUBLIC omniprof::core omniprof::io)
omniprof_unit_test(test_extractor unit/test_extractor.cpp)
target_link_libraries(test_extractor PRIVATE omniprof_synthetic_frame)
add_executable(make_ring_image support/make_ring_image.cpp)
omniprof_program_settings(make_ring_image)
target_link_libraries(make_ring_image PRIVATE omniprof_synthetic_frame ${OpenCV_LIBS})
add_test(NAME cli_extract COMMAND ${CMAKE_COMMAND} -DOMNIPROF=$<TARGET_FILE:omniprof>
         -DMAKE_IMAGE=$<TARGET_FILE:make_ring_image> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_extract
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/extract.cmake)
set_tests_properties(cli_extract PROPERTIES LABELS cli)

omniprof_unit_test(test_sensor_config unit/test_sensor_config.cpp)
omniprof_unit_test(test_config_reader unit/test_config_reader.cpp)
target_link_libraries(test_config_reader PRIVATE omniprof_io_internal omniprof_core_internal nlohmann_json::nlohmann_json)
omniprof_unit_test(test_sensor_model unit/test_sensor_model.cpp)
omniprof_unit_test(test_design unit/test_design.cpp)
omniprof_unit_test(test_design_sweep unit/test_design_sweep.cpp)
omniprof_unit_test(test_plot unit/test_plot.cpp)
omniprof_unit_test(test_plot_text unit/test_plot_text.cpp)
target_link_libraries(test_plot_text PRIVATE omniprof_plot_internal ${OpenCV_LIBS})
omniprof_unit_test(test_cloud_view unit/test_cloud_view.cpp)
omniprof_unit_test(test_frame unit/test_frame.cpp)
omniprof_unit_test(test_exposure_controller unit/test_exposure_controller.cpp)
omniprof_unit_test(test_exposure_capture unit/test_exposure_capture.cpp)
omniprof_unit_test(test_pose unit/test_pose.cpp)
omniprof_unit_test(test_input_validation unit/test_input_validation.cpp)
target_link_libraries(test_input_validation PRIVATE omniprof::calibration)
omniprof_unit_test(test_mirror_center unit/test_mirror_center.cpp)
target_link_libraries(test_mirror_center PRIVATE omniprof::calibration ${OpenCV_LIBS})
omniprof_unit_test(test_dataset unit/test_dataset.cpp)
omniprof_unit_test(test_raw_frames unit/test_raw_frames.cpp)
omniprof_unit_test(test_odometry unit/test_odometry.cpp)
omniprof_unit_test(test_param_estimation unit/test_param_estimation.cpp)
target_link_libraries(test_param_estimation PRIVATE omniprof::calibration Ceres::ceres)
omniprof_unit_test(test_range_equation unit/test_range_equation.cpp)
target_link_libraries(test_range_equation PRIVATE Ceres::ceres)
omniprof_unit_test(test_cloud_io unit/test_cloud_io.cpp)
omniprof_unit_test(test_reconstruction unit/test_reconstruction.cpp)
omniprof_unit_test(test_target_edges unit/test_target_edges.cpp)
target_link_libraries(test_target_edges PRIVATE omniprof::calibration ${OpenCV_LIBS})
omniprof_unit_test(test_virtual_sensor unit/test_virtual_sensor.cpp)
omniprof_unit_test(test_sim_extraction unit/test_sim_extraction.cpp)
omniprof_unit_test(test_odometry_error unit/test_odometry_error.cpp)
omniprof_unit_test(test_field_extraction unit/test_field_extraction.cpp)
omniprof_unit_test(test_peak_centre unit/test_peak_centre.cpp)
target_link_libraries(test_peak_centre PRIVATE omniprof_core_internal)

# Ring datasets with known radii for the pipeline and CLI tests.
add_library(omniprof_ring_dataset STATIC support/ring_dataset.cpp)
omniprof_program_settings(omniprof_ring_dataset)
target_link_libraries(omniprof_ring_dataset PUBLIC omniprof_synthetic_frame)
add_executable(make_test_dataset support/make_test_dataset.cpp)
omniprof_program_settings(make_test_dataset)
target_link_libraries(make_test_dataset PRIVATE omniprof_ring_dataset)
omniprof_unit_test(test_process unit/test_process.cpp)
target_link_libraries(test_process PRIVATE omniprof_ring_dataset)
omniprof_unit_test(test_bad_inputs_files unit/test_bad_inputs_files.cpp)
omniprof_unit_test(test_bad_inputs_outputs unit/test_bad_inputs_outputs.cpp)
target_link_libraries(test_bad_inputs_outputs PRIVATE omniprof_ring_dataset)
omniprof_unit_test(test_corridor unit/test_corridor.cpp)
omniprof_unit_test(test_capture_session unit/test_capture_session.cpp)
target_link_libraries(test_capture_session PRIVATE omniprof_acquisition_internal)
omniprof_unit_test(test_instrument unit/test_instrument.cpp)
target_link_libraries(test_instrument PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
omniprof_unit_test(test_acquisition_options unit/test_acquisition_options.cpp)

# The CLI as a user runs it.
add_test(NAME cli_design COMMAND ${CMAKE_COMMAND} -DOMNIPROF=$<TARGET_FILE:omniprof>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_design -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/design.cmake)
set_tests_properties(cli_design PROPERTIES LABELS cli)
add_test(NAME cli_simulate COMMAND ${CMAKE_COMMAND} -DOMNIPROF=$<TARGET_FILE:omniprof>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_simulate -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/simulate.cmake)
set_tests_properties(cli_simulate PROPERTIES LABELS cli)
add_test(NAME cli_design_sweep COMMAND ${CMAKE_COMMAND} -DOMNIPROF=$<TARGET_FILE:omniprof>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_design_sweep -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/design_sweep.cmake)
set_tests_properties(cli_design_sweep PROPERTIES LABELS cli)
add_test(NAME cli_process COMMAND ${CMAKE_COMMAND} -DOMNIPROF=$<TARGET_FILE:omniprof>
         -DMAKE_DATASET=$<TARGET_FILE:make_test_dataset>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_process -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/process.cmake)
set_tests_properties(cli_process PROPERTIES LABELS cli)
add_test(NAME cli_arg_order COMMAND ${CMAKE_COMMAND} -DOMNIPROF=$<TARGET_FILE:omniprof>
         -DMAKE_DATASET=$<TARGET_FILE:make_test_dataset>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_arg_order -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/arg_order.cmake)
set_tests_properties(cli_arg_order PROPERTIES LABELS cli)
add_test(NAME cli_corridor COMMAND ${CMAKE_COMMAND} -DOMNIPROF=$<TARGET_FILE:omniprof>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_corridor -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/corridor.cmake)
set_tests_properties(cli_corridor PROPERTIES LABELS cli)
add_test(NAME cli_refine COMMAND ${CMAKE_COMMAND} -DOMNIPROF=$<TARGET_FILE:omniprof>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_refine -DSANITIZED=${OMNIPROF_SANITIZE} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/refine.cmake)
set_tests_properties(cli_refine PROPERTIES LABELS cli)
add_test(NAME cli_corridor_field COMMAND ${CMAKE_COMMAND} -DOMNIPROF=$<TARGET_FILE:omniprof>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_corridor_field -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/corridor_field.cmake)
set_tests_properties(cli_corridor_field PROPERTIES LABELS cli)
add_test(NAME cli_calibrate_args COMMAND ${CMAKE_COMMAND} -DOMNIPROF=$<TARGET_FILE:omniprof>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_calibrate_args -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/calibrate_args.cmake)
set_tests_properties(cli_calibrate_args PROPERTIES LABELS cli)
add_test(NAME cli_calibrate COMMAND ${CMAKE_COMMAND} -DOMNIPROF=$<TARGET_FILE:omniprof>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_calibrate -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/calibrate.cmake)
set_tests_properties(cli_calibrate PROPERTIES LABELS cli)
add_test(NAME cli_calibrate_mount COMMAND ${CMAKE_COMMAND} -DOMNIPROF=$<TARGET_FILE:omniprof>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_calibrate_mount -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/calibrate_mount.cmake)
set_tests_properties(cli_calibrate_mount PROPERTIES LABELS cli)

# A consumer project built against the installed tree with find_package(OmniProf),
# and its main.cpp again with the flags of the installed omniprof.pc.
find_package(PkgConfig REQUIRED)
if(NOT OMNIPROF_SANITIZE)
  add_test(NAME install_consumer COMMAND ${CMAKE_COMMAND}
           -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
           -DPKG_CONFIG=${PKG_CONFIG_EXECUTABLE} -DCXX=${CMAKE_CXX_COMPILER}
           -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_work -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
  set_tests_properties(install_consumer PROPERTIES LABELS install)
endif()

# The Python module, through Debian's interpreter and pytest. pytest's temporary folders
# and Dask's scratch space stay in the build tree (their defaults are in /tmp).
set(OMNIPROF_PYTEST_TMP ${CMAKE_CURRENT_BINARY_DIR}/pytest-tmp)
file(MAKE_DIRECTORY ${OMNIPROF_PYTEST_TMP})
set(OMNIPROF_PYTEST ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider)
set(OMNIPROF_DASK_TMP "DASK_TEMPORARY_DIRECTORY=${CMAKE_CURRENT_BINARY_DIR}/dask-tmp")
if(OMNIPROF_BUILD_PYTHON)
  add_test(NAME python_tests
           COMMAND ${OMNIPROF_PYTEST} --basetemp=${OMNIPROF_PYTEST_TMP}/python
                   ${CMAKE_CURRENT_SOURCE_DIR}/python --ignore=${CMAKE_CURRENT_SOURCE_DIR}/python/test_aravis.py)
  set_tests_properties(python_tests PROPERTIES LABELS python
    ENVIRONMENT "OMNIPROF_PYTHONPATH=${CMAKE_BINARY_DIR}/python_bindings;OMNIPROF_BIN=$<TARGET_FILE:omniprof>;${OMNIPROF_DASK_TMP}")
endif()

# omniprof.distributed on a real cluster: dask-scheduler and two dask-worker processes on
# loopback, in a network namespace of their own.
if(OMNIPROF_BUILD_PYTHON)
  add_test(NAME dask_cluster
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/support/netns_run.sh ${OMNIPROF_PYTEST}
                   --basetemp=${OMNIPROF_PYTEST_TMP}/dask_cluster
                   ${CMAKE_CURRENT_SOURCE_DIR}/integration/test_dask_cluster.py)
  set_tests_properties(dask_cluster PROPERTIES LABELS integration TIMEOUT 600
    ENVIRONMENT "OMNIPROF_PYTHONPATH=${CMAKE_BINARY_DIR}/python_bindings;OMNIPROF_BIN=$<TARGET_FILE:omniprof>;${OMNIPROF_DASK_TMP}")
endif()

# Clouds read by tools nobody here wrote (docs/formats.md): Open3D and PCL from Debian,
# npm's MCAP, ROS 2 CDR, PLY and LAS readers (installed into the build tree).
set(OMNIPROF_CLOUDS ${CMAKE_CURRENT_BINARY_DIR}/formats_clouds)
add_test(NAME formats_clouds
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/formats/make_clouds.sh $<TARGET_FILE:omniprof> ${OMNIPROF_CLOUDS})
set_tests_properties(formats_clouds PROPERTIES LABELS formats FIXTURES_SETUP formats_clouds)
if(OMNIPROF_BUILD_PYTHON)
  foreach(reader open3d pcl)
    add_test(NAME formats_${reader}
             COMMAND ${OMNIPROF_PYTEST} --basetemp=${OMNIPROF_PYTEST_TMP}/${reader}
                     ${CMAKE_CURRENT_SOURCE_DIR}/formats/test_${reader}.py)
    set_tests_properties(formats_${reader} PROPERTIES LABELS "formats;python" FIXTURES_REQUIRED formats_clouds
      ENVIRONMENT "OMNIPROF_PYTHONPATH=${CMAKE_BINARY_DIR}/python_bindings;OMNIPROF_CLOUDS=${OMNIPROF_CLOUDS}")
  endforeach()
endif()
# Device drivers against simulated devices (pseudo-terminals; no network).
add_library(omniprof_test_support STATIC support/laser_simulator.cpp)
omniprof_program_settings(omniprof_test_support)
target_include_directories(omniprof_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(omniprof_test_support PUBLIC Threads::Threads)

omniprof_unit_test(test_serial_line unit/test_serial_line.cpp)
target_link_libraries(test_serial_line PRIVATE omniprof::serial)
omniprof_unit_test(test_laser unit/test_laser.cpp)
target_link_libraries(test_laser PRIVATE omniprof::laser omniprof_test_support)
omniprof_unit_test(test_usb_io_protocol unit/test_usb_io_protocol.cpp)
target_link_libraries(test_usb_io_protocol PRIVATE omniprof::laser)

add_executable(laser_session_child support/laser_session_child.cpp)
omniprof_program_settings(laser_session_child)
target_link_libraries(laser_session_child PRIVATE omniprof::laser)
omniprof_unit_test(test_laser_signals unit/test_laser_signals.cpp)
target_link_libraries(test_laser_signals PRIVATE omniprof_test_support)
target_compile_definitions(test_laser_signals PRIVATE LASER_SESSION_CHILD="$<TARGET_FILE:laser_session_child>")
add_dependencies(test_laser_signals laser_session_child)

omniprof_unit_test(test_pose_wire unit/test_pose_wire.cpp)
target_link_libraries(test_pose_wire PRIVATE omniprof::odometry)
omniprof_unit_test(test_pose_buffer unit/test_pose_buffer.cpp)
target_link_libraries(test_pose_buffer PRIVATE omniprof::odometry)
omniprof_unit_test(test_odometry_sources unit/test_odometry_sources.cpp)
target_link_libraries(test_odometry_sources PRIVATE omniprof::odometry)

# Socket tests run in a network namespace of their own (support/netns_run.sh),
# so they are one CTest entry each rather than discovered test by test.
add_executable(test_odometry_net integration/test_odometry_net.cpp)
omniprof_program_settings(test_odometry_net)
target_link_libraries(test_odometry_net PRIVATE omniprof::odometry Boost::headers GTest::gtest_main)
add_test(NAME odometry_net COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/support/netns_run.sh $<TARGET_FILE:test_odometry_net>)
set_tests_properties(odometry_net PROPERTIES LABELS integration TIMEOUT 300)

# The Aravis driver: pure parts as unit tests, the rest against Aravis's GigE fake camera,
# every test process in its own network namespace (the fake listens on 127.0.0.1:3956).
omniprof_unit_test(test_pixel_unpack unit/test_pixel_unpack.cpp)
target_link_libraries(test_pixel_unpack PRIVATE omniprof_aravis_internal)
omniprof_unit_test(test_frame_indexer unit/test_frame_indexer.cpp)
target_link_libraries(test_frame_indexer PRIVATE omniprof_aravis_internal)
omniprof_unit_test(test_aravis_config unit/test_aravis_config.cpp)
target_link_libraries(test_aravis_config PRIVATE omniprof::aravis)

# A gtest program against the GigE fake camera; every test process runs in its own network
# namespace (support/netns_run.sh as the "emulator" of the discovered tests).
function(omniprof_fake_camera_test name timeout)
  add_executable(${name} integration/${name}.cpp)
  omniprof_program_settings(${name})
  target_link_libraries(${name} PRIVATE omniprof::aravis omniprof::acquisition omniprof::sim PkgConfig::ARAVIS
                                        GTest::gtest_main ${ARGN})
  target_compile_definitions(${name} PRIVATE OMNIPROF_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  set_target_properties(${name} PROPERTIES
    CROSSCOMPILING_EMULATOR "sh;${CMAKE_CURRENT_SOURCE_DIR}/support/netns_run.sh")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT ${timeout})
endfunction()

omniprof_fake_camera_test(test_aravis_fake 120)
# Capture end to end: virtual-sensor frames through the GigE fake camera, and the CLI.
omniprof_fake_camera_test(test_camera_line_laser 120 omniprof::laser)
omniprof_fake_camera_test(test_capture_fake 180)

# The whole instrument: `omniprof capture` with the fake camera, a pty laser and TCP odometry.
omniprof_fake_camera_test(test_capture_devices 240 omniprof_test_support nlohmann_json::nlohmann_json)
target_compile_definitions(test_capture_devices PRIVATE OMNIPROF_CLI="$<TARGET_FILE:omniprof>")
add_dependencies(test_capture_devices omniprof)

add_executable(omniprof_fake_camera support/fake_camera_main.cpp)
omniprof_program_settings(omniprof_fake_camera)
target_link_libraries(omniprof_fake_camera PRIVATE omniprof::core omniprof::io omniprof::sim PkgConfig::ARAVIS)

# aravis: sources from Python, against the fake camera started by the test, in a namespace of its own.
if(OMNIPROF_BUILD_PYTHON)
  add_test(NAME python_aravis COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/support/netns_run.sh
           ${OMNIPROF_PYTEST} --basetemp=${OMNIPROF_PYTEST_TMP}/aravis
           ${CMAKE_CURRENT_SOURCE_DIR}/python/test_aravis.py)
  set_tests_properties(python_aravis PROPERTIES LABELS "python;integration" TIMEOUT 300
    ENVIRONMENT "OMNIPROF_PYTHONPATH=${CMAKE_BINARY_DIR}/python_bindings;OMNIPROF_FAKE_CAMERA=$<TARGET_FILE:omniprof_fake_camera>;OMNIPROF_FAKE_CAMERA_XML=${CMAKE_CURRENT_SOURCE_DIR}/data/omniprof-fake-camera.xml")
endif()

# Bad input, one family a case (issue 15): usage errors, numeric values, misleading messages, friction.
foreach(case usage values messages friction)
  add_test(NAME cli_bad_input_${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input.sh ${case}
           $<TARGET_FILE:omniprof> ${CMAKE_CURRENT_BINARY_DIR}/cli_bad_input_${case})
  set_tests_properties(cli_bad_input_${case} PROPERTIES LABELS cli TIMEOUT 300)
endforeach()

foreach(case sim sigint diskfull)
  add_test(NAME cli_capture_${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/capture.sh ${case}
           $<TARGET_FILE:omniprof> ${CMAKE_CURRENT_BINARY_DIR}/cli_capture_${case})
  set_tests_properties(cli_capture_${case} PROPERTIES LABELS cli TIMEOUT 300)
endforeach()
foreach(case overlap stale bounds outputs diskfull signals)
  add_test(NAME cli_bad_inputs_${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_inputs.sh ${case}
           $<TARGET_FILE:omniprof> ${CMAKE_CURRENT_BINARY_DIR}/cli_bad_inputs_${case})
  set_tests_properties(cli_bad_inputs_${case} PROPERTIES LABELS cli TIMEOUT 300)
endforeach()
add_test(NAME cli_capture_fake COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/support/netns_run.sh
         bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/capture.sh fake $<TARGET_FILE:omniprof>
         ${CMAKE_CURRENT_BINARY_DIR}/cli_capture_fake $<TARGET_FILE:omniprof_fake_camera>
         ${CMAKE_CURRENT_SOURCE_DIR}/data/omniprof-fake-camera.xml)
set_tests_properties(cli_capture_fake PROPERTIES LABELS "cli;integration" TIMEOUT 300)
add_test(NAME cli_capture_fake_exposure COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/support/netns_run.sh
         bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/capture.sh fake_exposure $<TARGET_FILE:omniprof>
         ${CMAKE_CURRENT_BINARY_DIR}/cli_capture_fake_exposure $<TARGET_FILE:omniprof_fake_camera>
         ${CMAKE_CURRENT_SOURCE_DIR}/data/omniprof-fake-camera.xml)
# A closed loop at 10 frames/s: beside the CPU-heavy refiner tests on 2 cores (the sanitizer
# build) its frames queued for seconds and the loop, acting on old frames, missed its
# 15-frame convergence once; alone it passed every time.
set_tests_properties(cli_capture_fake_exposure PROPERTIES LABELS "cli;integration" TIMEOUT 300 RUN_SERIAL ON)

# The parsers' fuzz targets over their corpus (scripts/fuzz.sh runs them under libFuzzer).
add_subdirectory(fuzz)

# The live view: encodings as unit tests, the server on real sockets in a namespace of its own.
omniprof_unit_test(test_live_protocol unit/test_live_protocol.cpp)
target_link_libraries(test_live_protocol PRIVATE omniprof_live_internal nlohmann_json::nlohmann_json)
add_executable(test_live_server integration/test_live_server.cpp)
omniprof_program_settings(test_live_server)
target_link_libraries(test_live_server PRIVATE omniprof::live Boost::headers nlohmann_json::nlohmann_json GTest::gtest_main)
add_test(NAME live_server COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/support/netns_run.sh $<TARGET_FILE:test_live_server>)
set_tests_properties(live_server PROPERTIES LABELS integration TIMEOUT 300)

# Real clients nobody here wrote: the Foxglove reference client and Debian's headless chromium
# against the live view, npm's MCAP, ROS 2 CDR, PLY and LAS readers against our files. The npm
# packages (tests/node/package-lock.json) are installed into the build tree by one fixture;
# the live tests run in a network namespace of their own.
find_program(NODE_EXECUTABLE node)
find_program(NPM_EXECUTABLE npm)
if(NODE_EXECUTABLE AND NPM_EXECUTABLE)
  add_test(NAME npm_install COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/install-npm.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(npm_install PROPERTIES FIXTURES_SETUP npm LABELS "node;browser;formats" TIMEOUT 600)
  foreach(case protocol page)
    add_test(NAME live_${case} COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/support/netns_run.sh
             sh ${CMAKE_CURRENT_SOURCE_DIR}/node/run.sh ${CMAKE_BINARY_DIR}/node live_${case}.test.mjs)
    set_tests_properties(live_${case} PROPERTIES FIXTURES_REQUIRED npm TIMEOUT 300
      ENVIRONMENT "OMNIPROF=$<TARGET_FILE:omniprof>;WORK=${CMAKE_CURRENT_BINARY_DIR}/live_${case}")
  endforeach()
  set_tests_properties(live_protocol PROPERTIES LABELS node)
  set_tests_properties(live_page PROPERTIES LABELS browser)
  foreach(reader mcap las)
    add_test(NAME formats_node_${reader}
             COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/node/run.sh ${CMAKE_BINARY_DIR}/node formats_${reader}.test.mjs)
    set_tests_properties(formats_node_${reader} PROPERTIES LABELS "formats;node" TIMEOUT 300
      FIXTURES_REQUIRED "formats_clouds;npm" ENVIRONMENT "OMNIPROF_CLOUDS=${OMNIPROF_CLOUDS}")
  endforeach()
endif()

# Trajectory refinement on virtual drives (ray truth, no rendering).
add_library(omniprof_drive_profiles STATIC support/drive_profiles.cpp)
omniprof_program_settings(omniprof_drive_profiles)
target_include_directories(omniprof_drive_profiles PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(omniprof_drive_profiles PUBLIC omniprof::core omniprof::sim omniprof::calibration)
omniprof_unit_test(test_trajectory_refiner unit/test_trajectory_refiner.cpp)
target_link_libraries(test_trajectory_refiner PRIVATE omniprof_drive_profiles)
omniprof_unit_test(test_mount_calibrator unit/test_mount_calibrator.cpp)
target_link_libraries(test_mount_calibrator PRIVATE omniprof_drive_profiles omniprof_calibration_internal)
if(OMNIPROF_SANITIZE)
  # Shorter drives under ASan (40x slower): memory errors show on them as well.
  target_compile_definitions(test_mount_calibrator PRIVATE OMNIPROF_SANITIZED_BUILD)
  target_compile_definitions(test_trajectory_refiner PRIVATE OMNIPROF_SANITIZED_BUILD)
endif()
