omniprof_add_library(NAME omniprof_calibration EXPORT_NAME calibration SOURCES
  src/board_measurement.cpp
  src/ellipse.cpp
  src/image.cpp
  src/mirror_center.cpp
  src/overlay.cpp
  src/param_estimation.cpp
  src/target_edges.cpp
  src/target_observations.cpp
)
target_link_libraries(omniprof_calibration
  PUBLIC omniprof::sdk Eigen3::Eigen
  PRIVATE Ceres::ceres fmt::fmt ${OpenCV_LIBS})
