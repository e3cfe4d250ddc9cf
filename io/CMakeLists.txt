# Files: sensor and config files, datasets, frames.raw, clouds (OBJ, PLY, PCD, LAS, MCAP),
# images, ROS 2 messages.
omniprof_add_library(NAME omniprof_io EXPORT_NAME io SOURCES
  src/atomic_file.cpp
  src/cloud_fields.cpp
  src/cloud_las.cpp
  src/cloud_mcap.cpp
  src/cloud_obj.cpp
  src/cloud_pcd.cpp
  src/cloud_ply.cpp
  src/cloud_writer.cpp
  src/color_map.cpp
  src/config_document.cpp
  src/config_reader.cpp
  src/crc32.cpp
  src/crs_wkt.cpp
  src/csv.cpp
  src/dataset_reader.cpp
  src/dataset_writer.cpp
  src/image_decode.cpp
  src/image_file.cpp
  src/mcap_writer.cpp
  src/odometry.cpp
  src/pgm_decode.cpp
  src/process.cpp
  src/raw_frames.cpp
  src/rgb_image.cpp
  src/ros2_cdr.cpp
  src/ros2_messages.cpp
  src/sensor_file.cpp
  src/staged_folder.cpp
  COMPONENTS core
  PACKAGES "nlohmann_json 3" "yaml-cpp" "fmt" "OpenCV 4 COMPONENTS core imgproc imgcodecs" "PROJ"
  PKGCONFIG yaml-cpp fmt opencv4 proj
)
target_link_libraries(omniprof_io
  PUBLIC omniprof::core
  PRIVATE $<BUILD_INTERFACE:omniprof_core_internal> nlohmann_json::nlohmann_json yaml-cpp fmt::fmt ${OpenCV_LIBS}
          PROJ::proj)
