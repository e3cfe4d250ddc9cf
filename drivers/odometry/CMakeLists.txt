omniprof_add_library(NAME omniprof_odometry EXPORT_NAME odometry SOURCES
  src/clock_offset.cpp
  src/csv_odometry_source.cpp
  src/odometry_pose_feed.cpp
  src/odometry_source.cpp
  src/open_odometry.cpp
  src/pose_buffer.cpp
  src/pose_stream_decoder.cpp
  src/pose_wire.cpp
  src/serial_encoder_source.cpp
  src/tcp_pose_client.cpp
  src/udp_pose_listener.cpp
  COMPONENTS core io acquisition serial
  PACKAGES "fmt" "Threads"
  PKGCONFIG fmt
)
target_link_libraries(omniprof_odometry
  PUBLIC omniprof::core omniprof::io omniprof::acquisition omniprof::serial Threads::Threads
  PRIVATE $<BUILD_INTERFACE:Boost::headers> fmt::fmt)
