add_library(omniprof_calibration STATIC
  src/board_measurement.cpp
  src/ellipse.cpp
  src/image.cpp
  src/mirror_center.cpp
  src/overlay.cpp
  src/param_estimation.cpp
  src/target_edges.cpp
  src/target_observations.cpp
)
add_library(omniprof::calibration ALIAS omniprof_calibration)
omniprof_target_settings(omniprof_calibration)
set_target_properties(omniprof_calibration PROPERTIES EXPORT_NAME calibration)
target_include_directories(omniprof_calibration PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(omniprof_calibration
  PUBLIC omniprof::sdk Eigen3::Eigen
  PRIVATE Ceres::ceres fmt::fmt ${OpenCV_LIBS})

install(TARGETS omniprof_calibration EXPORT OmniProfTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/omniprof DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
