find_package(CLI11 REQUIRED)

add_executable(omniprof
  omniprof/main.cpp
  omniprof/cmd_calibrate.cpp
  omniprof/cmd_design.cpp
  omniprof/cmd_extract.cpp
  omniprof/cmd_bench.cpp
  omniprof/image_input.cpp
  omniprof/cmd_capture.cpp
  omniprof/capture_lasers.cpp
  omniprof/capture_odometry.cpp
  omniprof/cmd_simulate.cpp
  omniprof/cmd_evaluate.cpp
  omniprof/cmd_process.cpp
  omniprof/cmd_process_many.cpp
  omniprof/cmd_view.cpp
  omniprof/cmd_measure.cpp
)
omniprof_target_settings(omniprof)
target_link_libraries(omniprof PRIVATE omniprof::sdk omniprof::calibration omniprof::aravis omniprof::laser omniprof::odometry CLI11::CLI11 nlohmann_json::nlohmann_json
                                       fmt::fmt ${OpenCV_LIBS})
install(TARGETS omniprof EXPORT OmniProfTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
