find_package(GTest REQUIRED)
include(GoogleTest)

# One gtest program per area keeps rebuilds small.
function(omniprof_unit_test name)
  add_executable(${name} ${ARGN})
  omniprof_program_settings(${name})
  target_link_libraries(${name} PRIVATE omniprof::sdk GTest::gtest_main GTest::gmock)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

omniprof_unit_test(test_sensor_config unit/test_sensor_config.cpp)
omniprof_unit_test(test_sensor_model unit/test_sensor_model.cpp)
omniprof_unit_test(test_design unit/test_design.cpp)
omniprof_unit_test(test_frame unit/test_frame.cpp)
omniprof_unit_test(test_pose unit/test_pose.cpp)
omniprof_unit_test(test_mirror_center unit/test_mirror_center.cpp)
target_link_libraries(test_mirror_center PRIVATE omniprof::calibration ${OpenCV_LIBS})
omniprof_unit_test(test_dataset unit/test_dataset.cpp)
omniprof_unit_test(test_odometry unit/test_odometry.cpp)
omniprof_unit_test(test_param_estimation unit/test_param_estimation.cpp)
target_link_libraries(test_param_estimation PRIVATE omniprof::calibration Ceres::ceres)

# The CLI as a user runs it.
add_test(NAME cli_design COMMAND ${CMAKE_COMMAND} -DOMNIPROF=$<TARGET_FILE:omniprof>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_design -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/design.cmake)
set_tests_properties(cli_design PROPERTIES LABELS cli)

# A consumer project built against the installed tree with find_package(OmniProf).
if(NOT OMNIPROF_SANITIZE)
  add_test(NAME install_consumer COMMAND ${CMAKE_COMMAND}
           -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
           -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_work -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
  set_tests_properties(install_consumer PROPERTIES LABELS install)
endif()

# The Python module, through Debian's interpreter and pytest.
if(OMNIPROF_BUILD_PYTHON)
  add_test(NAME python_tests
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_tests PROPERTIES LABELS python
    ENVIRONMENT "OMNIPROF_PYTHONPATH=${CMAKE_BINARY_DIR}/python_bindings;OMNIPROF_BIN=$<TARGET_FILE:omniprof>")
endif()
