omniprof_add_library(NAME omniprof_calibration EXPORT_NAME calibration SOURCES
  src/board_measurement.cpp
  src/calibration_report.cpp
  src/ellipse.cpp
  src/image.cpp
  src/mirror_center.cpp
  src/overlay.cpp
  src/param_estimation.cpp
  src/settings_validation.cpp
  src/target_edges.cpp
  src/target_observations.cpp
  src/surface_grid.cpp
  src/chain_problem.cpp
  src/heading_bias.cpp
  src/trajectory_refiner.cpp
  src/refined_process.cpp
  src/mount_calibrator.cpp
  src/mount_dataset.cpp
  COMPONENTS core io
  PACKAGES "Ceres" "fmt" "nlohmann_json 3" "OpenCV 4 COMPONENTS core imgproc imgcodecs"
  PKGCONFIG fmt opencv4
  PKGCONFIG_LIBS -lceres -lglog
)
target_link_libraries(omniprof_calibration
  PUBLIC omniprof::core omniprof::io Eigen3::Eigen
  PRIVATE Ceres::ceres fmt::fmt nlohmann_json::nlohmann_json ${OpenCV_LIBS})
