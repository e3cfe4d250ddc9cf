# The instrument without any device or file format: Eigen only.
omniprof_add_library(NAME omniprof_core EXPORT_NAME core SOURCES
  src/clock.cpp
  src/design.cpp
  src/design_sweep.cpp
  src/ellipse.cpp
  src/extract_batch.cpp
  src/exposure_controller.cpp
  src/exposure_merge.cpp
  src/extractor.cpp
  src/ray_samples_avx2.cpp
  src/peak_continuity.cpp
  src/frame.cpp
  src/frame_range.cpp
  src/frame_source.cpp
  src/image_format.cpp
  src/known_names.cpp
  src/number_text.cpp
  src/pose.cpp
  src/pose_match.cpp
  src/reconstruction.cpp
  src/sensor_config.cpp
  src/sensor_model.cpp
  src/thread_pool.cpp
  src/uri.cpp
  PACKAGES "Eigen3 3.3 NO_MODULE" "Threads"
  PKGCONFIG eigen3
)
target_link_libraries(omniprof_core PUBLIC Eigen3::Eigen PRIVATE Threads::Threads)

# omniprof/version.hpp, generated; installed with the core headers.
set(generated ${PROJECT_BINARY_DIR}/generated/include)
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in ${generated}/omniprof/version.hpp @ONLY)
target_include_directories(omniprof_core PUBLIC $<BUILD_INTERFACE:${generated}>)
install(FILES ${generated}/omniprof/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/omniprof)
