add_library(omniprof_sdk STATIC
  src/acquisition_options.cpp
  src/atomic_file.cpp
  src/capture_session.cpp
  src/builtin_sources.cpp
  src/cloud_error.cpp
  src/cloud_obj.cpp
  src/cloud_pcd.cpp
  src/cloud_ply.cpp
  src/cloud_writer.cpp
  src/cloud_view.cpp
  src/color_map.cpp
  src/config_document.cpp
  src/csv.cpp
  src/dataset_reader.cpp
  src/dataset_writer.cpp
  src/design.cpp
  src/design_figures.cpp
  src/design_sweep.cpp
  src/extractor.cpp
  src/extract_baselines.cpp
  src/extractor_batch.cpp
  src/frame.cpp
  src/frame_queue.cpp
  src/frame_source.cpp
  src/image_file.cpp
  src/image_format.cpp
  src/odometry.cpp
  src/plot_canvas.cpp
  src/plot_heat_map.cpp
  src/plot_line.cpp
  src/plot_ticks.cpp
  src/pose.cpp
  src/process.cpp
  src/raw_frames.cpp
  src/reconstruction.cpp
  src/rgb_image.cpp
  src/sensor_config.cpp
  src/sensor_model.cpp
  src/thread_pool.cpp
  src/uri.cpp
  src/sim/frame_renderer.cpp
  src/sim/laser_profile.cpp
  src/sim/scene.cpp
  src/sim/scene_library.cpp
  src/sim/scene_truth.cpp
  src/sim/sim_source.cpp
  src/sim/simulation_config.cpp
  src/sim/virtual_sensor.cpp
)
add_library(omniprof::sdk ALIAS omniprof_sdk)
omniprof_target_settings(omniprof_sdk)
set_target_properties(omniprof_sdk PROPERTIES EXPORT_NAME sdk)
target_include_directories(omniprof_sdk PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(omniprof_sdk
  PUBLIC Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json yaml-cpp fmt::fmt ${OpenCV_LIBS} Threads::Threads)

install(TARGETS omniprof_sdk EXPORT OmniProfTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/omniprof DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
