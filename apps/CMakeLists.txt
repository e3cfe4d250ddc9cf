find_package(CLI11 REQUIRED)

# The OpenCV ways of extracting the line, the yardstick of `omniprof bench` and bench_extract.
add_library(omniprof_extract_baselines STATIC baselines/extract_baselines.cpp)
omniprof_target_settings(omniprof_extract_baselines)
target_include_directories(omniprof_extract_baselines PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/baselines)
target_link_libraries(omniprof_extract_baselines PUBLIC omniprof::core PRIVATE ${OpenCV_LIBS})

add_executable(omniprof
  omniprof/main.cpp
  omniprof/cmd_calibrate.cpp
  omniprof/cmd_design.cpp
  omniprof/cmd_extract.cpp
  omniprof/cmd_bench.cpp
  omniprof/image_input.cpp
  omniprof/cmd_capture.cpp
  omniprof/capture_live.cpp
  omniprof/cmd_simulate.cpp
  omniprof/cmd_evaluate.cpp
  omniprof/cmd_process.cpp
  omniprof/cmd_process_many.cpp
  omniprof/cmd_view.cpp
  omniprof/cmd_measure.cpp
  omniprof/cmd_serve.cpp
  omniprof/usage_error.cpp
  omniprof/interruptible.cpp
)
omniprof_target_settings(omniprof)
target_link_libraries(omniprof PRIVATE omniprof::core omniprof_core_internal omniprof::io omniprof::sim omniprof::plot
  omniprof::acquisition omniprof_extract_baselines omniprof::calibration omniprof::aravis omniprof::laser omniprof::odometry omniprof::live CLI11::CLI11 nlohmann_json::nlohmann_json
                                       fmt::fmt ${OpenCV_LIBS})
install(TARGETS omniprof RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
