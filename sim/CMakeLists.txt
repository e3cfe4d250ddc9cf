# The virtual sensor: scenes, rendering, truth, the sim: source.
omniprof_add_library(NAME omniprof_sim EXPORT_NAME sim SOURCES
  src/cloud_error.cpp
  src/exposure_response.cpp
  src/field_effects.cpp
  src/field_render.cpp
  src/frame_renderer.cpp
  src/laser_profile.cpp
  src/odometry_error.cpp
  src/scene.cpp
  src/scene_library.cpp
  src/scene_truth.cpp
  src/sim_source.cpp
  src/simulation_config.cpp
  src/virtual_sensor.cpp
  COMPONENTS core io
  PACKAGES "nlohmann_json 3" "Threads"
)
target_link_libraries(omniprof_sim
  PUBLIC omniprof::core omniprof::io
  PRIVATE $<BUILD_INTERFACE:omniprof_io_internal> nlohmann_json::nlohmann_json Threads::Threads)
