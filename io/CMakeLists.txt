# Files: sensor and config files, datasets, frames.raw, clouds, images.
omniprof_add_library(NAME omniprof_io EXPORT_NAME io SOURCES
  src/atomic_file.cpp
  src/cloud_obj.cpp
  src/cloud_pcd.cpp
  src/cloud_ply.cpp
  src/cloud_writer.cpp
  src/config_document.cpp
  src/config_reader.cpp
  src/csv.cpp
  src/dataset_reader.cpp
  src/dataset_writer.cpp
  src/image_file.cpp
  src/odometry.cpp
  src/process.cpp
  src/raw_frames.cpp
  src/rgb_image.cpp
  src/ros2_cdr.cpp
  src/ros2_messages.cpp
  src/sensor_file.cpp
  COMPONENTS core
  PACKAGES "nlohmann_json 3" "yaml-cpp" "fmt" "OpenCV 4 COMPONENTS core imgproc imgcodecs"
  PKGCONFIG yaml-cpp fmt opencv4
)
target_link_libraries(omniprof_io
  PUBLIC omniprof::core
  PRIVATE $<BUILD_INTERFACE:omniprof_core_internal> nlohmann_json::nlohmann_json yaml-cpp fmt::fmt ${OpenCV_LIBS})
