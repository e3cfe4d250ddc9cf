add_library(omniprof_odometry STATIC
  src/clock_offset.cpp
  src/csv_odometry_source.cpp
  src/odometry_source.cpp
  src/open_odometry.cpp
  src/pose_buffer.cpp
  src/pose_stream_decoder.cpp
  src/pose_wire.cpp
  src/serial_encoder_source.cpp
  src/tcp_pose_client.cpp
  src/udp_pose_listener.cpp
)
add_library(omniprof::odometry ALIAS omniprof_odometry)
omniprof_target_settings(omniprof_odometry)
set_target_properties(omniprof_odometry PROPERTIES EXPORT_NAME odometry)
target_include_directories(omniprof_odometry PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(omniprof_odometry
  PUBLIC omniprof::sdk omniprof::serial Threads::Threads
  PRIVATE Boost::headers fmt::fmt)

install(TARGETS omniprof_odometry EXPORT OmniProfTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/omniprof DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
